"""Thesis 3.3.1, Table 3.19: Intra-Configuration Force in the Minibot.

The Head oscillates with amplitude pi/4 at 1 Hz while the Tail is commanded to 0, then the roles
are swapped. The held module's measured angle is summarised by its mean and SD (the thesis's
measure), its servo torque by mean, SD and the median per-cycle peak. Writes
``icf_minibot.csv``, ``icf_minibot.png`` (bar charts) and ``icf_minibot_summary.json``.
"""

from __future__ import annotations

import math
from pathlib import Path

from _common import cli, save_csv, save_figure, save_json

from multibody import build_robot, icf_experiment, load_morphology

#: CSV columns of :func:`held_stats`: angle in deg, torque in mN m.
STATS_HEADER = ["mean_deg", "sd_deg", "torque_mean_mNm", "torque_sd_mNm", "torque_peak_mNm"]


def held_stats(r, i: int) -> list[float]:
    """Angle and torque statistics of held module ``i`` of an ICF result (deg, mN m)."""
    return [
        float(r.mean_deg[i]),
        float(r.sd_deg[i]),
        1e3 * float(r.torque_mean[i]),
        1e3 * float(r.torque_sd[i]),
        1e3 * float(r.torque_peak[i]),
    ]


def bar_chart(labels, stats, title, path):
    """Bar charts per experiment: the held module's angle mean and SD (deg), and its servo's
    torque SD and median per-cycle peak (mN m); ``stats`` rows as from :func:`held_stats`."""
    import matplotlib.pyplot as plt
    import numpy as np

    st = np.asarray(stats, dtype=float)
    fig, (ax, ax_t) = plt.subplots(1, 2, figsize=(10, 3.5))
    x = np.arange(len(labels))
    ax.bar(x - 0.2, st[:, 0], 0.4, color="tab:orange", label="mean")
    ax.bar(x + 0.2, st[:, 1], 0.4, color="tab:blue", label="SD")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_ylabel("held module angle (deg)")
    ax_t.bar(x - 0.2, st[:, 3], 0.4, color="tab:green", label="SD")
    ax_t.bar(x + 0.2, st[:, 4], 0.4, color="tab:red", label="median cycle peak")
    ax_t.set_ylabel("held servo torque (mN m)")
    for a in (ax, ax_t):
        a.set_xticks(x, labels, rotation=20)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return save_figure(fig, path)


def run(out_dir: Path, short: bool = False) -> dict:
    """Run both Minibot ICF experiments; write CSV + PNG + JSON; return the summary."""
    out_dir = Path(out_dir)
    duration = 5.0 if short else 20.0
    sim = build_robot(load_morphology("minibot"))
    a = math.pi / 4
    head_osc = icf_experiment(sim, {"head": a}, duration=duration)
    tail_osc = icf_experiment(sim, {"tail": a}, duration=duration)
    rows = [
        ["head oscillates, tail held", "tail", *held_stats(head_osc, 0)],
        ["tail oscillates, head held", "head", *held_stats(tail_osc, 0)],
    ]
    save_csv(out_dir / "icf_minibot.csv", ["experiment", "held", *STATS_HEADER], rows)
    bar_chart(
        ["head->tail", "tail->head"],
        [r[2:] for r in rows],
        "Minibot ICF (amplitude pi/4, 1 Hz)",
        out_dir / "icf_minibot.png",
    )
    summary = {
        "duration_s": duration,
        "head_on_tail_mean_deg": head_osc.mean_deg[0],
        "head_on_tail_sd_deg": head_osc.sd_deg[0],
        "tail_on_head_mean_deg": tail_osc.mean_deg[0],
        "tail_on_head_sd_deg": tail_osc.sd_deg[0],
        "sd_ratio_tail_on_head_to_head_on_tail": tail_osc.sd_deg[0] / head_osc.sd_deg[0],
        "abs_mean_ratio": abs(tail_osc.mean_deg[0]) / max(abs(head_osc.mean_deg[0]), 1e-12),
        "head_on_tail_torque_peak_mNm": rows[0][-1],
        "tail_on_head_torque_peak_mNm": rows[1][-1],
    }
    save_json(out_dir / "icf_minibot_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
