"""Multibody speed and accuracy: real-time factors of Minibot, Y-bot and Lizard at the default
settings and at the 0.2.0 defaults (same bodies, same gaits, same run), the same Y-bot body in
MuJoCo (peer reference, measured in this run, also at equal accuracy), and the crawl distance
error of the defaults against a stiff small-step reference.

Speeds are CPU time (``time.process_time``): simulated s per CPU s, one core, open-loop
set-points every 10 ms (``run_gait``: at the defaults in blocks of 16 per solver call, the
0.2.0 preset one per call); each gait is run ``repeats`` times (3, the repeats as the outer
loop), the presets interleaved, best of each, every run on a system built just before it.
Prints ``BENCH <name> <value>`` lines:

* ``minibot_rtf``, ``ybot_rtf``, ``lizard_rtf``  mean over the four validation gaits, defaults
* ``<robot>_rtf_one_setpoint_per_call``  the defaults with one set-point per solver call, as a
  co-simulation master drives them (``SimSettings.setpoint_block = 1``)
* ``<robot>_speedup_vs_v0_2``          mean over the four gaits of rtf(default) / rtf(0.2.0)
* ``mujoco_ybot_rtf``                  MuJoCo twin of the Y-bot at 1 ms (mean over the gaits)
* ``ybot_rtf_ratio_to_mujoco``         ybot_rtf / mujoco_ybot_rtf
* ``mujoco_ybot_rtf_equal_accuracy``   the twin at its largest step whose crawl (mean xy
  distance over the four gaits) is within 5 % of its own converged result (finest step)
* ``ybot_rtf_ratio_to_mujoco_equal_accuracy``  Exudyn's fastest preset (of the three) within
  5 % of its own stiff reference, against that MuJoCo figure
* ``<robot>_distance_error_vs_reference_pct``  max over the gaits of |d - d_ref| / |d_ref|
  (xy crawl displacement; reference 0.5 ms, tolerance 1e-4, the same feed)
* ``ybot_sweep_rtf``, ``ybot_sweep_distance_error_vs_reference_pct``  the softer contact preset
  (first gait), its error against the validated-contact reference
* ``<robot>_rtf_ceiling_no_contact``  the same body without contact, gravity or set-point
  changes: the engine's floor for this body
* ``yamor_snake_rtf``, ``yamor_tripod_rtf``, ``yamor_quadruped_rtf``  the YaMoR robots at the
  online searches' settings (:meth:`SimSettings.online`: every corner, gated, 5 ms), mean over
  their four validation gaits
* ``yamor_speedup_vs_before``  mean over the twelve YaMoR gaits of rtf(online) / rtf(before:
  every corner always active, 2 ms, as ``cosim.learning.OnlineRobot`` built it), interleaved
* ``yamor_<robot>_distance_error_vs_reference_pct``  max over the gaits against the stiff
  reference with every corner

Each robot's per-gait work (steps, Newton iterations, Jacobians per simulated second) is printed
as ``#`` lines, and where a target is missed, by how much.

Usage: ``python benchmarks/bench_multibody.py [--quick] [--yamor]`` (quick: 3 s gaits, one
repeat; ``--yamor``: only the YaMoR figures).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _multibody_mujoco import DIFFERENCES, run_mujoco_gait  # noqa: E402

from multibody import (  # noqa: E402
    ContactSettings,
    SimSettings,
    build_robot,
    fastest_accurate,
    largest_accurate_step,
    load_morphology,
    run_gait,
    validation_gaits,
)

ROBOTS = ("minibot", "ybot", "lizard")
YAMOR = ("yamor_snake", "yamor_tripod", "yamor_quadruped")
#: real-time factor on one quiet core, and speed-up over the 0.2.0 defaults (issue 13)
TARGET_RTF = {"minibot": 15.0, "ybot": 8.0, "lizard": 10.0}
TARGET_SPEEDUP = {"minibot": 2.0, "ybot": 2.0, "lizard": 1.5}
TARGET_RATIO_EQUAL_ACCURACY = 0.5
TOLERANCE = 0.05
#: the defaults with one set-point per solver call (a co-simulation master's way)
ONE = "one_per_call"
MUJOCO_STEPS = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)


@dataclass
class Run:
    """One gait at one setting: CPU real-time factor, xy displacement (m), work per second."""

    rtf: float
    displacement: np.ndarray
    per_s: dict


def _run(sim, gait, duration: float) -> Run:
    c0 = time.process_time()
    r = run_gait(sim, gait, duration)
    cpu = time.process_time() - c0
    st = sim.solver_statistics()
    per_s = {k: v / duration for k, v in st.items() if k != "active_contacts"}
    per_s["active_contacts"] = st["active_contacts"]  # a mean count, not a rate
    return Run(duration / cpu, r.displacement[:2], per_s)


def interleaved(name: str, presets: dict, duration: float, repeats: int) -> dict[str, list[Run]]:
    """Every validation gait at every preset, the presets interleaved, best CPU time of each.

    The repeats are the outer loop, so that the runs of one gait lie minutes apart and a slow
    spell of the machine does not spoil every run of it. Every timed run gets a system built
    just before it (untimed, 5-20 ms): the system built last in a process runs fastest
    (memory layout), and with one system per preset built in a fixed order the speed-ups over
    0.2.0 (built last) came out 2-13 % low (``docs/notes/multibody-feed.md``, "Build order").
    """
    morph = load_morphology(name)
    gaits = validation_gaits(name)
    best: dict[str, list[Run | None]] = {k: [None] * len(gaits) for k in presets}
    for _ in range(repeats):
        for i, g in enumerate(gaits):
            for k, settings in presets.items():
                r = _run(build_robot(morph, settings), g, duration)
                if best[k][i] is None or r.rtf > best[k][i].rtf:
                    best[k][i] = r
    return best


def displacements(name: str, settings: SimSettings, duration: float) -> list[np.ndarray]:
    """xy crawl displacement (m) of every validation gait of ``name``."""
    sim = build_robot(load_morphology(name), settings)
    return [run_gait(sim, g, duration).displacement[:2] for g in validation_gaits(name)]


def _work(r: Run) -> str:
    p = r.per_s
    return (
        f"{r.rtf:5.2f}x ({p['steps']:.0f} steps, {p['newton_iterations']:.0f} Newton it., "
        f"{p['jacobians']:.0f} Jacobians, {p['recoveries']:.1f} recoveries /s)"
    )


def yamor_before() -> SimSettings:
    """The YaMoR online settings before the gate and the 5 ms step: every corner always active."""
    return SimSettings(
        contact=ContactSettings(corners="all", activation_margin=None),
        max_speed=2.0,
        max_angular_speed=60.0,
        setpoint_block=1,  # one set-point per call, as OnlineRobot drives it
    )


def _counts(r: Run) -> str:
    p = r.per_s
    return (
        f"{r.rtf:5.2f}x: {p['steps']:.0f} steps, {p['newton_iterations']:.0f} Newton it., "
        f"{p['jacobians']:.0f} Jacobians, {p['discontinuous_iterations']:.0f} contact "
        f"iterations, {p['recoveries']:.2f} recoveries, {p['contact_switches']:.0f} sphere "
        f"switches per s; {p['active_contacts']:.1f} spheres active"
    )


def bench_yamor(duration: float, repeats: int) -> None:
    """The YaMoR robots at :meth:`SimSettings.online` against the settings before (same run)."""
    presets = {"online": SimSettings.online(), "before": yamor_before()}
    ref_settings = SimSettings.reference(contact=ContactSettings(corners="all")).with_(
        max_speed=2.0, max_angular_speed=60.0
    )
    ratios = []
    for name in YAMOR:
        runs = interleaved(name, presets, duration, repeats)
        ref = displacements(name, ref_settings, duration)
        errs = []
        for g, new, old, b in zip(
            validation_gaits(name), runs["online"], runs["before"], ref, strict=True
        ):
            e = 100 * np.linalg.norm(new.displacement - b) / np.linalg.norm(b)
            e_old = 100 * np.linalg.norm(old.displacement - b) / np.linalg.norm(b)
            errs.append(e)
            ratios.append(new.rtf / old.rtf)
            print(
                f"# {name} {g.name}: online {_counts(new)} | before {_counts(old)} | "
                f"{1e3 * np.linalg.norm(new.displacement):.1f} mm (before "
                f"{1e3 * np.linalg.norm(old.displacement):.1f}) vs reference "
                f"{1e3 * np.linalg.norm(b):.1f} mm, error {e:.1f} % (before {e_old:.1f} %)",
                flush=True,
            )
        print(f"BENCH {name}_rtf {np.mean([r.rtf for r in runs['online']]):.2f}")
        print(f"BENCH {name}_distance_error_vs_reference_pct {max(errs):.2f}", flush=True)
    print(f"BENCH yamor_speedup_vs_before {np.mean(ratios):.2f}", flush=True)


def report_robot(name: str, runs: dict[str, list[Run]], ref: list[np.ndarray]) -> float:
    """Per-gait lines; returns the max distance error of the defaults (percent)."""
    errs = []
    for g, new, one, old, b in zip(
        validation_gaits(name), runs["default"], runs[ONE], runs["v0_2"], ref, strict=True
    ):
        e = 100 * np.linalg.norm(new.displacement - b) / np.linalg.norm(b)
        e1 = 100 * np.linalg.norm(one.displacement - b) / np.linalg.norm(b)
        errs.append(e)
        print(
            f"# {name} {g.name}: default {_work(new)}; one set-point per call {_work(one)}; "
            f"0.2.0 {_work(old)}; {np.linalg.norm(new.displacement):.4f} m (one per call "
            f"{np.linalg.norm(one.displacement):.4f}) vs reference {np.linalg.norm(b):.4f} m, "
            f"error {e:.1f} % (one per call {e1:.1f} %)",
            flush=True,
        )
    return max(errs)


def shortfall(label: str, value: float, target: float, why: str) -> None:
    """Print how far a figure is from its target (nothing if it is met)."""
    if value < target:
        print(
            f"# MISSED {label}: {value:.2f} against {target:g}, short by "
            f"{100 * (1 - value / target):.0f} %; {why}"
        )


def rtf_ceiling(name: str, duration: float, repeats: int) -> float:
    """Best CPU real-time factor of ``name`` at rest without contact or gravity.

    The default solver settings, set-points (zero) every 10 ms as in :func:`interleaved`: what is
    left is the cost of the bodies, joints and servos themselves and of the stepping loop.
    """
    settings = SimSettings(gravity=0.0, contact=ContactSettings(corners="none"))
    sim = build_robot(load_morphology(name), settings)
    zeros = np.zeros(sim.n_joints)
    n = int(round(duration / 0.01))
    best = 0.0
    for _ in range(repeats):
        sim.reset()
        c0 = time.process_time()
        for _ in range(n):
            sim.set_targets(zeros)
            sim.advance(0.01)
        best = max(best, duration / (time.process_time() - c0))
    return best


def machine_speed() -> float:
    """CPU seconds of a fixed 10-million-iteration Python loop (a machine-load yardstick)."""
    t0 = time.process_time()
    total = 0
    for i in range(10_000_000):
        total += i
    return time.process_time() - t0


def mujoco_equal_accuracy(duration: float, steps: tuple[float, ...], reference: float):
    """MuJoCo twin: every gait at every step; the largest step within 5 % of the finest."""
    morph = load_morphology("ybot")
    gaits = validation_gaits("ybot")
    rtfs: dict[float, float] = {}
    disp: dict[float, list[np.ndarray]] = {}

    def run(h: float) -> list[float]:
        res = [run_mujoco_gait(morph, g, duration, timestep=h) for g in gaits]
        rtfs[h] = float(np.mean([r for r, _ in res]))
        disp[h] = [d[:2] for _, d in res]
        return [float(np.mean([np.linalg.norm(d) for d in disp[h]]))]

    choice = largest_accurate_step(run, steps, reference, TOLERANCE)
    for h in sorted(choice.errors, reverse=True):
        per_gait = [
            100 * np.linalg.norm(a - b) / np.linalg.norm(b)
            for a, b in zip(disp[h], disp[reference], strict=True)
        ]
        crawl = 1e3 * np.mean([np.linalg.norm(d) for d in disp[h]])
        print(
            f"# mujoco ybot {1e3 * h:.4g} ms: {rtfs[h]:.2f}x, mean crawl {crawl:.1f} mm, "
            f"error of the mean {100 * choice.errors[h]:.1f} % against "
            f"{1e3 * reference:.4g} ms; per gait " + ", ".join(f"{e:.1f}" for e in per_gait) + " %",
            flush=True,
        )
    print(
        f"# mujoco ybot reference {1e3 * reference:.4g} ms: {rtfs[reference]:.2f}x, mean crawl "
        f"{1e3 * choice.reference[0]:.1f} mm"
    )
    return choice, rtfs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--yamor", action="store_true", help="only the YaMoR figures")
    args = ap.parse_args()
    dur = 3.0 if args.quick else 10.0
    rep = 1 if args.quick else 3
    print(
        f"# machine: 10M-iteration Python loop took {machine_speed():.2f} s of CPU "
        "(typically 0.5-1 s on an unloaded core); load average "
        + " ".join(f"{x:.2f}" for x in os.getloadavg()),
        flush=True,
    )
    bench_yamor(dur, rep)
    if args.yamor:
        return
    presets = {
        "default": SimSettings(),
        ONE: SimSettings(setpoint_block=1),
        "v0_2": SimSettings.v0_2(),
    }
    runs, refs, means = {}, {}, {}
    for name in ROBOTS:
        runs[name] = interleaved(name, presets, dur, rep)
        refs[name] = displacements(name, SimSettings.reference(), dur)
        err = report_robot(name, runs[name], refs[name])
        new = [r.rtf for r in runs[name]["default"]]
        old = [r.rtf for r in runs[name]["v0_2"]]
        means[name] = float(np.mean(new))
        speedup = float(np.mean(np.array(new) / np.array(old)))
        one = [r.rtf for r in runs[name][ONE]]
        print(f"BENCH {name}_rtf {means[name]:.2f}")
        print(f"BENCH {name}_rtf_one_setpoint_per_call {np.mean(one):.2f}")
        print(
            f"# {name} blocks of {SimSettings().setpoint_block} against one set-point per call: "
            f"{np.mean(np.array(new) / np.array(one)):.2f}x (mean of the per-gait ratios)"
        )
        print(f"BENCH {name}_speedup_vs_v0_2 {speedup:.2f}")
        print(f"BENCH {name}_distance_error_vs_reference_pct {err:.2f}", flush=True)
        keys = ("steps", "newton_iterations", "jacobians")
        now, then = (
            np.mean([[r.per_s[k] for k in keys] for r in runs[name][p]], axis=0)
            for p in ("default", "v0_2")
        )
        why = (
            "per simulated second (mean over the gaits, 0.2.0 -> default): steps "
            f"{then[0]:.0f} -> {now[0]:.0f}, Newton iterations {then[1]:.0f} -> {now[1]:.0f}, "
            f"Jacobians {then[2]:.0f} -> {now[2]:.0f}; the feed and max_iterations remove "
            "Jacobians and rejected steps, the set-point blocks per-call overhead and, at their "
            "Newton tolerance, some iterations; the residual evaluations (about two per step, "
            "all contacts) and the numerically differentiated Jacobians remain"
        )
        shortfall(f"{name}_speedup_vs_v0_2", speedup, TARGET_SPEEDUP[name], why)
        shortfall(f"{name}_rtf (target on one quiet core)", means[name], TARGET_RTF[name], why)
    mj = [run_mujoco_gait(load_morphology("ybot"), g, dur)[0] for g in validation_gaits("ybot")]
    print(f"BENCH mujoco_ybot_rtf {np.mean(mj):.2f}")
    print(f"BENCH ybot_rtf_ratio_to_mujoco {means['ybot'] / np.mean(mj):.3f}", flush=True)

    # equal accuracy: each engine against its own converged answer
    print("# mujoco twin differs from the Exudyn model: " + "; ".join(DIFFERENCES))
    steps = MUJOCO_STEPS if not args.quick else MUJOCO_STEPS[1:4]
    choice, mj_rtfs = mujoco_equal_accuracy(dur, steps[:-1], steps[-1])
    if choice.step is None:
        h_mj = min(choice.errors)
        print(
            f"# MISSED mujoco: no step within {100 * TOLERANCE:.0f} % of its finest step; "
            f"using the finest candidate {1e3 * h_mj:.4g} ms "
            f"({100 * choice.errors[h_mj]:.1f} %)"
        )
    else:
        h_mj = choice.step
    print(f"# mujoco ybot equal-accuracy step {1e3 * h_mj:.4g} ms")
    print(f"BENCH mujoco_ybot_rtf_equal_accuracy {mj_rtfs[h_mj]:.2f}", flush=True)
    ref_zoh = displacements("ybot", SimSettings.reference(feed="zero_hold"), dur)

    def mean_crawl(disps: list[np.ndarray]) -> list[float]:
        return [float(np.mean([np.linalg.norm(d) for d in disps]))]

    own_ref = {"default": refs["ybot"], ONE: refs["ybot"], "v0_2": ref_zoh}
    cands = {
        k: (
            float(np.mean([r.rtf for r in runs["ybot"][k]])),
            mean_crawl([r.displacement for r in runs["ybot"][k]]),
            mean_crawl(own_ref[k]),
        )
        for k in presets
    }
    best, errors = fastest_accurate(cands, TOLERANCE)
    for k in cands:
        print(
            f"# exudyn ybot {k}: {cands[k][0]:.2f}x, mean crawl error against its own stiff "
            f"reference {100 * errors[k]:.1f} %"
        )
    ex = cands[best][0] if best is not None else cands["default"][0]
    ratio = ex / mj_rtfs[h_mj]
    print(f"BENCH ybot_rtf_ratio_to_mujoco_equal_accuracy {ratio:.3f}", flush=True)
    shortfall(
        "ybot_rtf_ratio_to_mujoco_equal_accuracy",
        ratio,
        TARGET_RATIO_EQUAL_ACCURACY,
        f"Exudyn {ex:.2f}x ({best}) against MuJoCo {mj_rtfs[h_mj]:.2f}x at {1e3 * h_mj:.4g} ms",
    )

    for name in ROBOTS:
        print(f"BENCH {name}_rtf_ceiling_no_contact {rtf_ceiling(name, dur, rep):.2f}", flush=True)
    sweep = SimSettings(contact="sweep")
    sim = build_robot(load_morphology("ybot"), sweep)
    r = _run(sim, validation_gaits("ybot")[0], dur)
    print(f"BENCH ybot_sweep_rtf {r.rtf:.2f}")
    err = 100 * np.linalg.norm(r.displacement - refs["ybot"][0]) / np.linalg.norm(refs["ybot"][0])
    print(f"BENCH ybot_sweep_distance_error_vs_reference_pct {err:.2f}")


if __name__ == "__main__":
    main()
