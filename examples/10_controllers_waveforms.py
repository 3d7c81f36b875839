"""Waveform families of the feature-based linear periodic function (thesis figs 4.3-4.10 style).

Panels: symmetric/asymmetric triangles (symmetry E), dual halves, width, skew and
squareness. Writes ``waveforms.png``, ``waveforms.csv`` (one column per curve) and
``summary.json`` (range and period of each curve) into ``out_dir``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from oscillators.controllers import FULL_NAMES, feature_waveform

IDX = {n: k for k, n in enumerate(FULL_NAMES)}


def _full(**kw: float) -> np.ndarray:
    f = np.array([0.5, 0.5, 0, 0, 1, 1, 0.5, 0.5, 1, 1, 0, 0, 1.0])
    for k, v in kw.items():
        f[IDX[k]] = v
    return f


def mirrored(e: float) -> dict:
    """Dual halves off: the lower lobe mirrors the upper one."""
    return {"E_up": e, "E_down": -e}


PANELS = {
    "symmetry (fig 4.3)": {
        "E = 0": _full(),
        "E = +0.9": _full(**mirrored(0.9)),
        "E = -0.9": _full(**mirrored(-0.9)),
    },
    "dual halves (fig 4.5)": {
        "A 0.5/0.2, E 0.5/-0.5": _full(A_down=0.2, E_up=0.5, E_down=-0.5),
        "A 0.3/0.6, E -0.6/0.2": _full(A_up=0.3, A_down=0.6, E_up=-0.6, E_down=0.2),
    },
    "width (fig 4.7)": {
        "alpha = 1": _full(),
        "alpha = 0.5": _full(alpha_up=0.5, alpha_down=0.5),
    },
    "skew (fig 4.8)": {
        "gamma = 0.9": _full(alpha_up=0.5, alpha_down=0.5, gamma_up=0.9, gamma_down=0.9),
        "gamma = 0.1": _full(alpha_up=0.5, alpha_down=0.5, gamma_up=0.1, gamma_down=0.1),
    },
    "squareness (fig 4.10)": {
        "q = 1": _full(),
        "q = 0.5": _full(q_up=0.5, q_down=0.5),
        "q = 0.1": _full(q_up=0.1, q_down=0.1),
    },
}


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Evaluate and plot every waveform family; return the summary."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t = np.linspace(0.0, 2.0, 201 if short else 2001)
    curves, summary = {}, {}
    fig, axes = plt.subplots(len(PANELS), 1, figsize=(7, 2.0 * len(PANELS)), sharex=True)
    for ax, (panel, members) in zip(axes, PANELS.items(), strict=True):
        for label, full in members.items():
            y = feature_waveform(t, full)
            curves[f"{panel}: {label}"] = y
            summary[f"{panel}: {label}"] = {
                "min_rad": float(y.min()),
                "max_rad": float(y.max()),
                "period_s": float(full[IDX["D"]]),
            }
            ax.plot(t, y, label=label)
        ax.set_title(panel, fontsize=9)
        ax.set_ylabel("rad")
        ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, out / "waveforms.png")
    rows = ([f"{x:.6g}", *(f"{c[k]:.6g}" for c in curves.values())] for k, x in enumerate(t))
    save_csv(out / "waveforms.csv", ["t_s", *curves], rows)
    result = {"n_curves": len(curves), "curves": summary}
    save_json(out / "summary.json", result)
    return result


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
