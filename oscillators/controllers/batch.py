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
from ..population import PopulationKernel, PopulationOptions
from .base import Controller
from .errors import ControllerParameterError
from .servo import ServoLag, ServoLimits

__all__ = ["ENGINES", "BatchResult", "closed_loop_step", "simulate_population"]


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
        Plant (servo lag) positions fed to the controller (rad), shape ``(M, n_steps, N)``;
        ``None`` when not asked for.
    """

    t: np.ndarray
    setpoints: np.ndarray
    measured: np.ndarray | None
    meta: dict = field(default_factory=dict)


def closed_loop_step(controller, step_time: bool = False) -> ca.Function:
    """One step of ``[controller step; servo lag]``: ``(w, q, t, dt, lim, a) -> (w_next, U, Y)``.

    ``w = [z, y]`` (controller state with the previous command, then the lag's position).
    With ``step_time`` the third input is the step number ``k`` and ``t = k dt`` inside the
    step (the same rounding as ``k * dt`` in numpy).
    """
    step = controller.step_function
    nz, nm = step.size1_in(0), controller.n_modules
    w = ca.SX.sym("w", nz + nm)
    q = ca.SX.sym("q", step.size1_in(1))
    t, dt, a = ca.SX.sym("k" if step_time else "t"), ca.SX.sym("dt"), ca.SX.sym("a")
    lim = ca.SX.sym("lim", 2 * nm + 1)
    z, y = w[:nz], w[nz:]
    z_next, u = step(z, q, t * dt if step_time else t, dt, y, lim)
    # servo lag, exact ZOH: y+ = u + (y - u) a,  a = exp(-dt/tau); the decaying error is
    # flushed to 0 below 1e-280 rad so it never runs through (slow) subnormal numbers
    err = (y - u) * a
    y_next = u + ca.if_else(ca.fabs(err) < 1e-280, 0, err)
    return ca.Function(
        "one",
        [w, q, t, dt, lim, a],
        [ca.vertcat(z_next, y_next), u, y],
        ["w0", "q", "k" if step_time else "t", "dt", "lim", "a"],
        ["w_end", "U", "Y"],
    )


def _block(controller, n: int) -> ca.Function:
    """Compiled ``(w0, q, t (1 x n), dt, lim, a) -> (w_end, U, Y)``: ``n`` steps, ``w = [z, y]``."""
    one = closed_loop_step(controller)
    nm = controller.n_modules
    return compile_loop(one, n, f"{controller.kind}_{nm}_blk{n}", (2,), controller.options)


#: A ``prepare`` expanding to more SX instructions than this stays on the scalar path: the
#: tfc normaliser (Newton from 32 starts, ~25k instructions) took 74-140 s to compile as a
#: population kernel, against well under 1 ms per set to run it per member.
PREPARE_KERNEL_LIMIT = 4000


def population_kernels(
    controller, options: PopulationOptions
) -> tuple[PopulationKernel | None, PopulationKernel]:
    """``(prepare, step)`` population kernels of ``controller`` (cached on it per options).

    ``prepare`` is ``None`` when its expanded expression exceeds
    :data:`PREPARE_KERNEL_LIMIT` instructions; the compiled scalar ``prepare`` (mapped
    over the members) serves instead.
    """
    cache = controller.__dict__.setdefault("_population_cache", {})
    key = ("kernels", options)
    if key not in cache:
        nm = controller.n_modules
        tag = f"{controller.kind}_{nm}_{options.math}"
        prep = controller.prepare_function
        prep = prep if prep.is_a("SXFunction") else prep.expand()
        prep_kernel = None
        own = type(controller).population_prepare is not Controller.population_prepare
        if not own and prep.n_instructions() <= PREPARE_KERNEL_LIMIT:
            p = ca.SX.sym("p", prep.nnz_in(0))
            none = ca.SX.sym("none", 0)
            prep_step = ca.Function(
                "prep", [none, p], [none, prep(p)], ["x", "p"], ["x_next", "q"]
            )
            prep_kernel = PopulationKernel(prep_step, f"{tag}_prep", ("member",), options)
        cache[key] = (
            prep_kernel,
            PopulationKernel(
                closed_loop_step(controller, step_time=True),
                f"{tag}_pop",
                ("member", "step", "shared", "shared", "shared"),
                options,
            ),
        )
    return cache[key]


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


ENGINES = ("population", "casadi")


def simulate_population(
    controller,
    params: np.ndarray,
    n_steps: int,
    dt: float = 0.01,
    limits: ServoLimits | None = None,
    plant: ServoLag | None = None,
    chunk: int = 100,
    threads: int | None = None,
    engine: str = "population",
    options: PopulationOptions | None = None,
    measured: bool = True,
) -> BatchResult:
    """Run every parameter set of ``params`` for ``n_steps`` control steps.

    Parameters
    ----------
    controller
        Any :class:`~oscillators.controllers.base.Controller`.
    params
        Population, shape ``(M, n_params)`` (or one vector).
    n_steps
        Control steps per member (``engine="casadi"``: a multiple of ``chunk`` when
        longer than it).
    dt
        Control step (s).
    limits
        Servo-safe settings.
    plant
        The stand-in body (a first-order servo lag); ``ServoLag(0)`` is ideal tracking.
    chunk
        Steps per compiled block (``engine="casadi"`` only).
    threads
        ``"population"``: threads of the kernel (``None``: all cores from
        ``options.thread_threshold`` member-steps on, while the cores are free);
        ``"casadi"``: threads of CasADi's map
        (``None``: 1).
    engine
        ``"population"`` (default): the population-major SIMD kernel of
        :mod:`oscillators.population` (prepare and steps); ``"casadi"``: the scalar compiled
        block mapped member by member (the reference the kernel is tested against).
    options
        Math, threads and compiler of the population kernel (default
        ``PopulationOptions(math="simd", compile=controller.options)``).
    measured
        Also return the plant positions (``False``: ``BatchResult.measured`` is ``None``,
        which halves the memory written by the population engine).
    """
    limits = limits or ServoLimits()
    plant = plant or ServoLag()
    if engine not in ENGINES:
        raise ControllerParameterError(f"engine must be one of {ENGINES}, got {engine!r}")
    ps = controller.layout.validate_batch(params)
    m, nm = ps.shape[0], controller.n_modules
    if n_steps < 1:
        raise ControllerParameterError(f"n_steps must be >= 1, got {n_steps}")
    if engine == "population":
        opts = options or PopulationOptions(compile=controller.options)
        prep, kern = population_kernels(controller, opts)
        qs = controller.population_prepare(ps, opts)
        if qs is not None:
            pass
        elif prep is not None:
            _, (qs,) = prep.run(np.zeros((m, 0)), [ps], 1, threads=threads)
            qs = qs[:, 0, :]
        else:
            qs = np.asarray(controller.compiled_prepare.map(m)(ps.T)).T
        z0 = controller.initial_states(qs)
        w0 = np.hstack([z0, np.zeros((m, 2 * nm))])  # [x, u_prev = 0, y = 0]
        shared = [None, [dt], limits.vector(nm), [plant.decay(dt)]]
        _, (u_out, y_out) = kern.run(
            w0, [qs, *shared], n_steps, outputs=(True, measured), threads=threads
        )
        t = np.arange(n_steps) * dt
        meta = {"dt": dt, "plant_tau": plant.tau, "engine": engine, "math": opts.math}
        return BatchResult(t, u_out, y_out, meta=meta)
    threads = 1 if threads is None else threads
    n = min(chunk, n_steps)
    if n_steps % n:
        raise ControllerParameterError(f"n_steps ({n_steps}) must be a multiple of chunk ({n})")
    prep = controller.compiled_prepare.map(m)
    qs = np.asarray(prep(ps.T))
    z0 = controller.initial_states(qs.T).T
    w = np.vstack([z0, np.zeros((2 * nm, m))])  # [x, u_prev = 0, y = 0]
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
    meta = {"dt": dt, "plant_tau": plant.tau, "engine": engine}
    return BatchResult(t, u_out, y_out if measured else None, meta=meta)
