"""Fit the feature waveform to smooth joint trajectories and map a walking gait 55 -> 131.

The thesis approximated cart-table HOAP-3 trajectories by hand-tuned waveforms; those
trajectories are not part of the sources, so this example uses smooth stand-ins (a few
harmonics per joint, documented below) and fits them by least squares. It then assembles
the fitted right-leg shapes into the 55-parameter walking vector, expands it to all 10
joints (131 values) and plots the reference trajectories. Writes ``fit.png``,
``walking.png``, ``fits.csv`` and ``summary.json``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from oscillators.controllers import LEG_JOINTS, Features, WalkingController, fit_waveform

PERIOD = 1.2  # s

# stand-in right-leg trajectories: (offset, [(harmonic, cos, sin), ...]) in rad
STAND_INS = {
    "hip_roll": (0.0, [(1, 0.0, 0.08), (3, 0.0, 0.02)]),
    "hip_pitch": (-0.35, [(1, 0.25, 0.1), (2, 0.05, 0.0)]),
    "knee_pitch": (0.7, [(1, -0.2, 0.2), (2, 0.1, -0.08)]),
    "ankle_pitch": (-0.35, [(1, 0.05, -0.15), (2, -0.05, 0.04)]),
    "ankle_roll": (0.0, [(1, 0.0, -0.06), (3, 0.0, -0.015)]),
}


def stand_in(joint: str, t: np.ndarray) -> np.ndarray:
    """Smooth stand-in joint angle (rad) at times ``t`` (s)."""
    off, terms = STAND_INS[joint]
    w = 2 * math.pi / PERIOD
    return off + sum(a * np.cos(n * w * t) + b * np.sin(n * w * t) for n, a, b in terms)


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Fit each joint, build the reduced walking vector, plot and summarise."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t = np.arange(0, 2 * PERIOD, 0.01)
    features = Features(skew=False)
    fits = {j: fit_waveform(t, stand_in(j, t), features, period=PERIOD,
                            n_starts=4 if short else 16) for j in LEG_JOINTS}  # fmt: skip
    walk = WalkingController("reduced", features)
    values = {"T": PERIOD}
    for j in LEG_JOINTS[:4]:
        for name, v in fits[j].params.items():
            if name == "D":
                v = 1.0  # period ratio in the walking layout
            values[f"{name}[r_{j}]"] = v
    for name in ("A_up", "A_down"):
        values[f"{name}[r_ankle_roll]"] = fits["ankle_roll"].params[name]
    p55 = walk.layout.to_vector(values)
    p131 = walk.expand_parameters(p55)
    fig, axes = plt.subplots(len(LEG_JOINTS), 1, figsize=(7, 9), sharex=True)
    for ax, j in zip(axes, LEG_JOINTS, strict=True):
        ax.plot(t, stand_in(j, t), "k", lw=1, label="target")
        ax.plot(t, fits[j].evaluate(t), "r--", label=f"fit, RMS {fits[j].rms:.3f} rad")
        ax.set_ylabel(j, fontsize=8)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, out / "fit.png")
    n_steps = 100 if short else 300
    res = walk.simulate(p55, n_steps)
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, name in enumerate(walk.modules):
        ax.plot(res.t, res.setpoints[0, :, k], ("-" if name[0] == "r" else ":"), label=name)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("rad")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save_figure(fig, out / "walking.png")
    rows = ([j, f"{f.rms:.6g}", *(f"{v:.6g}" for v in f.params.values())] for j, f in fits.items())
    save_csv(out / "fits.csv", ["joint", "rms_rad", *fits[LEG_JOINTS[0]].params], rows)
    summary = {
        "rms_rad": {j: f.rms for j, f in fits.items()},
        "n_reduced": int(p55.size),
        "n_full": int(p131.size),
        "level_counts": {
            lv: WalkingController(lv, features).n_params for lv in ("full", "symmetric", "reduced")
        },
        "level_counts_all_features": {
            lv: WalkingController(lv).n_params for lv in ("full", "symmetric", "reduced")
        },
    }
    save_json(out / "summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
