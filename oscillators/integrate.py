"""Fixed-step integrators compiled to C, batch evaluation, and an adaptive reference.

* :func:`discrete_step` turns a continuous ``f(x, p)`` into one explicit Euler or RK4 step.
* :class:`Simulator` compiles a block of ``chunk`` steps (one C loop,
  :func:`~oscillators.compile.compile_loop`) and a single step, and runs any number of
  steps by calling them through pre-bound buffers; parameters may change at any step (the
  state carries over, so ``theta`` stays continuous).
* :meth:`Simulator.run_batch` evaluates a population of parameter sets at once (``map`` over
  threads of the compiled block).
* :func:`reference_solution` integrates the same ODE with CVODES at tight tolerances.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ._checks import finite_vector
from .compile import BufferedCall, CompileOptions, compile_function, compile_loop
from .errors import ParameterError

__all__ = [
    "METHODS",
    "Simulator",
    "Trajectory",
    "discrete_step",
    "reference_solution",
]

METHODS = ("euler", "rk4")


FLUSH_BELOW = 1e-280


def discrete_step(
    f: ca.Function, method: str = "euler", flush_below: float = FLUSH_BELOW
) -> ca.Function:
    """One explicit step ``x_next = step(x, p, dt)`` of ``dx/dt = f(x, p)``.

    States whose magnitude falls under ``flush_below`` are set to exactly 0 after each step.
    Without this, the decaying amplitude/offset velocities of the CPG settle into a limit
    cycle of subnormal numbers under Euler and every later step runs about 7x slower
    (measured: 1.2 us instead of 0.17 us per step for 5 oscillators). 1e-280 rad is far
    below any physical meaning, so the trajectory is unchanged.

    Parameters
    ----------
    f
        Continuous right-hand side with inputs ``(x, p)``.
    method
        ``"euler"`` (explicit Euler, the paper's) or ``"rk4"`` (classical Runge-Kutta).
    flush_below
        Magnitude under which a state is flushed to 0; 0 disables flushing.
    """
    if method not in METHODS:
        raise ParameterError(f"integration method must be one of {METHODS}, got {method!r}")
    sym = ca.SX.sym if f.is_a("SXFunction") else ca.MX.sym
    x = sym("x", f.size1_in(0))
    p = sym("p", f.size1_in(1))
    dt = sym("dt")
    if method == "euler":
        # x+ = x + dt f(x, p)
        xn = x + dt * f(x, p)
    else:
        k1 = f(x, p)
        k2 = f(x + dt / 2 * k1, p)
        k3 = f(x + dt / 2 * k2, p)
        k4 = f(x + dt * k3, p)
        # x+ = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)
        xn = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    if flush_below > 0:
        xn = ca.if_else(ca.fabs(xn) < flush_below, 0, xn)
    return ca.Function(f"{f.name()}_{method}", [x, p, dt], [xn], ["x", "p", "dt"], ["x_next"])


def _block(
    step: ca.Function, out: ca.Function | None, n: int, options: CompileOptions
) -> ca.Function:
    """``n`` compiled steps: inputs ``(x0, p, dt)``, outputs ``(x_end, Y)``, ``Y`` per step."""
    sym = ca.SX.sym if step.is_a("SXFunction") else ca.MX.sym
    x, p, dt = sym("x", step.size1_in(0)), sym("p", step.size1_in(1)), sym("dt")
    xn = step(x, p, dt)
    y = out(xn) if out is not None else xn
    name = f"{step.name()}_b{n}"
    one = ca.Function(name, [x, p, dt], [xn, y], ["x0", "p", "dt"], ["x_end", "y"])
    return compile_function(one, options) if n == 1 else compile_loop(one, n, name, (), options)


@dataclass
class Trajectory:
    """A simulated run.

    Attributes
    ----------
    t
        Times (s), shape ``(n_steps + 1,)``, starting at 0.
    y
        Outputs at those times (``theta`` in rad for a CPG), shape ``(n_steps + 1, n_out)``.
    x_end
        State after the last step.
    states
        Full states per time, shape ``(n_steps + 1, n_x)``, if requested.
    """

    t: np.ndarray
    y: np.ndarray
    x_end: np.ndarray
    states: np.ndarray | None = None
    meta: dict = field(default_factory=dict)


class Simulator:
    """Compiled fixed-step simulation of ``dx/dt = f(x, p)`` with outputs ``y = g(x)``.

    Parameters
    ----------
    f
        Continuous right-hand side ``(x, p) -> dx``.
    output
        Output function ``x -> y``; ``None`` outputs the full state.
    dt
        Step (s); the paper uses 0.01.
    method
        ``"euler"`` or ``"rk4"``.
    chunk
        Steps per compiled block (one Python call per block).
    options
        Compilation settings; ``CompileOptions(fallback="vm")`` runs without a compiler.
    """

    def __init__(
        self,
        f: ca.Function,
        output: ca.Function | None = None,
        dt: float = 0.01,
        method: str = "euler",
        chunk: int = 100,
        options: CompileOptions | None = None,
    ) -> None:
        if not np.isfinite(dt) or dt <= 0:
            raise ParameterError(f"time step dt must be finite and > 0 (s), got {dt}")
        if chunk < 1:
            raise ParameterError(f"chunk must be >= 1 step, got {chunk}")
        self.f, self.output, self.dt, self.method = f, output, float(dt), method
        self.chunk = int(chunk)
        self.options = options
        self.step = discrete_step(f, method)
        self.n_x = f.size1_in(0)
        self.n_p = f.size1_in(1)
        self.n_y = output.size1_out(0) if output is not None else self.n_x
        self._fns: dict[tuple[int, bool], ca.Function] = {}
        self._bufs: dict[tuple[int, bool], BufferedCall] = {}
        self._maps: dict[tuple[int, int], ca.Function] = {}

    def function(self, n: int, states: bool = False) -> ca.Function:
        """Compiled block of ``n`` steps ``(x0, p, dt) -> (x_end, Y)``."""
        key = (n, states)
        if key not in self._fns:
            out = None if states else self.output
            self._fns[key] = _block(self.step, out, n, self.options)
        return self._fns[key]

    def stepper(self) -> BufferedCall:
        """One compiled step through pre-bound buffers (about 0.1-1 us per call).

        Write ``x`` into ``inputs[0]``, ``p`` into ``inputs[1]``, ``dt`` into ``inputs[2]``,
        call, read ``outputs[0]`` (next state) and ``outputs[1]`` (outputs after the step).
        """
        return BufferedCall(self.function(1))

    def _buffer(self, n: int, states: bool) -> BufferedCall:
        key = (n, states)
        if key not in self._bufs:
            self._bufs[key] = BufferedCall(self.function(n, states))
        return self._bufs[key]

    def _y0(self, x0: np.ndarray) -> np.ndarray:
        if self.output is None:
            return x0.copy()
        return np.asarray(self.output(x0)).ravel()

    def run(
        self,
        x0: np.ndarray,
        p: np.ndarray,
        n_steps: int,
        schedule: Sequence[tuple[int, np.ndarray]] = (),
        states: bool = False,
    ) -> Trajectory:
        """Integrate ``n_steps`` steps from ``x0``.

        Parameters
        ----------
        x0
            Initial state, shape ``(n_x,)``.
        p
            Parameters, shape ``(n_p,)``, used from step 0.
        n_steps
            Number of steps.
        schedule
            ``(step_index, p_new)`` pairs: from that step on, ``p_new`` applies. The state is
            carried over, so outputs stay continuous across changes.
        states
            Also return the full state at every time.
        """
        x0 = finite_vector(x0, self.n_x, "x0")
        p = finite_vector(p, self.n_p, "p")
        if n_steps < 0:
            raise ParameterError(f"n_steps must be >= 0, got {n_steps}")
        changes = sorted(
            (int(k), finite_vector(v, self.n_p, f"schedule[{k}]")) for k, v in schedule
        )
        n_out = self.n_x if states else self.n_y
        ys = np.empty((n_steps + 1, n_out))
        ys[0] = x0 if states else self._y0(x0)
        x = x0.copy()
        k, c = 0, 0
        while k < n_steps:
            while c < len(changes) and changes[c][0] <= k:
                p = changes[c][1]
                c += 1
            nxt = changes[c][0] if c < len(changes) else n_steps
            span = min(nxt, n_steps) - k
            n = self.chunk if span >= self.chunk else 1
            buf = self._buffer(n, states)
            buf.inputs[0][:] = x
            buf.inputs[1][:] = p
            buf.inputs[2][0] = self.dt
            buf()
            x = buf.outputs[0].copy()
            ys[k + 1 : k + 1 + n] = buf.outputs[1].reshape(n, n_out)
            k += n
        t = np.arange(n_steps + 1) * self.dt
        return Trajectory(t, ys, x, meta={"dt": self.dt, "method": self.method})

    def run_batch(
        self, x0s: np.ndarray, ps: np.ndarray, n_steps: int, threads: int = 2
    ) -> np.ndarray:
        """Simulate a population at once.

        Parameters
        ----------
        x0s
            Initial states, shape ``(M, n_x)`` (or ``(n_x,)`` shared by all).
        ps
            Parameter sets, shape ``(M, n_p)``.
        n_steps
            Steps per member; must be a multiple of ``chunk`` or smaller than it.
        threads
            Worker threads of CasADi's ``map``.

        Returns
        -------
        numpy.ndarray
            Outputs of shape ``(M, n_steps + 1, n_y)``.
        """
        ps = np.atleast_2d(np.asarray(ps, dtype=float))
        m = ps.shape[0]
        if ps.shape[1] != self.n_p:
            raise ParameterError(f"ps must have shape (M, {self.n_p}), got {ps.shape}")
        x0s = np.asarray(x0s, dtype=float)
        if x0s.ndim == 1:
            x0s = np.tile(x0s, (m, 1))
        if x0s.shape != (m, self.n_x):
            raise ParameterError(f"x0s must have shape ({m}, {self.n_x}), got {x0s.shape}")
        if not (np.all(np.isfinite(ps)) and np.all(np.isfinite(x0s))):
            raise ParameterError("x0s and ps must be finite")
        n = min(self.chunk, n_steps) if n_steps else 1
        if n_steps % n:
            raise ParameterError(
                f"n_steps ({n_steps}) must be a multiple of chunk ({self.chunk}) for batches"
            )
        key = (n, m)
        if key not in self._maps:
            self._maps[key] = self.function(n).map(m, "thread", max(1, threads))
        fmap = self._maps[key]
        buf = BufferedCall(fmap)
        out = np.empty((m, n_steps + 1, self.n_y))
        out[:, 0] = [self._y0(x) for x in x0s]
        x = x0s.T.copy()
        buf.inputs[1][:] = ps.T.ravel(order="F")
        buf.inputs[2][:] = self.dt
        for k in range(0, n_steps, n):
            buf.inputs[0][:] = x.ravel(order="F")
            buf()
            x = buf.outputs[0].reshape(m, self.n_x).T
            out[:, k + 1 : k + 1 + n] = buf.outputs[1].reshape(m, n, self.n_y)
        return out


def reference_solution(
    f: ca.Function,
    x0: np.ndarray,
    p: np.ndarray,
    t: np.ndarray,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> np.ndarray:
    """States at times ``t`` (s, increasing, ``t[0] = 0``) by CVODES (BDF, adaptive).

    Returns an array of shape ``(len(t), n_x)``; row 0 is ``x0``.
    """
    t = np.asarray(t, dtype=float)
    x = ca.MX.sym("x", f.size1_in(0))
    pp = ca.MX.sym("p", f.size1_in(1))
    dae = {"x": x, "p": pp, "ode": f(x, pp)}
    opts = {"abstol": atol, "reltol": rtol, "max_num_steps": 10**7}
    integ = ca.integrator("cpg_ref", "cvodes", dae, float(t[0]), list(t[1:]), opts)
    res = integ(x0=x0, p=p)
    xf = np.asarray(res["xf"]).T
    return np.vstack([np.asarray(x0, dtype=float)[None, :], xf])
