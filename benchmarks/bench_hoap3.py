"""HOAP-3 speed and accuracy: standing and walking real-time factors at the default settings
for each set-point feed, validated against a stiff reference, and the walking task on the
evaluation engine with two Dask workers.

Prints ``BENCH <name> <value>`` lines (real-time factors in CPU time: the machine is shared):

* ``hoap3_stand_rtf``               simulated s per CPU s, zero set-points
* ``hoap3_walk_rtf``                the model-based reference walk at the defaults (humanoid
  feed :data:`multibody.HUMANOID_FEED`; target >= 5 on one quiet core)
* ``hoap3_reference_error_pct``     |d_default - d_ref| / d_ref of the walk's forward distance
  against ``SimSettings.reference()`` of the same feed (0.5 ms, spectral radius 0.9, tol 1e-4;
  target <= 5); ``hoap3_foot_placement_error_mm`` (final sole centres, largest xy difference)
  and ``hoap3_trunk_height_error_mm`` (mean |z| difference of the pelvis) the same way
* per feed ``<feed>`` of ``multibody.FEED_KINDS``, on two gaits (the reference walk and the
  55-parameter waveform fitted to it, crescendo included): ``hoap3_walk_rtf_<feed>``,
  ``hoap3_waveform_rtf_<feed>``, ``hoap3_reference_error_pct_<feed>`` (the reference walk),
  ``hoap3_waveform_error_pct_<feed>`` (the waveform walk's forward distance after the
  crescendo; that gait turns a little and its end position is sensitive: over 10 s of walking
  the stiff references of the four feeds spread by 10 %),
  ``hoap3_foot_placement_error_mm_<feed>`` and ``hoap3_trunk_height_error_mm_<feed>`` (the
  reference walk); comment lines give steps, Newton iterations and Jacobians per simulated
  second and how far each feed's stiff reference is from the zero-order hold's
* ``hoap3_smooth_feed_speedup``     walk rtf of the default feed / zero-order hold, same run
* ``hoap3_eval_speedup_dask_2``     :class:`cosim.learning.hoap3_task.Hoap3Task` on
  ``n`` equal candidates (the fitted gait): serial engine wall time / 2-worker Dask
  ``LocalCluster`` wall time, same run, workers warmed first, in rounds of four with the
  engines taking turns (target >= 1.7; meaningful on two free cores); ``..._cpu`` the
  serial CPU time over the busier worker's CPU time (what two free cores would give; for a
  loaded machine); ``hoap3_eval_per_s_dask_2`` the evaluations
  per wall second; the records of the two engines are checked equal
* ``hoap3_eval_cpu_s``              CPU s of one serial evaluation (for the full evolution's
  budget)

Usage: ``python benchmarks/bench_hoap3.py [--quick]`` (quick: 8-step walk, 6 s waveform walks,
one repetition, 8 evaluations of 8 s, ~3 min; full: 12 steps, 8 s waveform walks, best of 2,
16 evaluations of 14 s).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from _machine import interleaved, parallel_ceiling

from multibody import (
    FEED_KINDS,
    HUMANOID_FEED,
    SimSettings,
    WalkPlan,
    build_humanoid,
    humanoid_settings,
    load_humanoid,
    plan_walk,
    run_trajectory,
)


def stand_rtf(duration: float) -> float:
    """Real-time factor (CPU) of standing at zero set-points."""
    sim = build_humanoid(load_humanoid("hoap3"))
    c0 = time.process_time()
    for _ in range(int(round(duration / 0.01))):
        sim.set_targets(np.zeros(sim.n_joints))
        sim.advance(0.01)
    return duration / (time.process_time() - c0)


def walk(settings: SimSettings, q_of_t, duration: float, window: tuple[float, float]) -> dict:
    """One run under ``settings``: result, final sole centres, work counts."""
    model = load_humanoid("hoap3")
    sim = build_humanoid(model, settings)
    r = run_trajectory(sim, q_of_t, duration, window=window)
    feet = np.array([sim.sole_centre(s) for s in "rl"])
    return {"r": r, "feet": feet, "stats": sim.solver_statistics(), "cpu": r.cpu_time}


def compare(run: dict, ref: dict) -> dict:
    """Errors of ``run`` against its stiff reference ``ref``."""
    r, rr = run["r"], ref["r"]
    n = min(len(r.pelvis), len(rr.pelvis))
    return {
        "err_pct": abs(r.distance - rr.distance) / max(abs(rr.distance), 1e-9) * 100,
        "feet_mm": 1000 * float(np.abs(run["feet"] - ref["feet"])[:, :2].max()),
        "height_mm": 1000 * float(np.mean(np.abs(r.pelvis[:n, 2] - rr.pelvis[:n, 2]))),
    }


def feed_comparison(gaits: dict, reps: int) -> dict:
    """Per feed and gait: best CPU of ``reps`` interleaved runs, work counts, errors."""
    model = load_humanoid("hoap3")
    out: dict = {}
    refs = {(k, g): walk(humanoid_settings(model, SimSettings.reference(feed=k)), *gaits[g])
            for k in FEED_KINDS for g in gaits}  # fmt: skip
    for _ in range(reps):
        for g in gaits:
            for k in FEED_KINDS:  # interleaved: the machine's load drifts
                run = walk(humanoid_settings(model, SimSettings(feed=k)), *gaits[g])
                best = out.get((k, g))
                if best is None or run["cpu"] < best["cpu"]:
                    out[(k, g)] = run
    for (k, g), run in out.items():
        run.update(compare(run, refs[(k, g)]))
        zh = refs[("zero_hold", g)]["r"].distance
        run["ref_vs_zero_hold_pct"] = abs(refs[(k, g)]["r"].distance - zh) / abs(zh) * 100
        run["rtf"] = gaits[g][1] / run["cpu"]
    return out


def eval_speedup(n: int, walk_s: float) -> dict:
    """Serial vs 2-worker Dask on ``n`` equal HOAP-3 walking candidates (the fitted gait).

    In rounds of four, the engines taking turns (:func:`_machine.interleaved`); the serial
    CPU time is this process's over the rounds (its Dask client's share is milliseconds).
    """
    from cosim.learning.evaluation import DaskEngine, SerialEngine, candidates_of
    from cosim.learning.hoap3_task import Hoap3Spec, Hoap3Task
    from cosim.studies.hoap3 import fit_reference

    task = Hoap3Task.build(Hoap3Spec(walk=walk_s))
    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8))
    genome = fit_reference(gait, n_periods=1, n_starts=3).vector
    cands = candidates_of([genome] * n, run_seed=1)
    serial = SerialEngine()
    serial.evaluate(task, cands[:1])  # build the robot in this process
    with DaskEngine(workers=2) as dask:
        dask.evaluate(task, candidates_of([genome] * 4, run_seed=2))  # build on both workers
        client = dask.client
        cpu0, c0 = client.run(time.process_time), time.process_time()
        walls, recs = interleaved({"serial": serial, "dask": dask}, task, cands, 4)
        cpu1, cpu_serial = client.run(time.process_time), time.process_time() - c0
    wall_serial, wall_dask = walls["serial"], walls["dask"]
    rec_serial, rec_dask = recs["serial"], recs["dask"]
    worker_cpu = sorted(cpu1[w] - cpu0[w] for w in cpu0)
    same = [a.outcome() for a in rec_serial] == [b.outcome() for b in rec_dask]
    f = rec_serial[0]
    print(f"# {n} equal evaluations of {task.spec.duration} s (fitness {f.fitness:.4f} m, "
          f"{f.failure or 'ok'}): serial {wall_serial:.1f} s wall ({cpu_serial:.1f} s CPU), "
          f"2 Dask workers {wall_dask:.1f} s wall (worker CPU {worker_cpu[0]:.1f}, "
          f"{worker_cpu[-1]:.1f} s); records identical: {same}; load average "
          f"{os.getloadavg()[0]:.1f}")  # fmt: skip
    if not same:
        raise SystemExit("serial and Dask records differ")
    return {"speedup": wall_serial / wall_dask, "eps": n / wall_dask, "cpu": cpu_serial / n,
            "speedup_cpu": cpu_serial / worker_cpu[-1]}  # fmt: skip


def main() -> None:
    """Run the benchmark and print the BENCH lines."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    quick = args.quick
    from cosim.studies.hoap3 import RAMP_S, fit_reference, waveform_trajectory

    print(f"# load average {os.getloadavg()[0]:.1f}; default feed {HUMANOID_FEED}")
    print(f"BENCH hoap3_stand_rtf {stand_rtf(5.0 if quick else 10.0):.2f}")
    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8 if quick else 12))
    p = gait.plan
    fitted = fit_reference(gait, n_periods=1, n_starts=3).vector
    wave_s = RAMP_S + (2.0 if quick else 4.0)
    gaits = {
        "walk": (gait.at, p.duration, (p.walk_start, p.duration)),
        "waveform": (waveform_trajectory(fitted), wave_s, (RAMP_S, wave_s)),
    }
    res = feed_comparison(gaits, 1 if quick else 2)
    print("# feed gait: rtf | error vs own stiff reference % | feet mm | trunk height mm | "
          "own reference vs zero-hold reference % | steps, Newton it., Jacobians per s | "
          "recoveries | fell")
    for k in FEED_KINDS:
        for g, (_, dur, _) in gaits.items():
            x = res[(k, g)]
            st = x["stats"]
            print(f"# {k:11s} {g:8s} {x['rtf']:6.2f} | {x['err_pct']:5.2f} | {x['feet_mm']:5.2f} | "
                  f"{x['height_mm']:.3f} | {x['ref_vs_zero_hold_pct']:.2f} | "
                  f"{st['steps'] / dur:.0f}, {st['newton_iterations'] / dur:.0f}, "
                  f"{st['jacobians'] / dur:.1f} | {st['recoveries']} | {x['r'].fell}")  # fmt: skip
    for k in FEED_KINDS:
        w, v = res[(k, "walk")], res[(k, "waveform")]
        print(f"BENCH hoap3_walk_rtf_{k} {w['rtf']:.2f}")
        print(f"BENCH hoap3_waveform_rtf_{k} {v['rtf']:.2f}")
        print(f"BENCH hoap3_reference_error_pct_{k} {w['err_pct']:.2f}")
        print(f"BENCH hoap3_waveform_error_pct_{k} {v['err_pct']:.2f}")
        print(f"BENCH hoap3_foot_placement_error_mm_{k} {w['feet_mm']:.2f}")
        print(f"BENCH hoap3_trunk_height_error_mm_{k} {w['height_mm']:.3f}")
    d = res[(HUMANOID_FEED, "walk")]
    print(f"BENCH hoap3_walk_rtf {d['rtf']:.2f}")
    print(f"BENCH hoap3_foot_placement_error_mm {d['feet_mm']:.2f}")
    print(f"BENCH hoap3_trunk_height_error_mm {d['height_mm']:.3f}")
    print(f"BENCH hoap3_reference_error_pct {d['err_pct']:.2f}")
    speedup = d["rtf"] / res[("zero_hold", "walk")]["rtf"]
    print(f"BENCH hoap3_smooth_feed_speedup {speedup:.2f}")
    ev = eval_speedup(8 if quick else 16, 4.0 if quick else 10.0)
    print(f"BENCH hoap3_eval_cpu_s {ev['cpu']:.2f}")
    print(f"BENCH hoap3_eval_per_s_dask_2 {ev['eps']:.3f}")
    print(f"BENCH hoap3_eval_speedup_dask_2 {ev['speedup']:.2f}")
    print(f"BENCH machine_speedup_2 {parallel_ceiling():.2f}")  # what the machine allowed
    print(f"BENCH hoap3_eval_speedup_dask_2_cpu {ev['speedup_cpu']:.2f}")


if __name__ == "__main__":
    main()
