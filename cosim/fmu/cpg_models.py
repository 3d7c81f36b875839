"""FMU models of the CPG: one module's oscillator (for distributed CPGs) and a whole network."""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from oscillators import CpgNetwork, discrete_step

from ..adapters.cpg import module_function, module_theta
from .export import FmuModel, Variable

__all__ = ["cpg_module_model", "cpg_network_model"]

_STATES = (("phi", "rad"), ("r", "rad"), ("dr", "rad/s"), ("x", "rad"), ("dx", "rad/s"))


def cpg_module_model(
    identifier: str,
    neighbours: Sequence[tuple[str, float, float]],
    omega: float = np.pi / 2,
    amplitude: float = 0.5,
    offset: float = 0.0,
    a_r: float = 20.0,
    a_x: float = 20.0,
    x0: Sequence[float] = (0.0,) * 5,
    dt: float = 0.01,
    method: str = "euler",
) -> FmuModel:
    """One module's oscillator with the ports of :class:`cosim.CpgModule`.

    Inputs ``from_<j>[0]`` = ``phi_j`` and ``from_<j>[1]`` = ``r_j`` (rad); outputs
    ``pr[0]``, ``pr[1]`` (own phi, r) and ``theta`` (rad); parameters ``omega`` (rad/s),
    ``R``, ``X`` (rad), ``a_r``, ``a_x`` (1/s), ``w_<j>`` (1/s), ``bias_<j>`` (rad).
    """
    k = len(neighbours)
    one = module_function(k, method)  # the packing CpgModule runs
    s = ca.SX.sym("s", 5)
    u = ca.SX.sym("u", 2 * k)  # (phi_j, r_j) pairs, as in the module's parameter vector
    p = ca.SX.sym("q", 5 + 2 * k)  # omega, R, X, a_r, a_x, w (k), bias (k)
    h = ca.SX.sym("dt")
    s_next, _theta = one(s, ca.vertcat(p[0:5], u, p[5:]), h)
    step = ca.Function("step", [s, u, p, h], [s_next])
    out = ca.Function("out", [s, u, p], [ca.vertcat(s[0], s[1], module_theta(s))])
    names = [n for n, _w, _b in neighbours]
    params = [
        Variable("omega", omega, "rad/s", "intrinsic frequency"),
        Variable("R", amplitude, "rad", "desired amplitude"),
        Variable("X", offset, "rad", "desired offset"),
        Variable("a_r", a_r, "1/s", "amplitude gain"),
        Variable("a_x", a_x, "1/s", "offset gain"),
        *[Variable(f"w_{n}", w, "1/s", f"coupling weight from {n}") for n, w, _b in neighbours],
        *[Variable(f"bias_{n}", b, "rad", f"phase bias to {n}") for n, _w, b in neighbours],
    ]
    inputs = []
    for n in names:
        inputs += [
            Variable(f"from_{n}[0]", 0.0, "rad", f"phi of {n}"),
            Variable(f"from_{n}[1]", 0.0, "rad", f"r of {n}"),
        ]
    return FmuModel(
        identifier=identifier,
        step=step,
        output=out,
        parameters=tuple(params),
        states=tuple(Variable(nm, float(v), un) for (nm, un), v in zip(_STATES, x0, strict=True)),
        inputs=tuple(inputs),
        outputs=(
            Variable("pr[0]", unit="rad"),
            Variable("pr[1]", unit="rad"),
            Variable("theta", unit="rad", description="set-point x + r cos(phi)"),
        ),
        dt=dt,
        description=f"CPG module oscillator with {k} neighbour(s), {method} step",
    )


def cpg_network_model(
    identifier: str,
    network: CpgNetwork,
    p: np.ndarray,
    x0: np.ndarray,
    dt: float = 0.01,
    method: str = "euler",
) -> FmuModel:
    """A whole CPG network (no inputs); outputs ``theta[i]`` (rad), parameters named per node."""
    p = network.check_parameters(p)
    x0 = network.check_state(x0)
    n, e = network.n, network.layout.n_edges
    one = discrete_step(network.ode, method)
    x = ca.MX.sym("x", 5 * n)
    u = ca.MX.sym("u", 0)
    q = ca.MX.sym("p", network.n_params)
    h = ca.MX.sym("dt")
    step = ca.Function("step", [x, u, q, h], [one(x, q, h)])
    out = ca.Function("out", [x, u, q], [network.output_function()(x)])
    nodes = network.graph.nodes
    directed = network.graph.directed()
    names = (
        [(f"omega_{m}", "rad/s") for m in nodes]
        + [(f"R_{m}", "rad") for m in nodes]
        + [(f"X_{m}", "rad") for m in nodes]
        + [("a_r", "1/s"), ("a_x", "1/s")]
        + [(f"w_{nodes[i]}_{nodes[j]}", "1/s") for i, j, _w, _b in directed]
        + [(f"bias_{nodes[i]}_{nodes[j]}", "rad") for i, j, _w, _b in directed]
    )
    assert len(names) == 3 * n + 2 + 2 * e
    states = [
        Variable(f"{nm}_{m}", float(x0[5 * i + k]), un)
        for i, m in enumerate(nodes)
        for k, (nm, un) in enumerate(_STATES)
    ]
    return FmuModel(
        identifier=identifier,
        step=step,
        output=out,
        parameters=tuple(Variable(nm, float(v), un) for (nm, un), v in zip(names, p, strict=True)),
        states=tuple(states),
        inputs=(),
        outputs=tuple(
            Variable(f"theta[{i}]", unit="rad", description=f"set-point of {m}")
            for i, m in enumerate(nodes)
        ),
        dt=dt,
        description=f"CPG of {n} oscillators ({method}, dt = {dt} s)",
    )
