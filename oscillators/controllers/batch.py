"""Batch evaluation of a controller over a population, in closed loop with a servo lag.

A block of ``chunk`` steps of ``[controller step; servo lag]`` is compiled as one C loop
(:func:`~oscillators.compile.compile_loop`) and mapped over the population (serially by
default: CasADi's thread map measured ~3x slower on the shared 2-core machine;
``threads > 1`` opts in); the whole block runs in compiled C. Open-loop controllers
ignore the measured positions, so the lag only adds a few flops; closed-loop ones
(neural oscillator, inverse sinusoid) see the lag's output.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..compile import BufferedCall, compile_loop
from .errors import ControllerParameterError
from .servo import ServoLag, ServoLimits

__all__ = ["BatchResult", "simulate_population"]


@dataclass
class BatchResult:
    """Set-points and measured positions of a population run.

    Attributes
    ----------
    t
        Times of the steps (s), shape ``(n_steps,)``; ``setpoints[:, k]`` is computed at
        ``t[k]`` from ``measured[:, k]``.
    setpoints
        Safe commands (rad), shape ``(M, n_steps, N)``.
    measured
        Plant (servo lag) positions fed to the controller (rad), shape ``(M, n_steps, N)``.
    """

    t: np.ndarray
    setpoints: np.ndarray
    measured: np.ndarray
    meta: dict = field(default_factory=dict)


def _block(controller, n: int) -> ca.Function:
    """Compiled ``(w0, q, t (1 x n), dt, lim, a) -> (w_end, U, Y)``: ``n`` steps, ``w = [z, y]``."""
    step = controller.step_function
    nz, nm = step.size1_in(0), controller.n_modules
    w = ca.SX.sym("w", nz + nm)
    q = ca.SX.sym("q", step.size1_in(1))
    t, dt, a = ca.SX.sym("t"), ca.SX.sym("dt"), ca.SX.sym("a")
    lim = ca.SX.sym("lim", 2 * nm + 1)
    z, y = w[:nz], w[nz:]
    z_next, u = step(z, q, t, dt, y, lim)
    # servo lag, exact ZOH: y+ = u + (y - u) a,  a = exp(-dt/tau); the decaying error is
    # flushed to 0 below 1e-280 rad so it never runs through (slow) subnormal numbers
    err = (y - u) * a
    y_next = u + ca.if_else(ca.fabs(err) < 1e-280, 0, err)
    one = ca.Function(
        "one",
        [w, q, t, dt, lim, a],
        [ca.vertcat(z_next, y_next), u, y],
        ["w0", "q", "t", "dt", "lim", "a"],
        ["w_end", "U", "Y"],
    )
    return compile_loop(one, n, f"{controller.kind}_{nm}_blk{n}", (2,), controller.options)


def population_function(controller, n: int, m: int, threads: int = 1) -> ca.Function:
    """Compiled block of ``n`` steps mapped over ``m`` members (cached on the controller)."""
    cache = controller.__dict__.setdefault("_population_cache", {})
    key = (n, m, threads)
    if key not in cache:
        bkey = ("block", n)
        if bkey not in cache:
            cache[bkey] = _block(controller, n)
        blk = cache[bkey]
        # inputs 2..5 (t, dt, lim, a) are shared by every member
        if threads > 1:
            opts = {"max_num_threads": threads}
            cache[key] = blk.map(f"{blk.name()}_pop", "thread", m, [2, 3, 4, 5], [], opts)
        else:
            cache[key] = blk.map(f"{blk.name()}_pops", "serial", m, [2, 3, 4, 5], [])
    return cache[key]


def simulate_population(
    controller,
    params: np.ndarray,
    n_steps: int,
    dt: float = 0.01,
    limits: ServoLimits | None = None,
    plant: ServoLag | None = None,
    chunk: int = 100,
    threads: int = 1,
) -> BatchResult:
    """Run every parameter set of ``params`` for ``n_steps`` control steps.

    Parameters
    ----------
    controller
        Any :class:`~oscillators.controllers.base.Controller`.
    params
        Population, shape ``(M, n_params)`` (or one vector).
    n_steps
        Control steps per member; a multiple of ``chunk`` when longer than it.
    dt
        Control step (s).
    limits
        Servo-safe settings.
    plant
        The stand-in body (a first-order servo lag); ``ServoLag(0)`` is ideal tracking.
    chunk
        Steps per compiled block.
    threads
        Threads of CasADi's map.
    """
    limits = limits or ServoLimits()
    plant = plant or ServoLag()
    ps = controller.layout.validate_batch(params)
    m, nm = ps.shape[0], controller.n_modules
    if n_steps < 1:
        raise ControllerParameterError(f"n_steps must be >= 1, got {n_steps}")
    n = min(chunk, n_steps)
    if n_steps % n:
        raise ControllerParameterError(f"n_steps ({n_steps}) must be a multiple of chunk ({n})")
    prep = controller.compiled_prepare.map(m)
    qs = np.asarray(prep(ps.T))
    z0 = np.column_stack([controller.initial_z(qs[:, k]) for k in range(m)])
    w = np.vstack([z0, np.zeros((nm, m))])
    call = BufferedCall(population_function(controller, n, m, threads))
    w_in, q_in, t_in, dt_in, lim_in, a_in = call.inputs
    q_in[:] = qs.ravel(order="F")
    dt_in[0] = dt
    lim_in[:] = limits.vector(nm)
    a_in[0] = plant.decay(dt)
    u_out = np.empty((m, n_steps, nm))
    y_out = np.empty((m, n_steps, nm))
    for k0 in range(0, n_steps, n):
        w_in[:] = w.ravel(order="F")
        t_in[:] = (k0 + np.arange(n)) * dt
        call()
        w = call.outputs[0].reshape(m, -1).T
        u_out[:, k0 : k0 + n] = call.outputs[1].reshape(m, n, nm)
        y_out[:, k0 : k0 + n] = call.outputs[2].reshape(m, n, nm)
    t = np.arange(n_steps) * dt
    return BatchResult(t, u_out, y_out, meta={"dt": dt, "plant_tau": plant.tau})
