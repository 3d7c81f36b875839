"""Thesis 3.3.1, Table 3.19: Intra-Configuration Force in the Minibot.

The Head oscillates with amplitude pi/4 at 1 Hz while the Tail is commanded to 0, then the roles
are swapped. The held module's measured angle is summarised by its mean and SD. Writes
``icf_minibot.csv``, ``icf_minibot.png`` (bar chart) and ``icf_minibot_summary.json``.
"""

from __future__ import annotations

import math
from pathlib import Path

from _common import cli, save_csv, save_figure, save_json

from multibody import build_robot, icf_experiment, load_morphology


def bar_chart(labels, means, sds, title, path):
    """Grouped bar chart: mean and SD of the held module's angle (deg) per experiment."""
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(6, 3.5))
    x = np.arange(len(labels))
    ax.bar(x - 0.2, means, 0.4, color="tab:orange", label="mean")
    ax.bar(x + 0.2, sds, 0.4, color="tab:blue", label="SD")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xticks(x, labels, rotation=20)
    ax.set_ylabel("held module angle (deg)")
    ax.set_title(title)
    ax.legend(fontsize=8)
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
        ["head oscillates, tail held", "tail", head_osc.mean_deg[0], head_osc.sd_deg[0]],
        ["tail oscillates, head held", "head", tail_osc.mean_deg[0], tail_osc.sd_deg[0]],
    ]
    save_csv(out_dir / "icf_minibot.csv", ["experiment", "held", "mean_deg", "sd_deg"], rows)
    bar_chart(
        ["head->tail", "tail->head"],
        [r[2] for r in rows],
        [r[3] for r in rows],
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
    }
    save_json(out_dir / "icf_minibot_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
