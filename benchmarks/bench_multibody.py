"""Multibody speed and accuracy: real-time factors of Minibot, Y-bot and Lizard at the default
settings, the same Y-bot body in MuJoCo (peer reference, measured in this run), and the crawl
distance error of the default and "sweep" settings against a stiff small-step reference.

Prints ``BENCH <name> <value>`` lines:

* ``minibot_rtf``, ``ybot_rtf``, ``lizard_rtf``   simulated s per wall s, default settings, one
  core, driven like a co-simulation master (set-points every 10 ms), first validation gait
* ``mujoco_ybot_rtf``                 MuJoCo twin of the same Y-bot (1 ms, implicitfast)
* ``ybot_rtf_ratio_to_mujoco``        ybot_rtf / mujoco_ybot_rtf
* ``<robot>_distance_error_vs_reference_pct``   max over the 4 validation gaits of
  |d_default - d_ref| / |d_ref| (xy crawl displacement; reference 0.5 ms, tol 1e-4)
* ``ybot_sweep_rtf``, ``ybot_sweep_distance_error_vs_reference_pct``   the softer preset

Usage: ``python benchmarks/bench_multibody.py [--quick]`` (quick: 3 s gaits, < 1 min).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _multibody_mujoco import run_mujoco_gait  # noqa: E402

from multibody import (  # noqa: E402
    SimSettings,
    build_robot,
    load_morphology,
    run_gait,
    validation_gaits,
)


def rtf(name: str, settings: SimSettings, duration: float, repeats: int) -> float:
    sim = build_robot(load_morphology(name), settings)
    gait = validation_gaits(name)[0]
    return max(run_gait(sim, gait, duration).real_time_factor for _ in range(repeats))


def distance_error(name: str, settings: SimSettings, duration: float) -> tuple[float, list]:
    morph = load_morphology(name)
    fast = build_robot(morph, settings)
    ref = build_robot(morph, SimSettings.reference(contact=settings.contact))
    rows = []
    for g in validation_gaits(name):
        a = run_gait(fast, g, duration)
        b = run_gait(ref, g, duration)
        err = 100 * np.linalg.norm(a.displacement[:2] - b.displacement[:2]) / b.distance
        rows.append((g.name, a.distance, b.distance, err))
    return max(r[3] for r in rows), rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    dur = 3.0 if args.quick else 10.0
    rep = 1 if args.quick else 3
    default = SimSettings()
    for name in ("minibot", "ybot", "lizard"):
        print(f"BENCH {name}_rtf {rtf(name, default, dur, rep):.2f}", flush=True)
    ybot = rtf("ybot", default, dur, rep)
    mj = max(
        run_mujoco_gait(load_morphology("ybot"), validation_gaits("ybot")[0], dur)[0]
        for _ in range(rep)
    )
    print(f"BENCH mujoco_ybot_rtf {mj:.2f}")
    print(f"BENCH ybot_rtf_ratio_to_mujoco {ybot / mj:.3f}")
    names = ("ybot",) if args.quick else ("ybot", "minibot", "lizard")
    for name in names:
        err, rows = distance_error(name, default, dur)
        for g, a, b, e in rows:
            print(f"# {name} {g}: default {a:.4f} m, reference {b:.4f} m, error {e:.1f} %")
        print(f"BENCH {name}_distance_error_vs_reference_pct {err:.2f}", flush=True)
    sweep = SimSettings(contact="sweep")
    print(f"BENCH ybot_sweep_rtf {rtf('ybot', sweep, dur, rep):.2f}")
    err, rows = distance_error("ybot", sweep, dur)
    for g, a, b, e in rows:
        print(f"# ybot sweep {g}: sweep {a:.4f} m, reference (sweep contact) {b:.4f} m, {e:.1f} %")
    # the sweep preset against the validated default contact (what optimisation winners face)
    morph = load_morphology("ybot")
    s_sim, r_sim = build_robot(morph, sweep), build_robot(morph, SimSettings.reference())
    worst = 0.0
    for g in validation_gaits("ybot"):
        a, b = run_gait(s_sim, g, dur), run_gait(r_sim, g, dur)
        worst = max(
            worst, 100 * np.linalg.norm(a.displacement[:2] - b.displacement[:2]) / b.distance
        )
    print(f"BENCH ybot_sweep_distance_error_vs_reference_pct {worst:.2f}")


if __name__ == "__main__":
    main()
