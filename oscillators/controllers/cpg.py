"""The CPG of :class:`oscillators.CpgNetwork` behind the common controller interface."""

from __future__ import annotations

import math
from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from ..cpg import CpgNetwork, euler_step_shared
from ..graph import CouplingGraph
from ..integrate import discrete_step
from .base import Controller
from .spec import ParameterSpec

__all__ = ["CpgController"]


class CpgController(Controller):
    """Thin adapter: explicit-Euler steps of a :class:`CpgNetwork`, output ``theta``.

    Parameters: global ``a_r``, ``a_x`` (1/s), then per coupling of the graph
    ``w[i-j]`` (1/s, used in both directions) and ``varphi[i-j]`` (rad; the reverse term
    gets ``-varphi``), then per module ``omega`` (rad/s), ``R`` (rad), ``X`` (rad). Defaults
    come from the graph (weights, biases) and the paper (omega = pi/2, a = 20).
    ``homogeneous=True`` shares one ``(omega, R, X)``. The set-point at step ``k`` is
    ``theta(x_k)``; the state then advances by one Euler step (paper: dt = 10 ms).

    Parameters
    ----------
    graph
        Coupling topology with every bias set.
    homogeneous
        Share ``omega, R, X`` between modules.
    options
        Compiler settings.
    """

    kind = "cpg"

    def __init__(
        self,
        graph: CouplingGraph,
        homogeneous: bool = False,
        options: CompileOptions | None = None,
    ) -> None:
        self.graph = graph
        self.network = CpgNetwork(graph, flat=True)
        self._step = discrete_step(self.network.ode, "euler")
        super().__init__(graph.nodes, homogeneous, options)

    def global_specs(self) -> Sequence[ParameterSpec]:
        """Parameters shared by every module."""
        specs = [
            ParameterSpec("a_r", "1/s", 0.1, 200.0, 20.0, "amplitude convergence gain"),
            ParameterSpec("a_x", "1/s", 0.1, 200.0, 20.0, "offset convergence gain"),
        ]
        for c in self.graph.couplings:
            specs.append(
                ParameterSpec(f"w[{c.i}-{c.j}]", "1/s", 0.0, 100.0, c.weight, "coupling weight")
            )
        for c in self.graph.couplings:
            b = math.remainder(float(c.bias or 0.0), 2 * math.pi)
            specs.append(
                ParameterSpec(f"varphi[{c.i}-{c.j}]", "rad", -2 * math.pi, 2 * math.pi, b, "bias")
            )
        return specs

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module."""
        return (
            ParameterSpec("omega", "rad/s", 0.0, 6 * math.pi, math.pi / 2, "frequency"),
            ParameterSpec("R", "rad", 0.0, math.pi / 2, 0.5, "amplitude"),
            ParameterSpec("X", "rad", -math.pi / 2, math.pi / 2, 0.0, "offset"),
        )

    @property
    def n_state(self) -> int:
        """Number of controller states."""
        return 5 * self.n_modules

    def _n_internal(self) -> int:
        return self.network.n_params

    def _expand(self, p):
        g, m = self.split(p)
        nc = len(self.graph.couplings)
        w_c, b_c = g[2 : 2 + nc], g[2 + nc :]
        w_dir, b_dir = [], []
        for k, c in enumerate(self.graph.couplings):
            w_dir.append(w_c[k])
            b_dir.append(b_c[k])
            if c.bidirectional:
                w_dir.append(w_c[k])
                b_dir.append(-b_c[k])
        # CpgNetwork layout: [omega (N), R (N), X (N), a_r, a_x, w (E), varphi (E)]
        return ca.vertcat(m[0, :].T, m[1, :].T, m[2, :].T, g[0], g[1], *w_dir, *b_dir)

    def _update(self, x, q, t, dt, y, lim):
        theta = x[3::5] + x[1::5] * ca.cos(x[0::5])
        # prepare() gives every reverse term -varphi exactly, so the Euler step with one
        # sine per coupling is the same function bit for bit (tested), at fewer sines
        return euler_step_shared(self.network, x, q, dt)[0], theta

    def initial_state(self, q: np.ndarray) -> np.ndarray:
        """All phases, amplitudes and offsets 0 (theta starts at 0 and grows smoothly)."""
        return np.zeros(self.n_state)

    def initial_states(self, qs: np.ndarray) -> np.ndarray:
        """All zero, one row per member (see :meth:`initial_state`)."""
        return np.zeros((np.atleast_2d(qs).shape[0], self.n_state))
