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
* ``ybot_sweep_rtf``, ``ybot_sweep_distance_error_vs_reference_pct``   the softer preset, its
  error measured against the same (validated-contact) reference
* ``<robot>_rtf_ceiling_no_contact``   the engine's floor cost made visible: the same body and
  solver settings with no contact, no gravity and zero set-points (one Newton iteration per
  2 ms step, no Jacobian after the first), driven the same way; no gait on this body can run
  faster at these settings in this Exudyn build

Usage: ``python benchmarks/bench_multibody.py [--quick]`` (quick: 3 s gaits, < 1 min).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _multibody_mujoco import run_mujoco_gait  # noqa: E402

from multibody import (  # noqa: E402
    ContactSettings,
    SimSettings,
    build_robot,
    load_morphology,
    run_gait,
    validation_gaits,
)


def rtf(name: str, settings: SimSettings, duration: float, repeats: int) -> float:
    """Best-of-``repeats`` real-time factor of the first validation gait (wall clock).

    Also prints the solver's work per simulated second and the CPU time per Newton iteration
    (Jacobians included), the figures that explain the real-time factor.
    """
    sim = build_robot(load_morphology(name), settings)
    gait = validation_gaits(name)[0]
    best, cpu = 0.0, np.inf
    for _ in range(repeats):
        c0 = time.process_time()
        best = max(best, run_gait(sim, gait, duration).real_time_factor)
        cpu = min(cpu, time.process_time() - c0)
    st = sim.solver_statistics()
    per_s = ", ".join(f"{k} {v / duration:.0f}" for k, v in st.items())
    print(
        f"# {name}: per simulated second {per_s}; CPU real-time factor {duration / cpu:.2f}, "
        f"{1e6 * cpu / st['newton_iterations']:.0f} us CPU per Newton iteration",
        flush=True,
    )
    return best


def displacements(name: str, settings: SimSettings, duration: float) -> list[np.ndarray]:
    """xy crawl displacement (m) of every validation gait of ``name``."""
    sim = build_robot(load_morphology(name), settings)
    return [run_gait(sim, g, duration).displacement[:2] for g in validation_gaits(name)]


def report_error(label: str, name: str, fast: list, ref: list) -> float:
    """Print per-gait distances; return max_i |d_i - d_ref,i| / |d_ref,i| in percent."""
    errs = []
    for g, a, b in zip(validation_gaits(name), fast, ref, strict=True):
        e = 100 * np.linalg.norm(a - b) / np.linalg.norm(b)
        errs.append(e)
        print(
            f"# {name} {label} {g.name}: {np.linalg.norm(a):.4f} m vs reference "
            f"{np.linalg.norm(b):.4f} m, error {e:.1f} %"
        )
    return max(errs)


def rtf_ceiling(name: str, duration: float, repeats: int) -> float:
    """Best-of-``repeats`` real-time factor of ``name`` at rest without contact or gravity.

    The default solver settings, set-points (zero) every 10 ms as in :func:`rtf`: what is left
    is the cost of the bodies, joints and servos themselves and of the stepping loop.
    """
    settings = SimSettings(gravity=0.0, contact=ContactSettings(corners="none"))
    sim = build_robot(load_morphology(name), settings)
    zeros = np.zeros(sim.n_joints)
    n = int(round(duration / 0.01))
    best = 0.0
    for _ in range(repeats):
        sim.reset()
        w0 = time.perf_counter()
        for _ in range(n):
            sim.set_targets(zeros)
            sim.advance(0.01)
        best = max(best, duration / (time.perf_counter() - w0))
    return best


def machine_speed() -> float:
    """CPU seconds of a fixed 10-million-iteration Python loop (a machine-load yardstick)."""
    t0 = time.process_time()
    total = 0
    for i in range(10_000_000):
        total += i
    return time.process_time() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    dur = 3.0 if args.quick else 10.0
    rep = 1 if args.quick else 3
    print(
        f"# machine: 10M-iteration Python loop took {machine_speed():.2f} s of CPU "
        "(typically 0.5-1 s on an unloaded core; a larger value means a slow or contended core)",
        flush=True,
    )
    default = SimSettings()
    rtfs = {}
    for name in ("minibot", "ybot", "lizard"):
        rtfs[name] = rtf(name, default, dur, rep)
        print(f"BENCH {name}_rtf {rtfs[name]:.2f}", flush=True)
    mj = max(
        run_mujoco_gait(load_morphology("ybot"), validation_gaits("ybot")[0], dur)[0]
        for _ in range(rep)
    )
    print(f"BENCH mujoco_ybot_rtf {mj:.2f}")
    print(f"BENCH ybot_rtf_ratio_to_mujoco {rtfs['ybot'] / mj:.3f}", flush=True)
    # stiff small-step reference of the same body (validated default contact)
    names = ("ybot",) if args.quick else ("ybot", "minibot", "lizard")
    ref = {name: displacements(name, SimSettings.reference(), dur) for name in names}
    for name in names:
        err = report_error("default", name, displacements(name, default, dur), ref[name])
        print(f"BENCH {name}_distance_error_vs_reference_pct {err:.2f}", flush=True)
    # the softer "sweep" preset, against the validated reference (what optimisation winners face)
    for name in ("minibot", "ybot", "lizard"):
        print(f"BENCH {name}_rtf_ceiling_no_contact {rtf_ceiling(name, dur, rep):.2f}", flush=True)
    sweep = SimSettings(contact="sweep")
    print(f"BENCH ybot_sweep_rtf {rtf('ybot', sweep, dur, rep):.2f}")
    err = report_error("sweep", "ybot", displacements("ybot", sweep, dur), ref["ybot"])
    print(f"BENCH ybot_sweep_distance_error_vs_reference_pct {err:.2f}")


if __name__ == "__main__":
    main()
