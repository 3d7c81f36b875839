"""Least-squares fit of the feature waveform to a sampled joint trajectory.

The waveform is piecewise linear, so the cost has kinks and many local minima (mostly in
the phase). :func:`fit_waveform` therefore runs a bounded trust-region least-squares
(scipy ``least_squares``, ``trf``) from several starts -- a grid of phases crossed with
random shapes drawn from a seeded generator, amplitudes and offset from the data's range --
and refines the best one with tighter tolerances. The period is either given (held fixed)
or estimated from the autocorrelation and then refined.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from .errors import FitError
from .waveform import Features, feature_layout, feature_map, feature_waveform

__all__ = ["WaveformFit", "canonical_form", "estimate_period", "fit_waveform"]


@dataclass
class WaveformFit:
    """Result of :func:`fit_waveform`.

    Attributes
    ----------
    params
        Fitted values by name (rad, s, 1).
    vector
        The same in the layout order of ``feature_layout(features)``.
    full
        The 13 full waveform values.
    rms
        Residual RMS (rad).
    success
        Whether the final refinement converged (scipy's status > 0).
    message
        scipy's message of the final refinement.
    n_starts
        Starts tried.
    start_rms
        Residual RMS reached from each start (rad).
    """

    params: dict[str, float]
    vector: np.ndarray
    full: np.ndarray
    rms: float
    success: bool
    message: str
    n_starts: int
    start_rms: np.ndarray = field(repr=False)

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """The fitted waveform at times ``t`` (s), in rad."""
        return feature_waveform(t, self.full)


def estimate_period(t: np.ndarray, y: np.ndarray) -> float:
    """Period (s) of a uniformly sampled signal from the first autocorrelation peak."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    dt = np.median(np.diff(t))
    z = y - y.mean()
    n = z.size
    spec = np.fft.rfft(z, 2 * n)
    ac = np.fft.irfft(spec * np.conj(spec))[:n]
    ac /= ac[0] if ac[0] > 0 else 1.0
    # first local maximum after the first zero crossing
    neg = np.flatnonzero(ac < 0)
    if neg.size == 0:
        raise FitError("cannot estimate a period: the signal does not repeat within the window")
    k0 = neg[0]
    k = k0 + int(np.argmax(ac[k0 : max(k0 + 1, n - n // 10)]))
    if 0 < k < n - 1:  # parabolic refinement of the peak
        a, b, c = ac[k - 1], ac[k], ac[k + 1]
        denom = a - 2 * b + c
        k = k + (0.5 * (a - c) / denom if denom != 0 else 0.0)
    return float(k * dt)


def canonical_form(p: np.ndarray, features: Features | None = None) -> np.ndarray:
    """The unique representative of a waveform with ``A_up + A_down >= 0`` and ``C`` in [0, D).

    Shifting ``C`` by half a period and exchanging the lobes (negated) gives the same
    waveform; the fitter reports the representative with the larger upper amplitude.
    """
    features = features or Features()
    layout = feature_layout(features)
    p = np.array(p, dtype=float)
    names = layout.names
    i_c, i_d = layout.index("C"), layout.index("D")
    a_up = p[layout.index("A_up")]
    a_dn = p[layout.index("A_down")] if "A_down" in names else a_up
    if a_up + a_dn < 0:
        if features.dual:
            for kind in ("A", "E", "alpha", "gamma", "q"):
                if f"{kind}_up" in names:
                    i, j = layout.index(f"{kind}_up"), layout.index(f"{kind}_down")
                    p[i], p[j] = p[j], p[i]
            for kind in ("A_up", "A_down"):
                p[layout.index(kind)] *= -1
        else:
            p[layout.index("A_up")] *= -1
            if "E_up" in names:
                p[layout.index("E_up")] *= -1
            if "gamma_up" in names:
                p[layout.index("gamma_up")] = 1 - p[layout.index("gamma_up")]
        p[i_c] += p[i_d] / 2
    p[i_c] = np.mod(p[i_c], p[i_d])
    return p


def _check(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t, y = np.asarray(t, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()
    if t.shape != y.shape:
        raise FitError(f"t and y must have the same length, got {t.size} and {y.size}")
    if t.size < 20:
        raise FitError(f"need at least 20 samples to fit a waveform, got {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise FitError("t and y must be finite (found NaN or inf in the target trajectory)")
    if np.any(np.diff(t) <= 0):
        raise FitError("t must be strictly increasing")
    return t, y


def fit_waveform(
    t: np.ndarray,
    y: np.ndarray,
    features: Features | None = None,
    period: float | None = None,
    fixed: Mapping[str, float] | None = None,
    n_starts: int = 24,
    seed: int = 0,
) -> WaveformFit:
    """Fit the waveform with the given free ``features`` to samples ``y(t)``.

    Parameters
    ----------
    t
        Sample times (s), increasing; one or more periods.
    y
        Joint angles (rad).
    features
        Free features (the rest held neutral).
    period
        Known period (s), held fixed; ``None`` estimates it and fits it within +-10 %.
    fixed
        Other parameters to hold at given values (e.g. ``{"C": 0.0}``).
    n_starts
        Number of starts (phase grid x random shapes).
    seed
        Seed of the random starts.
    """
    t, y = _check(t, y)
    features = features or Features()
    layout = feature_layout(features)
    m, c = feature_map(features)
    fixed = dict(fixed or {})
    d = float(period) if period is not None else estimate_period(t, y)
    if not np.isfinite(d) or d <= 0:
        raise FitError(f"period must be > 0 s, got {d}")
    lo, hi = layout.bounds()
    idx_d, idx_c = layout.index("D"), layout.index("C")
    if period is not None:
        fixed["D"] = d
    else:
        lo[idx_d], hi[idx_d] = max(lo[idx_d], 0.9 * d), min(hi[idx_d], 1.1 * d)
    lo[idx_c], hi[idx_c] = -d, 2 * d
    fixed_idx = np.array([layout.index(k) for k in fixed], dtype=int)
    free = np.setdiff1d(np.arange(len(layout)), fixed_idx)
    base = layout.defaults()
    base[idx_d] = d
    for k, v in fixed.items():
        base[layout.index(k)] = v

    def model(z: np.ndarray) -> np.ndarray:
        p = base.copy()
        p[free] = z
        return feature_waveform(t, m @ p + c)

    def resid(z: np.ndarray) -> np.ndarray:
        return model(z) - y

    rng = np.random.default_rng(seed)
    mid, half = (y.max() + y.min()) / 2, max((y.max() - y.min()) / 2, 1e-6)
    starts = []
    for k in range(n_starts):
        p = base.copy()
        for name in layout.names:
            j = layout.index(name)
            if name in fixed:
                continue
            if name.startswith("A_"):
                p[j] = half * rng.uniform(0.7, 1.3) * (1 if name == "A_up" or k % 4 else -1)
            elif name == "B":
                p[j] = mid
            elif name == "C":
                p[j] = d * k / n_starts
            elif k > 0:
                p[j] = rng.uniform(lo[j], hi[j])
        starts.append(np.clip(p[free], lo[free], hi[free]))
    fits = []
    for z0 in starts:
        r = least_squares(resid, z0, bounds=(lo[free], hi[free]), method="trf",
                          x_scale="jac", diff_step=1e-4, max_nfev=400)  # fmt: skip
        fits.append(r)
    start_rms = np.array([np.sqrt(np.mean(r.fun**2)) for r in fits])
    best = fits[int(np.argmin(start_rms))]
    final = least_squares(resid, best.x, bounds=(lo[free], hi[free]), method="trf",
                          x_scale="jac", diff_step=1e-6, ftol=1e-12, xtol=1e-12,
                          max_nfev=2000)  # fmt: skip
    if np.mean(final.fun**2) > np.mean(best.fun**2):
        final = best
    p = base.copy()
    p[free] = final.x
    p = canonical_form(p, features)
    rms = float(np.sqrt(np.mean(final.fun**2)))
    return WaveformFit(
        params=dict(zip(layout.names, map(float, p), strict=True)),
        vector=p,
        full=m @ p + c,
        rms=rms,
        success=bool(final.status > 0),
        message=str(final.message),
        n_starts=len(starts),
        start_rms=start_rms,
    )
