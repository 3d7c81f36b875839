"""Phase-locking sweeps: many parameter sets of one CPG simulated and analysed at once.

:meth:`CpgNetwork.sweep` runs every parameter set (weights, biases, amplitudes,
frequencies, gains) from its initial state for ``duration`` seconds of fixed-step Euler (or
RK4) in a population kernel (:mod:`oscillators.population`) and analyses the phases *while
it integrates*, so no trajectory is stored (10,000 sets x 2,000 steps x 5 phases would be
800 MB). Per set it returns what :mod:`oscillators.analysis` computes from a stored run:

* ``lags``, ``lag_sd``: circular mean and SD of the wrapped ``phi_j - phi_i`` of every
  coupling ``(i, j)`` of the graph over the analysis window (default: the last half of the
  record), as :func:`~oscillators.analysis.phase_differences`;
* ``convergence_time`` (s) and ``cycles``: the first time from which every coupling stays
  within ``tol`` of its desired lag ``varphi_ij`` to the end, as
  :func:`~oscillators.analysis.cycles_to_converge` (``inf`` when the end is not within
  ``tol``); ``cycles`` uses the mean intrinsic frequency ``mean(omega) / 2 pi``;
* ``converged``: the desired pattern was reached and kept; ``phase_locked``: every lag's
  circular SD over the window is below ``sd_tol`` (locked to *some* pattern);
  ``locked``: both.

:func:`numpy_sweep` is the same computation in numpy vectorised over the population: the
independent reference of the tests and the baseline of ``benchmarks/bench_cpg.py``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .cpg import _couplings, euler_step_shared
from .errors import ParameterError
from .integrate import discrete_step
from .population import PopulationKernel, PopulationOptions

__all__ = ["SweepResult", "check_sets", "numpy_sweep", "parameter_sets", "run_sweep", "sweep_step"]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class SweepResult:
    """Phase-locking analysis of every parameter set of a sweep (see the module docstring).

    Attributes
    ----------
    params
        Parameter vectors, shape ``(M, n_params)``.
    pairs
        ``(i, j)`` oscillator indices of each coupling of the graph.
    desired
        Desired lags ``varphi_ij`` (rad), ``(M, P)``.
    lags, lag_sd
        Circular mean and SD of ``phi_j - phi_i`` over the window (rad), ``(M, P)``.
    lag_error
        ``wrap(lags - desired)`` (rad), ``(M, P)``.
    final_lags
        Wrapped ``phi_j - phi_i`` at the end (rad), ``(M, P)``.
    convergence_time, cycles
        Seconds (and cycles of the mean intrinsic frequency) until every lag stays within
        ``tol`` of its desired value; ``inf`` if not converged. ``(M,)``.
    converged, phase_locked
        ``(M,)`` flags (see the module docstring); :attr:`locked` is both.
    x_end
        Final states ``(M, 5 N)``.
    settings
        ``duration``, ``dt``, ``method``, ``tol``, ``sd_tol``, ``window`` (s), ``n_steps``.
    """

    params: np.ndarray
    pairs: tuple[tuple[int, int], ...]
    desired: np.ndarray
    lags: np.ndarray
    lag_sd: np.ndarray
    lag_error: np.ndarray
    final_lags: np.ndarray
    convergence_time: np.ndarray
    cycles: np.ndarray
    converged: np.ndarray
    phase_locked: np.ndarray
    x_end: np.ndarray
    settings: dict = field(default_factory=dict)

    @property
    def locked(self) -> np.ndarray:
        """Converged to the desired pattern and phase locked over the window."""
        return self.converged & self.phase_locked

    def __len__(self) -> int:
        return self.params.shape[0]


def _wrap_sx(a):
    # wrap to [-pi, pi): (a + pi) - 2 pi floor((a + pi) / (2 pi)) - pi
    b = a + math.pi
    return b - TWO_PI * ca.floor(b / TWO_PI) - math.pi


def _wrap(a: np.ndarray) -> np.ndarray:
    b = np.asarray(a) + math.pi
    return b - TWO_PI * np.floor(b / TWO_PI) - math.pi


def _pairs(net) -> tuple[tuple[tuple[int, int], ...], list[int]]:
    """Couplings ``(i, j)`` and the parameter index of each one's forward bias."""
    n, e = net.n, net.layout.n_edges
    pairs, idx, k = [], [], 0
    for c in net.graph.couplings:
        pairs.append((net.graph.index(c.i), net.graph.index(c.j)))
        idx.append(3 * n + 2 + e + k)
        k += 2 if c.bidirectional else 1
    return tuple(pairs), idx


