"""Plain-numpy reference implementations of every controller (the slow path).

Not the main path (that is the compiled step): these exist to cross-check the compiled
controllers in tests and as the baseline of ``benchmarks/bench_controllers.py``. Each is
written directly from the controller's equations in numpy, vectorised over a population
``(M, N)`` per time step, with the same servo-safe output and servo lag.
"""

from __future__ import annotations

import math

import numpy as np

from .base import Controller
from .cpg import CpgController
from .fourier import FourierController
from .inverse import InverseSinusoidalController, inverse_sinusoid
from .neural import NeuralOscillatorController
from .servo import ServoLag, ServoLimits
from .sinusoidal import SinusoidalController
from .waveform import feature_waveform
from .waveform_controller import FeatureWaveformController

__all__ = ["numpy_reference_run"]


def _modules(c: Controller, ps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Globals ``(M, G)`` and module parameters ``(M, K, N)`` of a population."""
    g, rest = ps[:, : c._n_global], ps[:, c._n_global :]
    m = rest.reshape(ps.shape[0], -1, c._n_module).transpose(0, 2, 1)
    if c.homogeneous:
        m = np.repeat(m, c.n_modules, axis=2)
    return g, m


def _fourier_phi(c: FourierController, m: np.ndarray) -> np.ndarray:
    """``max |f|`` over a period: 4096 samples, then a parabola through the best three."""
    n_s = 4096
    s = np.linspace(0, 2 * math.pi, n_s, endpoint=False)

    def absf(x: np.ndarray) -> np.ndarray:
        f = m[:, 1, :, None] + 0.0 * x
        for h in range(1, c.harmonics + 1):
            f = f + m[:, 2 * h, :, None] * np.cos(h * x) + m[:, 2 * h + 1, :, None] * np.sin(h * x)
        return np.abs(f)

    v = absf(s)
    k = np.argmax(v, axis=-1)
    y0 = np.take_along_axis(v, ((k - 1) % n_s)[..., None], -1)[..., 0]
    y1 = np.take_along_axis(v, k[..., None], -1)[..., 0]
    y2 = np.take_along_axis(v, ((k + 1) % n_s)[..., None], -1)[..., 0]
    den = y0 - 2 * y1 + y2
    off = np.where(den < 0, 0.5 * (y0 - y2) / np.where(den < 0, den, 1.0), 0.0)
    x = s[k] + off * (s[1] - s[0])
    f = m[:, 1] + 0.0 * x
    for h in range(1, c.harmonics + 1):
        f = f + m[:, 2 * h] * np.cos(h * x) + m[:, 2 * h + 1] * np.sin(h * x)
    return np.maximum(np.maximum(np.abs(f), y1), 1e-12)


def _make_update(c: Controller, ps: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """Return ``(state0, update(state, t, dt, y) -> (state, u_raw))`` for servo range lo..hi."""
    mm, n = ps.shape[0], c.n_modules
    if isinstance(c, CpgController):
        net = c.network
        full = np.stack([np.asarray(c.compiled_prepare(p)).ravel() for p in ps])
        om, amp, off = full[:, :n], full[:, n : 2 * n], full[:, 2 * n : 3 * n]
        a_r, a_x = full[:, 3 * n : 3 * n + 1], full[:, 3 * n + 1 : 3 * n + 2]
        e = net.layout.n_edges
        w, b = full[:, 3 * n + 2 : 3 * n + 2 + e], full[:, 3 * n + 2 + e :]
        ii = np.array([d[0] for d in net.graph.directed()], dtype=int)
        jj = np.array([d[1] for d in net.graph.directed()], dtype=int)
        into = np.zeros((e, n))  # coupling k acts on oscillator ii[k]
        into[np.arange(e), ii] = 1.0

        def update(s, t, dt, y):
            phi, r, dr, x, dx = s
            theta = x + r * np.cos(phi)
            coup = w * r[:, jj] * np.sin(phi[:, jj] - phi[:, ii] - b)
            dphi = om + coup @ into  # sum over the incoming couplings
            ddr = a_r * (a_r / 4 * (amp - r) - dr)
            ddx = a_x * (a_x / 4 * (off - x) - dx)
            return (phi + dt * dphi, r + dt * dr, dr + dt * ddr, x + dt * dx, dx + dt * ddx), theta

        return tuple(np.zeros((mm, n)) for _ in range(5)), update
    if isinstance(c, FeatureWaveformController):
        jp = np.stack([c.joint_parameters(p) for p in ps]).transpose(2, 0, 1)  # (13, M, N)

        def update(s, t, dt, y):
            return s, feature_waveform(t, jp)

        return (), update
    g, m = _modules(c, ps)
    if isinstance(c, SinusoidalController):
        f = g[:, :1]

        def update(s, t, dt, y):
            return s, m[:, 0] * np.sin(2 * math.pi * f * t + m[:, 2]) + m[:, 1]

        return (), update
    if isinstance(c, FourierController):
        w, inv_phi = g[:, :1], 1.0 / _fourier_phi(c, m)

        def update(s, t, dt, y):
            f = m[:, 1].copy()
            for h in range(1, c.harmonics + 1):
                f += m[:, 2 * h] * np.cos(h * w * t) + m[:, 2 * h + 1] * np.sin(h * w * t)
            return s, m[:, 0] * f * inv_phi

        return (), update
    if isinstance(c, NeuralOscillatorController):
        w_in, b_h, w_out, b_o, w_th = (m[:, k] for k in range(5))
        mid, half = (lo + hi) / 2, (hi - lo) / 2  # the servo range is fixed for a run

        def update(s, t, dt, y):
            u_last, y_prev = s
            u_new = mid + half * np.tanh(w_out * np.tanh(w_in * (y - mid) / half + b_h) + b_o)
            u = np.where(np.abs(y - y_prev) < w_th * dt, u_new, u_last)
            return (u, y.copy()), u

        return (np.zeros((mm, n)), np.zeros((mm, n))), update
    if isinstance(c, InverseSinusoidalController):
        amp, off, f, delta = (m[:, k] for k in range(4))
        period = 1 / f

        def update(s, t, dt, y):
            tau, u_last, dir_last, armed = s
            retime = (armed > 0.5) & (np.abs(y - u_last) > delta)
            t_star = inverse_sinusoid(y, -dir_last, amp, off, f)
            tau_use = np.where(retime, t_star, tau)
            ang = 2 * math.pi * f * tau_use
            u = amp * np.sin(ang) + off
            direction = np.where(np.cos(ang) >= 0, 1.0, -1.0)
            return (np.mod(tau_use + dt, period), u, direction, np.ones_like(u)), u

        z = np.zeros((mm, n))
        return (z, z.copy(), z.copy(), z.copy()), update
    raise TypeError(f"no numpy reference for {type(c).__name__}")


def numpy_reference_run(
    controller: Controller,
    params: np.ndarray,
    n_steps: int,
    dt: float = 0.01,
    limits: ServoLimits | None = None,
    plant: ServoLag | None = None,
) -> np.ndarray:
    """Set-points ``(M, n_steps, N)`` of a population, computed step by step in numpy.

    Same conventions as :meth:`Controller.simulate` (measured position in, servo-safe
    command out, first-order servo lag).
    """
    limits, plant = limits or ServoLimits(), plant or ServoLag()
    ps = controller.layout.validate_batch(params)
    mm, n = ps.shape[0], controller.n_modules
    lim = limits.vector(n)
    lo, hi, rate = lim[:n], lim[n : 2 * n], lim[2 * n]
    state, update = _make_update(controller, ps, lo, hi)
    a, step = plant.decay(dt), rate * dt
    u_prev, y = np.zeros((mm, n)), np.zeros((mm, n))
    out = np.empty((mm, n_steps, n))
    for k in range(n_steps):
        state, u_raw = update(state, k * dt, dt, y)
        # clip(clip(u_raw, u_prev -+ rate dt), lo, hi); minimum/maximum: np.clip is ~2x slower
        u = np.minimum(
            np.maximum(np.minimum(np.maximum(u_raw, u_prev - step), u_prev + step), lo), hi
        )
        out[:, k] = u
        u_prev = u
        y = u + (y - u) * a
    return out
