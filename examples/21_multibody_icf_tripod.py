"""Thesis 3.3.1, Tables 3.20-3.22: Intra-Configuration Force in the Tripod.

Modules M1 and M2 oscillate (amplitude pi/4, 1 Hz) in phase, in anti-phase, and with phase
differences 0..180 deg in 30 deg steps while M3 is held at 0; one module alone oscillating while
two are held; and the in-phase case over a sweep of the ground's coefficient of friction.
Each held module is summarised by its angle's mean and SD (the thesis's measure) and its servo
torque's mean, SD and median per-cycle peak. Writes ``icf_tripod_cases.csv``,
``icf_tripod_phase.csv``, ``icf_tripod_cof.csv``, three PNG bar charts and
``icf_tripod_summary.json``.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

from _common import cli, save_csv, save_json

from multibody import SimSettings, build_robot, icf_experiment, load_morphology


def _helpers():
    path = Path(__file__).with_name("20_multibody_icf_minibot.py")
    spec = importlib.util.spec_from_file_location("_icf_minibot", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("_icf_minibot", mod)
    spec.loader.exec_module(mod)
    return mod


def run(out_dir: Path, short: bool = False) -> dict:
    """Run the Tripod ICF experiments; write CSV + PNG + JSON; return the summary."""
    helpers = _helpers()
    bar_chart, held_stats, header = helpers.bar_chart, helpers.held_stats, helpers.STATS_HEADER
    out_dir = Path(out_dir)
    duration = 4.0 if short else 20.0
    a = math.pi / 4
    morph = load_morphology("tripod")
    sim = build_robot(morph)
    cof0 = sim.settings.cof
    runs = {}  # (M2 phase in deg, COF) -> result of M1 and M2 oscillating; each run done once

    def pair(phase_deg: float, cof: float):
        if (phase_deg, cof) not in runs:
            robot = sim if cof == cof0 else build_robot(morph, SimSettings(cof=cof))
            ph = {"m2": math.radians(phase_deg)}
            runs[phase_deg, cof] = icf_experiment(robot, {"m1": a, "m2": a}, ph, duration=duration)
        return runs[phase_deg, cof]

    cases = {
        "in phase": pair(0, cof0),
        "anti-phase": pair(180, cof0),
        "M1 alone": icf_experiment(sim, {"m1": a}, duration=duration),
    }
    rows = []
    for label, r in cases.items():
        for i, name in enumerate(r.held):
            rows.append([label, name, *held_stats(r, i)])
    save_csv(out_dir / "icf_tripod_cases.csv", ["case", "held", *header], rows)
    m3 = [(label, held_stats(r, r.held.index("m3"))) for label, r in cases.items()]
    bar_chart(
        [x[0] for x in m3], [x[1] for x in m3], "Tripod ICF on M3", out_dir / "icf_tripod_cases.png"
    )

    m3_header = [f"m3_{h}" for h in header]
    phases = (0, 90, 180) if short else (0, 30, 60, 90, 120, 150, 180)
    prow = [[p, *held_stats(pair(p, cof0), 0)] for p in phases]
    save_csv(out_dir / "icf_tripod_phase.csv", ["phase_deg", *m3_header], prow)
    bar_chart(
        [f"{p} deg" for p, *_ in prow],
        [r[1:] for r in prow],
        "Tripod ICF on M3 vs phase difference M1-M2",
        out_dir / "icf_tripod_phase.png",
    )

    cofs = (0.2, 0.8) if short else (0.2, 0.4, 0.6, 0.8, 1.0, 1.2)
    crow = [[c, *held_stats(pair(0, c), 0)] for c in cofs]
    save_csv(out_dir / "icf_tripod_cof.csv", ["cof", *m3_header], crow)
    bar_chart(
        [f"COF {c}" for c, *_ in crow],
        [r[1:] for r in crow],
        "Tripod ICF on M3 vs friction (in phase)",
        out_dir / "icf_tripod_cof.png",
    )

    import numpy as np

    def stats(row) -> dict:
        return dict(zip(header, row, strict=True))

    summary = {
        "duration_s": duration,
        "m3_sd_in_phase_deg": m3[0][1][1],
        "m3_sd_anti_phase_deg": m3[1][1][1],
        "m3_mean_in_phase_deg": m3[0][1][0],
        "m3_mean_anti_phase_deg": m3[1][1][0],
        "m3_torque_peak_in_phase_mNm": m3[0][1][4],
        "m3_torque_peak_anti_phase_mNm": m3[1][1][4],
        "phase_sweep": {str(r[0]): stats(r[1:]) for r in prow},
        "cof_sweep": {str(r[0]): stats(r[1:]) for r in crow},
        "cof_sd_correlation": float(np.corrcoef([r[0] for r in crow], [r[2] for r in crow])[0, 1]),
    }
    save_json(out_dir / "icf_tripod_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