def antisymmetric(net, ps: np.ndarray) -> bool:
    """Whether every reverse bias is exactly minus its forward bias in every set."""
    e0 = 3 * net.n + 2 + net.layout.n_edges
    return all(
        np.array_equal(ps[:, e0 + r], -ps[:, e0 + f])
        for _i, _j, f, r in _couplings(net)
        if r is not None
    )


def sweep_step(net, method: str = "euler", shared_sines: bool = True) -> ca.Function:
    """One step of network and analysis: ``(s, p, k, dt, k_window, cos_tol) -> s_next``.

    ``s = [x (5N), last_bad, sum cos u (P), sum sin u (P)]`` with ``u_c = (phi_j - phi_i)
    - varphi_c`` per coupling: the network state, the last sample outside ``tol`` of the
    desired lags (``|wrap(u_c)| >= tol``, tested as ``cos u_c <= cos tol``), and the sums
    over the samples from ``k_window`` on. Step ``k`` analyses sample ``k`` (its input
    state) and advances to sample ``k + 1``; the caller analyses the last sample. With
    ``shared_sines`` (explicit Euler, antisymmetric biases) the coupling sines are shared
    between the two directions and with the analysis.
    """
    n = net.n
    pairs, bidx = _pairs(net)
    npair = len(pairs)
    s = ca.SX.sym("s", 5 * n + 1 + 2 * npair)
    p = ca.SX.sym("p", net.n_params)
    k, dt = ca.SX.sym("k"), ca.SX.sym("dt")
    k_win, ctol = ca.SX.sym("k_window"), ca.SX.sym("cos_tol")
    x = s[: 5 * n]
    last_bad = s[5 * n]
    sc, ss = s[5 * n + 1 : 5 * n + 1 + npair], s[5 * n + 1 + npair :]
    if shared_sines and method == "euler":
        xn, us, sin_u = euler_step_shared(net, x, p, dt)
    else:
        ode = net.ode if net.ode.is_a("SXFunction") else net.ode.expand()
        xn = discrete_step(ode, method)(x, p, dt)
        us = [(x[5 * j] - x[5 * i]) - p[bq] for (i, j), bq in zip(pairs, bidx, strict=True)]
        sin_u = [ca.sin(u) for u in us]
    if npair:
        cos_u = [ca.cos(u) for u in us]
        worst = cos_u[0]
        for c in cos_u[1:]:
            worst = ca.fmin(worst, c)
        last_bad_next = ca.if_else(worst <= ctol, k, last_bad)
        inside = k >= k_win
        sc_next = sc + ca.if_else(inside, ca.vertcat(*cos_u), 0)
        ss_next = ss + ca.if_else(inside, ca.vertcat(*sin_u), 0)
    else:
        last_bad_next, sc_next, ss_next = last_bad, sc, ss
    tag = "shared" if (shared_sines and method == "euler") else "generic"
    return ca.Function(
        f"cpg_sweep_{n}_{method}_{tag}",
        [s, p, k, dt, k_win, ctol],
        [ca.vertcat(xn, last_bad_next, sc_next, ss_next)],
        ["s", "p", "k", "dt", "k_window", "cos_tol"],
        ["s_next"],
    )


def _settings(duration: float, dt: float, tol: float, sd_tol: float, window: float):
    for name, v in (("duration", duration), ("dt", dt), ("tol", tol), ("sd_tol", sd_tol)):
        if not (math.isfinite(v) and v > 0):
            raise ParameterError(f"sweep {name} must be finite and > 0, got {v}")
    if not 0 <= window < 1:
        raise ParameterError(
            f"sweep window must be in [0, 1) (fraction of the record before the analysis "
            f"window), got {window}"
        )
    if tol >= math.pi:
        raise ParameterError(f"sweep tol must be < pi rad, got {tol}")
    n_steps = int(round(duration / dt))
    if n_steps < 1 or abs(n_steps * dt - duration) > 1e-9 * max(1.0, duration):
        raise ParameterError(
            f"sweep duration ({duration} s) must be a positive multiple of dt ({dt} s)"
        )
    t = np.arange(n_steps + 1) * dt
    # the same window test as analysis.phase_differences: t >= t0 + window (t_end - t0)
    k_win = int(np.argmax(t >= float(t[0] + window * (t[-1] - t[0]))))
    return n_steps, t, k_win


