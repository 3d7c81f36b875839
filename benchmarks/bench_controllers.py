"""Evaluations per second of every controller: compiled population run vs numpy references.

One evaluation = one parameter set run for 10 s at 10 ms (1000 control steps) in closed
loop with a first-order servo lag (tau = 40 ms), returning its set-points. The compiled
path is ``Controller.simulate`` (default engine: the population-major SIMD kernel of
``oscillators.population`` on every core, prepare included), timed end to end after a
warm-up call that compiles; ``casadi`` is the scalar compiled block mapped member by
member (the previous path, printed for comparison). Two numpy baselines run in the same
process:

* ``numpy`` (the speed-up target): the reference evaluated one parameter set at a time,
  numpy over the modules per step -- what a Python controller loop costs per candidate.
  Timed set by set on a subset of the population; the fastest set counts (best-of, like
  the compiled side), expressed per evaluation.
* ``numpy_vectorised``: the same reference vectorised over the whole population per step
  (the fair baseline for populations: ``BENCH <c>_speedup_vs_numpy_vectorised``, target
  >= 10x, and ``BENCH controllers_min_speedup_vs_numpy_vectorised``).

Both sides return the set-points only (``measured=False``); the load average of the
machine is printed with the figures (ratios are same-run, the machine is shared).

Usage: ``python benchmarks/bench_controllers.py [--quick] [--population 1000]``.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from oscillators import chain
from oscillators.controllers import (
    CpgController,
    FourierController,
    InverseSinusoidalController,
    NeuralOscillatorController,
    ServoLag,
    ServoLimits,
    SinusoidalController,
    WalkingController,
)
from oscillators.controllers.reference import numpy_reference_run

YBOT = ("head_l", "head_r", "spine", "tail")


def controllers() -> dict:
    return {
        "sinusoidal": SinusoidalController(YBOT),
        "ffc": FourierController(YBOT, 1),
        "tfc": FourierController(YBOT, 2),
        "neural": NeuralOscillatorController(YBOT),
        "invsin": InverseSinusoidalController(YBOT),
        "cpg": CpgController(chain(4, bias=math.pi / 2)),
        "walking": WalkingController("reduced"),
    }


def population(c, m: int, seed: int = 0) -> np.ndarray:
    lo, hi = c.layout.bounds()
    return lo + (hi - lo) * np.random.default_rng(seed).random((m, len(lo)))


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def instance_step_us(c, p: np.ndarray, n: int) -> float:
    """Per-step cost (us) of the stateful runner a co-simulation master calls every 10 ms."""
    inst = c.make_instance(p, ServoLimits(max_rate=6.0))
    y = np.zeros(c.n_modules)
    for _ in range(1000):
        inst.step(0.01, y)
    t0 = time.perf_counter()
    for _ in range(n):
        inst.step(0.01, y)
    return (time.perf_counter() - t0) / n * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats and samples (< 1 min)")
    ap.add_argument("--population", type=int, default=1000)
    args = ap.parse_args()
    m, n_steps, dt = args.population, 1000, 0.01
    n_single = 5 if args.quick else 25
    n_instance = 5_000 if args.quick else 20_000
    repeat = 5 if args.quick else 7  # the compiled runs are cheap: more samples, less noise
    repeat_v = 2 if args.quick else 3
    lim, plant = ServoLimits(max_rate=6.0), ServoLag(0.04)
    speedups, speedups_v = {}, {}
    from oscillators.population import PopulationOptions

    print(
        f"# load average at start: {os.getloadavg()[0]:.2f}; population kernel threads: "
        f"{PopulationOptions().threads_for(m, n_steps)} (auto)"
    )
    for name, c in controllers().items():
        ps = population(c, m)
        c.simulate(ps, 100, dt, lim, plant)  # compile the population kernels
        c.simulate(ps, 100, dt, lim, plant, engine="casadi")  # and the scalar block

        def run(c=c, ps=ps, engine="population"):
            return c.simulate(ps, n_steps, dt, lim, plant, engine=engine, measured=False)

        t_c = best_of(run, repeat)
        t_k = best_of(lambda run=run: run(engine="casadi"), repeat_v)
        t_v = best_of(
            lambda c=c, ps=ps: numpy_reference_run(c, ps, n_steps, dt, lim, plant), repeat_v
        )
        # one set at a time; the fastest of n_single sets (the same best-of statistic as
        # the compiled side: the numpy cost does not depend on the parameter values, the
        # load of the shared machine does)
        t_s = min(
            best_of(
                lambda c=c, p=ps[k : k + 1]: numpy_reference_run(c, p, n_steps, dt, lim, plant), 1
            )
            for k in range(n_single)
        )
        ev_c, ev_v, ev_s, ev_k = m / t_c, m / t_v, 1.0 / t_s, m / t_k
        speedups[name] = ev_c / ev_s
        speedups_v[name] = ev_c / ev_v
        print(
            f"# {name:10s} compiled {ev_c:10.0f} eval/s | scalar casadi {ev_k:8.0f} eval/s | "
            f"numpy per set {ev_s:8.1f} eval/s | numpy vectorised {ev_v:8.0f} eval/s"
        )
        print(f"BENCH {name}_evals_per_s {ev_c:.0f}")
        print(f"BENCH {name}_speedup_vs_numpy {ev_c / ev_s:.1f}")
        print(f"BENCH {name}_speedup_vs_numpy_vectorised {ev_c / ev_v:.2f}")
        print(f"BENCH {name}_speedup_vs_scalar_casadi {ev_c / ev_k:.2f}")
        print(f"BENCH {name}_instance_step_us {instance_step_us(c, ps[0], n_instance):.2f}")
    print(f"BENCH controllers_min_speedup_vs_numpy {min(speedups.values()):.1f}")
    worst = min(speedups_v, key=speedups_v.get)
    print(f"BENCH controllers_min_speedup_vs_numpy_vectorised {speedups_v[worst]:.2f}")
    print(f"# slowest vs numpy vectorised: {worst}; load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
