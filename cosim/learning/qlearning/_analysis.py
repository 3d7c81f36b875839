"""Oscillation characteristics of a learnt gait (thesis Tables 6.2-6.8)."""

from __future__ import annotations

import numpy as np
from scipy.signal import hilbert

__all__ = ["oscillation_table", "phase_differences"]


def oscillation_table(t: np.ndarray, q: np.ndarray, names: tuple[str, ...]) -> dict[str, dict]:
    """Amplitude, offset, range (deg) and frequency (Hz) of each module's trajectory.

    Amplitude = half the range (max - min), offset = mean, frequency = the strongest non-zero
    component of the mean-free trajectory's spectrum (uniformly sampled ``t``, s; ``q`` rad).
    """
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    out = {}
    for i, name in enumerate(names):
        x = q[:, i]
        rng = float(np.ptp(x)) if x.size else 0.0
        spec = np.abs(np.fft.rfft(x - x.mean()))
        freqs = np.fft.rfftfreq(x.size, dt)
        f = float(freqs[1 + int(np.argmax(spec[1:]))]) if spec.size > 1 else 0.0
        out[name] = {
            "amplitude_deg": float(np.degrees(rng / 2)),
            "offset_deg": float(np.degrees(x.mean())),
            "range_deg": float(np.degrees(rng)),
            "frequency_hz": f,
        }
    return out


def phase_differences(q: np.ndarray, names: tuple[str, ...]) -> dict[str, dict]:
    """Mean and SD (deg) of the phase difference of every module pair (Hilbert phases).

    The circular mean is used; the SD is the circular standard deviation
    ``sqrt(-2 ln R)``, R the mean resultant length.
    """
    q = np.asarray(q, dtype=float)
    x = q - q.mean(axis=0)
    ph = np.angle(hilbert(x, axis=0))
    out = {}
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            z = np.exp(1j * (ph[:, i] - ph[:, j]))
            m = z.mean()
            r = min(abs(m), 1.0)
            out[f"{names[i]}-{names[j]}"] = {
                "mean_deg": float(np.degrees(np.angle(m))),
                "sd_deg": float(np.degrees(np.sqrt(-2 * np.log(r)))) if r > 0 else float("inf"),
            }
    return out