def _inputs(net, params: np.ndarray, x0: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    ps = check_sets(net, params)
    m = ps.shape[0]
    if x0 is None:
        x0s = np.zeros((m, 5 * net.n))
    else:
        x0s = np.asarray(x0, dtype=float)
        if x0s.ndim == 1:
            x0s = np.tile(net.check_state(x0s), (m, 1))
        if x0s.shape != (m, 5 * net.n) or not np.all(np.isfinite(x0s)):
            raise ParameterError(
                f"sweep initial states must be finite, shape ({5 * net.n},) or ({m}, "
                f"{5 * net.n}), got {np.shape(x0)}"
            )
    return ps, x0s


def _result(net, ps, x_end, last_bad, sc, ss, n_steps, t, k_win, settings) -> SweepResult:
    pairs, bidx = _pairs(net)
    m = ps.shape[0]
    desired = ps[:, bidx] if pairs else np.zeros((m, 0))
    count = n_steps + 1 - k_win
    zc, zs = sc / count, ss / count
    lags = np.arctan2(zs, zc)
    r = np.sqrt(zc**2 + zs**2)
    lag_sd = np.sqrt(-2.0 * np.log(np.clip(r, 1e-300, 1.0)))
    phi = x_end[:, 0::5]
    final = np.stack([_wrap(phi[:, j] - phi[:, i]) for i, j in pairs], axis=1) if pairs else desired
    converged = last_bad < n_steps
    time = np.where(converged, t[np.minimum(last_bad + 1, n_steps).astype(int)], np.inf)
    freq = ps[:, : net.n].mean(axis=1) / TWO_PI
    cycles = np.where(converged, time * freq, np.inf)
    sd_tol = settings["sd_tol"]
    locked = np.all(lag_sd < sd_tol, axis=1)
    return SweepResult(
        ps,
        pairs,
        desired,
        lags,
        lag_sd,
        _wrap(lags - desired),
        final,
        time,
        cycles,
        converged,
        locked,
        x_end,
        settings,
    )


def _initial_analysis(net, x0s: np.ndarray, ps: np.ndarray, k_win: int, tol: float):
    """``last_bad`` and the window sums of sample 0 (the initial state)."""
    pairs, bidx = _pairs(net)
    m = x0s.shape[0]
    if not pairs:
        return np.full(m, -1.0), np.zeros((m, 0)), np.zeros((m, 0))
    phi = x0s[:, 0::5]
    d = np.stack([phi[:, j] - phi[:, i] for i, j in pairs], axis=1)
    bad = np.max(np.abs(_wrap(d - ps[:, bidx])), axis=1) >= tol
    inside = 1.0 if k_win == 0 else 0.0
    return np.where(bad, 0.0, -1.0), np.cos(d) * inside, np.sin(d) * inside


def check_sets(net, params: np.ndarray) -> np.ndarray:
    """Validate parameter sets ``(M, n_params)`` in bulk; the first bad set is named."""
    ps = np.atleast_2d(np.asarray(params, dtype=float))
    if ps.ndim != 2 or ps.shape[1] != net.n_params:
        raise ParameterError(
            f"parameter sets must have shape (M, {net.n_params}) for this {net.n}-oscillator "
            f"network, got {np.shape(params)}"
        )
    n, e = net.n, net.layout.n_edges
    bad = ~np.all(np.isfinite(ps), axis=1)
    bad |= np.any(ps[:, n : 2 * n] < 0, axis=1)
    bad |= np.any(ps[:, 3 * n : 3 * n + 2] <= 0, axis=1)
    bad |= np.any(ps[:, 3 * n + 2 : 3 * n + 2 + e] < 0, axis=1)
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        net.check_parameters(ps[k], f"parameter set {k}")  # raises with the reason
    return ps


def run_sweep(
    net,
    params: np.ndarray,
    x0: np.ndarray | None = None,
    duration: float = 20.0,
    dt: float = 0.01,
    method: str = "euler",
    tol: float = 0.1,
    sd_tol: float = 0.1,
    window: float = 0.5,
    options: PopulationOptions | None = None,
) -> SweepResult:
    """Simulate and analyse every parameter set (the body of :meth:`CpgNetwork.sweep`)."""
    n_steps, t, k_win = _settings(duration, dt, tol, sd_tol, window)
    ps, x0s = _inputs(net, params, x0)
    opts = options or PopulationOptions()
    shared = method == "euler" and antisymmetric(net, ps)
    cache = net.__dict__.setdefault("_sweep_kernels", {})
    key = (method, shared, opts)
    if key not in cache:
        tag = "shared" if shared else "generic"
        name = f"cpg_sweep_n{net.n}_e{net.layout.n_edges}_{method}_{tag}_{opts.math}"
        kinds = ("member", "step", "shared", "shared", "shared")
        cache[key] = PopulationKernel(sweep_step(net, method, shared), name, kinds, opts)
    kern = cache[key]
    pairs, bidx = _pairs(net)
    npair, nx, m = len(pairs), 5 * net.n, ps.shape[0]
    s0 = np.hstack([x0s, np.full((m, 1), -1.0), np.zeros((m, 2 * npair))])
    inputs = [ps, None, [dt], [float(k_win)], [math.cos(tol)]]
    s_end, _ = kern.run(s0, inputs, n_steps)
    x_end = s_end[:, :nx]
    # sums of exp(i u) -> sums of exp(i d) = exp(i varphi) sum exp(i u)
    zu = s_end[:, nx + 1 : nx + 1 + npair] + 1j * s_end[:, nx + 1 + npair :]
    zd = zu * np.exp(1j * ps[:, bidx]) if npair else zu
    # the last sample (state after the last step), as the kernel does for the others
    last, zc, zs = _initial_analysis(net, x_end, ps, 0 if n_steps >= k_win else 1, tol)
    last_bad = np.where(last == 0, float(n_steps), s_end[:, nx])
    settings = {
        "duration": duration,
        "dt": dt,
        "method": method,
        "tol": tol,
        "sd_tol": sd_tol,
        "window_s": (float(t[k_win]), float(t[-1])),
        "n_steps": n_steps,
        "engine": "population",
        "math": opts.math,
        "shared_sines": shared,
    }
    sc, ss = zd.real + zc, zd.imag + zs
    return _result(net, ps, x_end, last_bad, sc, ss, n_steps, t, k_win, settings)


def numpy_sweep(
    net,
    params: np.ndarray,
    x0: np.ndarray | None = None,
    duration: float = 20.0,
    dt: float = 0.01,
    tol: float = 0.1,
    sd_tol: float = 0.1,
    window: float = 0.5,
) -> SweepResult:
    """:func:`run_sweep` (explicit Euler) in numpy, vectorised over the population.

    Written from the model's equations (not from the CasADi expression): the reference
    of the tests and the baseline of the benchmark.
    """
    n_steps, t, k_win = _settings(duration, dt, tol, sd_tol, window)
    ps, x0s = _inputs(net, params, x0)
    n, e = net.n, net.layout.n_edges
    directed = net.graph.directed()
    ii = np.array([d[0] for d in directed], dtype=int)
    jj = np.array([d[1] for d in directed], dtype=int)
    om, amp, off = ps[:, :n], ps[:, n : 2 * n], ps[:, 2 * n : 3 * n]
    a_r, a_x = ps[:, 3 * n : 3 * n + 1], ps[:, 3 * n + 1 : 3 * n + 2]
    w, b = ps[:, 3 * n + 2 : 3 * n + 2 + e], ps[:, 3 * n + 2 + e :]
    into = np.zeros((e, n))
    into[np.arange(e), ii] = 1.0
    pairs, bidx = _pairs(net)
    pi_, pj = np.array([q[0] for q in pairs], dtype=int), np.array([q[1] for q in pairs], dtype=int)
    want = ps[:, bidx]
    st = x0s.reshape(-1, n, 5)
    phi, r, dr, x, dx = (st[:, :, c].copy() for c in range(5))
    last, sc, ss = _initial_analysis(net, x0s, ps, k_win, tol)
    flush = 1e-280
    for k in range(n_steps):
        # dphi_i = omega_i + sum_j w_ij r_j sin(phi_j - phi_i - varphi_ij)
        dphi = om + (w * r[:, jj] * np.sin(phi[:, jj] - phi[:, ii] - b)) @ into
        ddr = a_r * (a_r / 4 * (amp - r) - dr)
        ddx = a_x * (a_x / 4 * (off - x) - dx)
        phi, r, dr, x, dx = (
            phi + dt * dphi,
            r + dt * dr,
            dr + dt * ddr,
            x + dt * dx,
            dx + dt * ddx,
        )
        for v in (phi, r, dr, x, dx):  # as discrete_step: flush the subnormal range to 0
            v[np.abs(v) < flush] = 0.0
        d = phi[:, pj] - phi[:, pi_]
        bad = np.max(np.abs(_wrap(d - want)), axis=1) >= tol
        last[bad] = k + 1
        if k + 1 >= k_win:
            sc += np.cos(d)
            ss += np.sin(d)
    x_end = np.stack([phi, r, dr, x, dx], axis=2).reshape(-1, 5 * n)
    settings = {
        "duration": duration,
        "dt": dt,
        "method": "euler",
        "tol": tol,
        "sd_tol": sd_tol,
        "window_s": (float(t[k_win]), float(t[-1])),
        "n_steps": n_steps,
        "engine": "numpy",
    }
    return _result(net, ps, x_end, last, sc, ss, n_steps, t, k_win, settings)


def _per_set(value, m: int, width: int, name: str) -> np.ndarray:
    """``value`` broadcast to ``(m, width)``.

    A scalar, ``(m,)`` per set, ``(width,)`` per element shared by all sets, or
    ``(m, width)``.
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full((m, width), float(arr))
    if arr.ndim == 1 and arr.shape[0] == m:
        return np.repeat(arr[:, None], width, axis=1)
    if arr.ndim == 1 and arr.shape[0] == width:
        return np.tile(arr, (m, 1))
    if arr.shape == (m, width):
        return arr.copy()
    raise ParameterError(
        f"{name} must be a scalar, shape ({m},) (one per set), ({width},) or ({m}, {width}); "
        f"got {arr.shape}"
    )


def parameter_sets(
    net,
    count: int | None = None,
    omega: float | Sequence[float] | np.ndarray = np.pi / 2,
    amplitude: float | Sequence[float] | np.ndarray = 0.5,
    offset: float | Sequence[float] | np.ndarray = 0.0,
    a_r: float | Sequence[float] | np.ndarray = 20.0,
    a_x: float | Sequence[float] | np.ndarray = 20.0,
    weight: float | Sequence[float] | np.ndarray | None = None,
    biases: float | Sequence[float] | np.ndarray | None = None,
) -> np.ndarray:
    """Parameter vectors of ``M`` sets, shape ``(M, n_params)``.

    The body of :meth:`CpgNetwork.parameter_sets`. Every argument is a scalar, one value
    per set ``(M,)``, one per node / coupling shared by all sets, or ``(M, N)`` /
    ``(M, C)``. ``weight`` sets both directions of each coupling (``None``: the graph's),
    ``biases`` the forward ``varphi_ij`` of each coupling (the reverse gets
    ``-varphi_ij``; ``None``: the graph's). ``count`` is ``M`` (default: the longest
    leading axis among the arguments, else 1).
    """
    n = net.n
    cs = net.graph.couplings
    nc = len(cs)
    args = {"omega": omega, "amplitude": amplitude, "offset": offset, "a_r": a_r, "a_x": a_x}
    if count is None:
        widths = [n, n, n, 1, 1, nc, nc]
        values = [*args.values(), weight, biases]
        count = max(
            [1]
            + [
                np.shape(v)[0]
                for v, wd in zip(values, widths, strict=True)
                if np.ndim(v) == 2 or (np.ndim(v) == 1 and np.shape(v)[0] != wd)
            ]
        )
    m = int(count)
    if m < 1:
        raise ParameterError(f"parameter_sets needs count >= 1, got {count}")
    base = net.parameters()
    ps = np.tile(base, (m, 1))
    ps[:, :n] = _per_set(omega, m, n, "omega")
    ps[:, n : 2 * n] = _per_set(amplitude, m, n, "amplitude")
    ps[:, 2 * n : 3 * n] = _per_set(offset, m, n, "offset")
    ps[:, 3 * n] = _per_set(a_r, m, 1, "a_r")[:, 0]
    ps[:, 3 * n + 1] = _per_set(a_x, m, 1, "a_x")[:, 0]
    e = net.layout.n_edges
    wcol, bcol, k = [], [], 0
    for c in cs:
        wcol.append([3 * n + 2 + k] + ([3 * n + 3 + k] if c.bidirectional else []))
        bcol.append((3 * n + 2 + e + k, 3 * n + 3 + e + k if c.bidirectional else None))
        k += 2 if c.bidirectional else 1
    if weight is not None:
        wv = _per_set(weight, m, nc, "weight")
        for q, cols in enumerate(wcol):
            for col in cols:
                ps[:, col] = wv[:, q]
    if biases is not None:
        bv = _per_set(biases, m, nc, "biases")
        for q, (fwd, rev) in enumerate(bcol):
            ps[:, fwd] = bv[:, q]
            if rev is not None:
                ps[:, rev] = -bv[:, q]
    return check_sets(net, ps)
