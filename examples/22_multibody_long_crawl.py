"""Stability of long crawling runs at the default settings (issue 4, Deliver 4).

Minibot, Y-bot and Lizard crawl for 100 s with their first validation gait at the default step
and contact, without any tuning. Every 0.1 s the marker position, kinetic and potential energy,
the largest corner penetration and the hinge tracking error are sampled. Writes
``long_crawl_<robot>.csv``, ``long_crawl.png`` and ``long_crawl_summary.json`` with the checks:
no divergence, penetration below 0.5 mm, kinetic energy below that of the whole robot moving at
0.5 m/s (no energy blow-up), the robot still upright and crawling at a steady pace (second half
within 30 % of the first half).
"""

from __future__ import annotations

from pathlib import Path

from _common import cli, save_csv, save_figure, save_json

from multibody import (
    TRACE_COLUMNS,
    build_robot,
    load_morphology,
    monitored_crawl,
    validation_gaits,
)

ROBOTS = ("minibot", "ybot", "lizard")
MAX_PENETRATION_M = 5e-4
MAX_SPEED_M_S = 0.5


def checks(s: dict, mass: float) -> dict:
    """Pass/fail of the stability criteria for one run's summary (robot mass in kg)."""
    # KE_max = m v_max^2 / 2
    return {
        "penetration_ok": s["max_penetration_m"] < MAX_PENETRATION_M,
        "energy_ok": s["max_kinetic_J"] < 0.5 * mass * MAX_SPEED_M_S**2,
        "upright": s["upright"],
        "steady_pace": abs(s["second_half_m"] - s["first_half_m"]) < 0.3 * s["first_half_m"],
    }


def plot(traces, path: Path) -> Path:
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for tr in traces:
        t = tr.column("t_s")
        d = np.hypot(tr.column("x_m") - tr.column("x_m")[0], tr.column("y_m") - tr.column("y_m")[0])
        axes[0].plot(t, d, label=f"{tr.name} ({tr.gait})")
        axes[1].plot(t, 1e3 * tr.column("kinetic_J"))
        axes[2].plot(t, 1e6 * tr.column("penetration_m"))
    axes[0].set_ylabel("distance (m)")
    axes[1].set_ylabel("kinetic energy (mJ)")
    axes[2].set_ylabel("max penetration (um)")
    axes[2].set_xlabel("time (s)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


def run(out_dir: Path, short: bool = False, robots=ROBOTS, duration: float | None = None) -> dict:
    """Crawl each robot (100 s; short: Minibot for 8 s) and write CSV, PNG and JSON."""
    out_dir = Path(out_dir)
    if short:
        robots, duration = ("minibot",), duration or 8.0
    duration = duration or 100.0
    traces, summary = [], {"duration_s": duration, "runs": {}}
    for name in robots:
        morph = load_morphology(name)
        sim = build_robot(morph)
        tr = monitored_crawl(sim, validation_gaits(name)[0], duration)
        save_csv(out_dir / f"long_crawl_{name}.csv", list(TRACE_COLUMNS), tr.table.tolist())
        s = tr.summary()
        mass = sum(p.part_type.mass for p in morph.parts)
        s["mass_kg"] = mass
        s["checks"] = checks(s, mass)
        summary["runs"][name] = s
        traces.append(tr)
    plot(traces, out_dir / "long_crawl.png")
    summary["all_ok"] = all(all(r["checks"].values()) for r in summary["runs"].values())
    save_json(out_dir / "long_crawl_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
