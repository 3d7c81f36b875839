"""The distributed CPG of the paper: one compiled oscillator per module, coupled over links.

Each :class:`CpgModule` integrates its own oscillator (paper eqs. 1-4) with its own step
(10 ms, explicit Euler in the paper) from the CasADi model
:func:`oscillators.oscillator_function`, compiled to C through
:func:`oscillators.compile_function` and called through :class:`oscillators.BufferedCall`
(about 1 us per step). Its neighbours' ``(phi_j, r_j)`` arrive on input ports
``from_<j>`` (whatever the links did to them); it publishes its own ``(phi, r)`` on ``pr`` and
the set-point ``theta = x + r cos(phi)`` on ``theta``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from oscillators import (
    BufferedCall,
    CpgNetwork,
    compile_function,
    discrete_step,
    oscillator_function,
)

from ..component import Component
from ..links import LinkSettings
from ..ports import Port

__all__ = [
    "CpgModule",
    "DistributedCpg",
    "distributed_cpg",
    "module_function",
    "module_step_function",
    "module_theta",
]

_COMPILED: dict[tuple[int, str], ca.Function] = {}


def module_theta(s: ca.SX | ca.MX) -> ca.SX | ca.MX:
    """Set-point ``theta = x + r cos(phi)`` (rad) of an oscillator state ``(phi, r, dr, x, dx)``."""
    return s[3] + s[1] * ca.cos(s[0])


def module_function(k: int, method: str = "euler") -> ca.Function:
    """Symbolic ``(s, p, dt) -> (s_next, theta_next)`` of one oscillator with ``k`` inputs.

    The one packing of a CPG module, used by :class:`CpgModule` (compiled) and by the FMU
    model :func:`cosim.fmu.cpg_module_model`.
    ``p = [omega, R, X, a_r, a_x, (phi_1, r_1), ..., (phi_k, r_k), w (k), bias (k)]``: each
    neighbour's ``(phi_j, r_j)`` pair is contiguous, so a module's input port can be a view
    of its slot and links write straight into the compiled function's buffer.
    """
    osc = oscillator_function(k)
    s = ca.SX.sym("s", 5)
    p = ca.SX.sym("p", 5 + 4 * k)
    pairs = p[5 : 5 + 2 * k]
    parts = [p[0:3], p[3:5], pairs[0::2], pairs[1::2]]
    parts += [p[5 + 2 * k : 5 + 3 * k], p[5 + 3 * k : 5 + 4 * k]]
    f = ca.Function(f"cpg_module_k{k}", [s, p], [osc(s, *parts)])
    step = discrete_step(f, method)
    dt = ca.SX.sym("dt")
    sn = step(s, p, dt)
    return ca.Function(f"cpg_module_k{k}_{method}", [s, p, dt], [sn, module_theta(sn)])


def module_step_function(k: int, method: str = "euler") -> ca.Function:
    """:func:`module_function` compiled to C (cached per ``(k, method)``)."""
    key = (k, method)
    if key not in _COMPILED:
        _COMPILED[key] = compile_function(module_function(k, method))
    return _COMPILED[key]


class CpgModule(Component):
    """One module's oscillator as a co-simulation component.

    Parameters
    ----------
    name
        Component (module) name.
    neighbours
        Incoming couplings ``(neighbour name, w_ij (1/s), varphi_ij (rad))``; each gives an
        input port ``from_<neighbour>`` of shape 2 (``phi_j``, ``r_j``, rad).
    omega, amplitude, offset
        ``omega_i`` (rad/s), ``R_i`` (rad), ``X_i`` (rad).
    a_r, a_x
        Convergence gains (1/s).
    x0
        Initial state ``(phi, r, dr, x, dx)`` (rad, rad, rad/s, rad, rad/s).
    step
        Integration step (s), 0.01 in the paper.
    method
        ``"euler"`` or ``"rk4"``.
    """

    supports_state = True

    def __init__(
        self,
        name: str,
        neighbours: Sequence[tuple[str, float, float]],
        omega: float = np.pi / 2,
        amplitude: float = 0.5,
        offset: float = 0.0,
        a_r: float = 20.0,
        a_x: float = 20.0,
        x0: Sequence[float] = (0.0, 0.0, 0.0, 0.0, 0.0),
        step: float = 0.01,
        method: str = "euler",
    ) -> None:
        self.neighbours = [str(n) for n, _w, _b in neighbours]
        ins = [Port(f"from_{n}", 2, "rad", f"(phi, r) of {n}") for n in self.neighbours]
        outs = [
            Port("pr", 2, "rad", "own (phi, r)"),
            Port("theta", 1, "rad", "joint set-point x + r cos(phi)"),
        ]
        super().__init__(name, step, ins, outs)
        k = len(self.neighbours)
        self.k = k
        self.x0 = np.asarray(x0, dtype=float).copy()
        if self.x0.shape != (5,):
            raise ValueError(f"CpgModule {name!r}: x0 needs 5 values, got {self.x0.shape}")
        self._call = BufferedCall(module_step_function(k, method))
        self._s_in, self._p, self._dt = self._call.inputs
        self._s_out, self._theta = self._call.outputs
        self._p[5 + 2 * k : 5 + 3 * k] = [w for _n, w, _b in neighbours]
        self._p[5 + 3 * k : 5 + 4 * k] = [b for _n, _w, b in neighbours]
        self.set_parameters(omega, amplitude, offset, a_r, a_x)
        # ports are views of the call's buffers: no copies per step
        for m, n in enumerate(self.neighbours):
            self.u[f"from_{n}"] = self._p[5 + 2 * m : 7 + 2 * m]
        self.y["pr"] = self._s_in[0:2]
        self.y["theta"] = self._theta
        self._reset()

    def set_parameters(
        self,
        omega: float | None = None,
        amplitude: float | None = None,
        offset: float | None = None,
        a_r: float | None = None,
        a_x: float | None = None,
    ) -> None:
        """Change parameters (take effect at the next step; the state carries over)."""
        for idx, v in enumerate((omega, amplitude, offset, a_r, a_x)):
            if v is not None:
                if not np.isfinite(v):
                    raise ValueError(f"CpgModule {self.name!r}: parameter {idx} not finite: {v}")
                self._p[idx] = v

    def set_biases(self, biases: Mapping[str, float]) -> None:
        """Change desired phase biases ``varphi_ij`` (rad) by neighbour name (next step on)."""
        for n, v in biases.items():
            if n not in self.neighbours or not np.isfinite(v):
                raise ValueError(
                    f"CpgModule {self.name!r}: bias {v!r} for {n!r} (neighbours: "
                    f"{self.neighbours}) must be finite and for a neighbour"
                )
            self._p[5 + 3 * self.k + self.neighbours.index(n)] = v

    @property
    def state(self) -> np.ndarray:
        """Current ``(phi, r, dr, x, dx)``."""
        return self._s_in.copy()

    def _reset(self) -> None:
        self._s_in[:] = self.x0  # also sets the output pr
        self._theta[0] = self.x0[3] + self.x0[1] * np.cos(self.x0[0])  # = module_theta(x0)

    def _step(self, t: float, dt: float) -> None:
        # inputs are already in the parameter buffer; theta lands in its output port
        self._dt[0] = dt
        self._call()
        self._s_in[:] = self._s_out  # new state, and with it the output pr

    def _get(self) -> tuple[np.ndarray, np.ndarray]:
        return self._s_in.copy(), self._p.copy()

    def _set(self, inner: tuple[np.ndarray, np.ndarray]) -> None:
        self._s_in[:], self._p[:] = inner


@dataclass
class DistributedCpg:
    """Modules of a distributed CPG and the links they need.

    Attributes
    ----------
    modules
        One :class:`CpgModule` per oscillator, in the network's node order.
    links
        ``(src, dst, settings)`` triples, ``src = "<j>.pr"``, ``dst = "<i>.from_<j>"``.
    """

    modules: list[CpgModule]
    links: list[tuple[str, str, LinkSettings]]

    def add_to(self, master) -> None:
        """Add the modules and connect their links in ``master``."""
        master.add(*self.modules)
        for src, dst, s in self.links:
            master.connect(src, dst, s)

    @property
    def names(self) -> list[str]:
        """Module names in node order."""
        return [m.name for m in self.modules]

    def set_parameters(self, network: CpgNetwork, p: np.ndarray, prefix: str = "") -> None:
        """Give every module its part of the network's parameter vector ``p`` (next step on).

        ``network`` and ``prefix`` are those the modules were made from
        (:func:`distributed_cpg`); the states carry over, so the gait changes smoothly.
        """
        p = network.check_parameters(p)
        n, e, nodes = network.n, network.layout.n_edges, network.graph.nodes
        b = p[3 * n + 2 + e :]
        biases: list[dict[str, float]] = [{} for _ in range(n)]
        for k, (i, j, _w, _b) in enumerate(network.graph.directed()):
            biases[i][prefix + nodes[j]] = float(b[k])
        for i, mod in enumerate(self.modules):
            mod.set_parameters(p[i], p[n + i], p[2 * n + i], p[3 * n], p[3 * n + 1])
            mod.set_biases(biases[i])

    def drive(self, master, dst: str, mux: str = "mux") -> None:
        """Gather every module's ``theta`` (node order) in a :class:`Mux` feeding input ``dst``.

        E.g. ``dst="plant.q_ref"`` when the plant's joints are in the network's node order.
        The mux steps with the modules (feedthrough, so the plant sees the set-points at t).
        """
        from .python import Mux

        master.add(Mux(mux, self.modules[0].step, [1] * len(self.modules), unit="rad"))
        for k, name in enumerate(self.names):
            master.connect(f"{name}.theta", f"{mux}.in{k}")
        master.connect(f"{mux}.out", dst)


def distributed_cpg(
    network: CpgNetwork,
    p: np.ndarray,
    x0: np.ndarray | None = None,
    link: LinkSettings | None = None,
    per_edge: Mapping[tuple[str, str], LinkSettings] | None = None,
    step: float = 0.01,
    method: str = "euler",
    prefix: str = "",
) -> DistributedCpg:
    """Split a :class:`~oscillators.CpgNetwork` into one component per oscillator.

    Parameters
    ----------
    network
        The CPG (its graph gives the couplings).
    p
        Parameter vector of the network (see :meth:`CpgNetwork.parameters`).
    x0
        Initial state of the whole network (``5 N``), default zeros.
    link
        Settings of every link (default: a direct link).
    per_edge
        Overrides ``{(receiver, sender): settings}`` by node names.
    step
        Integration step of every module (s).
    method
        ``"euler"`` or ``"rk4"``.
    prefix
        Prepended to node names to form component names.
    """
    p = network.check_parameters(p)
    n, e = network.n, network.layout.n_edges
    x0 = np.zeros(5 * n) if x0 is None else network.check_state(x0)
    nodes = network.graph.nodes
    w, b = p[3 * n + 2 : 3 * n + 2 + e], p[3 * n + 2 + e :]
    incoming: list[list[tuple[str, float, float]]] = [[] for _ in range(n)]
    links = []
    for k, (i, j, _w, _b) in enumerate(network.graph.directed()):
        incoming[i].append((prefix + nodes[j], float(w[k]), float(b[k])))
        s = (per_edge or {}).get((nodes[i], nodes[j]), link or LinkSettings())
        links.append((f"{prefix}{nodes[j]}.pr", f"{prefix}{nodes[i]}.from_{prefix}{nodes[j]}", s))
    modules = [
        CpgModule(
            prefix + nodes[i],
            incoming[i],
            omega=p[i],
            amplitude=p[n + i],
            offset=p[2 * n + i],
            a_r=p[3 * n],
            a_x=p[3 * n + 1],
            x0=x0[5 * i : 5 * i + 5],
            step=step,
            method=method,
        )
        for i in range(n)
    ]
    return DistributedCpg(modules, links)
