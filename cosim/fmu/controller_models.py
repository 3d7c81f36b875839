"""Any controller of :mod:`oscillators.controllers` as an FMU model (for :func:`export_fmu`).

The FMU runs the controller's own servo-safe step (the function its runner compiles):
state ``[x, u_prev, k]`` (controller state, last command, step count ``k``; time is
``k dt``), parameters the controller's named parameters plus the servo range ``lower[i]``,
``upper[i]`` (rad) and, when finite, ``max_rate`` (rad/s); inputs ``y[i]`` (measured positions,
rad) for closed-loop controllers only; outputs ``theta[i]``, the set-points (rad) of the
last step. Initial states are computed from the parameters given here (fixed parameters
``x_0[i]``, ``u_prev_0[i]``): changing a parameter in another tool does not move them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import casadi as ca
import numpy as np

from oscillators.controllers import Controller, ServoLimits

from .export import FmuModel, Variable

__all__ = ["controller_model"]


def controller_model(
    controller: Controller,
    params: Sequence[float] | np.ndarray | Mapping[str, float] | None = None,
    limits: ServoLimits | None = None,
    dt: float = 0.01,
    position: Sequence[float] | None = None,
    identifier: str | None = None,
) -> FmuModel:
    """The FMU model of ``controller`` with the behaviour of :meth:`Controller.make_instance`.

    Parameters
    ----------
    controller
        Any controller (sinusoidal, Fourier, neural, inverse sinusoid, waveform, CPG, ...).
    params
        Parameter values (vector, mapping or ``None`` for the defaults); they are the
        FMU parameters' start values and fix the initial state.
    limits
        Servo range and rate limit (default +-pi/2 rad, no rate limit).
    dt
        Internal (control) step (s).
    position
        Actuator positions at ``t = 0`` (rad), the first ``u_prev``.
    identifier
        Model identifier (default ``"<kind>_controller"``).
    """
    c = controller
    limits = limits or ServoLimits()
    inst = c.make_instance(params, limits, position)  # validates params, limits and position
    p0, lim0 = inst.params, limits.vector(c.n_modules)
    z0 = inst.state
    n, nx, npar = c.n_modules, c.n_state, c.n_params
    rate = math.isfinite(lim0[-1])
    nlim = 2 * n + (1 if rate else 0)
    x = ca.MX.sym("x", nx + n + 1)
    u = ca.MX.sym("y", n if c.closed_loop else 0)
    p = ca.MX.sym("p", npar + nlim)
    h = ca.MX.sym("dt")
    lim = ca.vertcat(p[npar : npar + 2 * n], p[npar + 2 * n] if rate else ca.DM(math.inf))
    q = c.prepare_function(p[:npar])
    y = u if c.closed_loop else ca.DM.zeros(n)
    z_next, _u = c.step_function(x[: nx + n], q, x[nx + n] * h, h, y, lim)
    step = ca.Function("step", [x, u, p, h], [ca.vertcat(z_next, x[nx + n] + 1)])
    out = ca.Function("out", [x, u, p], [x[nx : nx + n]])
    mods = c.modules
    params_v = [
        Variable(s.name, float(v), _unit(s.unit), s.doc, s.lower, s.upper)
        for s, v in zip(c.layout.specs, p0, strict=True)
    ]
    params_v += [
        Variable(f"lower[{i}]", lim0[i], "rad", f"servo range low of {m}")
        for i, m in enumerate(mods)
    ]
    params_v += [
        Variable(f"upper[{i}]", lim0[n + i], "rad", f"servo range high of {m}")
        for i, m in enumerate(mods)
    ]
    if rate:
        params_v.append(Variable("max_rate", lim0[-1], "rad/s", "largest command change"))
    states = [Variable(f"x[{i}]", z0[i], "", "controller state") for i in range(nx)]
    states += [
        Variable(f"u_prev[{i}]", z0[nx + i], "rad", f"last command of {m}")
        for i, m in enumerate(mods)
    ]
    states.append(Variable("k", 0.0, "", "steps taken (time = k dt)"))
    inputs = [
        Variable(f"y[{i}]", 0.0, "rad", f"measured position of {m}") for i, m in enumerate(mods)
    ]
    return FmuModel(
        identifier=identifier or f"{c.kind}_controller",
        step=step,
        output=out,
        parameters=tuple(params_v),
        states=tuple(states),
        inputs=tuple(inputs) if c.closed_loop else (),
        outputs=tuple(
            Variable(f"theta[{i}]", unit="rad", description=f"set-point of {m}")
            for i, m in enumerate(mods)
        ),
        dt=dt,
        description=f"{c.describe()} ({c.kind}), servo-safe, dt = {dt} s",
    )


def _unit(unit: str) -> str:
    return "" if unit == "1" else unit
