"""Neural-oscillator controller (thesis 3.3.2): an event-triggered 1-1-1 tanh network.

Per module, at every control step with measured position ``y`` (rad)::

    speed   = |y - y_prev| / dt                              (rad/s, eq. 3.5 (R))
    trigger = speed < w_th
    s       = (y - mid) / half                               (input scaled to [-1, 1])
    h       = tanh(w_in s + b_h)
    u_new   = mid + half tanh(w_out h + b_o)                 (output scaled to the range)
    u       = u_new if trigger else u_last

``mid``/``half`` are the centre and half-width of the servo range. Only a trigger changes
the set-point, so a servo that settles at each target emits about two set-points per cycle.
Frequency and phase differences are not parameters; they emerge from the body. With
``w_th = 0`` the strict comparison is never true and the controller stays silent (holds 0).

Homogeneous by default (the thesis' form): five parameters cloned into every module.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from .base import Controller
from .spec import ParameterSpec

__all__ = ["NeuralOscillatorController"]


def _tanh(x):
    """``tanh(x) = 1 - 2 / (exp(2 x) + 1)`` (absolute error < 1e-15; +-1 at +-inf, no NaN).

    The same function as ``tanh``, evaluated through ``exp``: glibc's ``exp`` is about
    twice as fast as its ``tanh`` for ``|x|`` beyond ~1, where the network mostly works.
    """
    return 1 - 2 / (ca.exp(2 * x) + 1)


class NeuralOscillatorController(Controller):
    """Uncoupled, event-triggered neural oscillator; closed loop on the actuator position.

    Parameters
    ----------
    modules
        Number or names of modules.
    homogeneous
        ``True`` (default, the thesis' form) clones one parameter set into every module.
    options
        Compiler settings.

    Notes
    -----
    State per module: ``[u_last, y_prev]`` (rad), both 0 at ``t = 0``.

    References
    ----------
    Thesis (seeds/000), section 3.3.2, eq. 3.5, figure 3.20.
    """

    kind = "neural"
    closed_loop = True

    def __init__(
        self,
        modules: int | Sequence[str],
        homogeneous: bool = True,
        options: CompileOptions | None = None,
    ) -> None:
        super().__init__(modules, homogeneous, options)

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module."""
        return (
            ParameterSpec("w_in", "1", -10.0, 10.0, 2.0, "input -> hidden weight"),
            ParameterSpec("b_h", "1", -5.0, 5.0, 0.1, "hidden bias"),
            ParameterSpec("w_out", "1", -10.0, 10.0, -3.0, "hidden -> output weight"),
            ParameterSpec("b_o", "1", -5.0, 5.0, 0.0, "output bias"),
            ParameterSpec("w_th", "rad/s", 0.0, 20.0, 0.5, "actuator speed threshold"),
        )

    @property
    def n_state(self) -> int:
        """Number of controller states."""
        return 2 * self.n_modules

    def _update(self, x, q, t, dt, y, lim):
        n = self.n_modules
        _, m = self.split(q)
        w_in, b_h, w_out, b_o, w_th = (m[k, :].T for k in range(5))
        u_last, y_prev = x[:n], x[n:]
        lo, hi = lim[:n], lim[n : 2 * n]
        mid, half = (lo + hi) / 2, (hi - lo) / 2
        # trigger when |y - y_prev| / dt < w_th  (actuator nearly stopped)
        trigger = ca.fabs(y - y_prev) < w_th * dt
        s = (y - mid) / ca.fmax(half, 1e-12)
        u_new = mid + half * _tanh(w_out * _tanh(w_in * s + b_h) + b_o)
        u = ca.if_else(trigger, u_new, u_last)
        return ca.vertcat(u, y), u

    def ann(self, y: np.ndarray, params: np.ndarray, lower: float, upper: float) -> np.ndarray:
        """The network's map ``y -> u_new`` in numpy (rad), for analysis and plots."""
        p = self.layout.validate(params)
        w_in, b_h, w_out, b_o = p[:4]
        mid, half = (lower + upper) / 2, (upper - lower) / 2
        s = (np.asarray(y, dtype=float) - mid) / half
        return mid + half * np.tanh(w_out * np.tanh(w_in * s + b_h) + b_o)
