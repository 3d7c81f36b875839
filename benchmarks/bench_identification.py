"""Identification speed: our filter loops vs filterpy's own batch filter; calibration fit and
inversion vs plain numpy/scipy baselines. Every figure is measured in this run.

Prints ``BENCH <name> <value>`` lines:

* ``ident_filter_step_us``          run_filter (filterpy predict/update, R(position)) per step
* ``ident_filterpy_batch_step_us``  baseline: filterpy ``KalmanFilter.batch_filter``, constant R
* ``ident_lean_loglik_step_us``     innovation_log_likelihood (tuning loop) per step
* ``ident_tune_trace_s``            filter_trace with ML tuning on a 10 s, 50 Hz trace
* ``ident_fit_calibration_ms``      fit_calibration, degree 4, 6 servos x 3 round trips
* ``ident_polyfit_baseline_ms``     baseline: ``numpy.polyfit`` degree 4 on the same samples
* ``ident_angle_to_reading_us_per_value``  vectorised bisection inversion, 10,000 angles
* ``ident_brentq_baseline_us_per_value``   baseline: ``scipy.optimize.brentq`` per value

Usage: ``python benchmarks/bench_identification.py [--quick]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from filterpy.kalman import KalmanFilter
from scipy.optimize import brentq

from identification.calibration import CalibrationConfig, fit_calibration
from identification.io import synthesize_sweeps, synthesize_trace
from identification.kalman import (
    filter_trace,
    innovation_log_likelihood,
    run_filter,
    sinusoidal_model,
)


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    repeats = 3 if args.quick else 7
    n = 2000 if args.quick else 10000

    sweeps = synthesize_sweeps(seed=1)
    cal = fit_calibration(sweeps, CalibrationConfig(method="forward"))
    rng = np.random.default_rng(0)
    dt, omega = 0.02, np.pi
    t = dt * np.arange(n)
    z = 90 + 40 * np.sin(omega * t) + rng.normal(0, 5, n)
    model = sinusoidal_model(omega, 10.0, dt, offset=90.0)

    def r_of(p):
        return cal.measurement_variance_deg2(p)

    grid = np.linspace(0, 180, 2001)
    table = np.asarray(r_of(grid))

    def r_tab(p):
        return float(np.interp(p, grid, table))

    step = best_of(lambda: run_filter(model, z, r_tab), repeats) / n
    print(f"BENCH ident_filter_step_us {step * 1e6:.2f}")

    def filterpy_batch():
        kf = KalmanFilter(dim_x=2, dim_z=1)
        kf.F, kf.Q, kf.H, kf.R = model.F, model.Q, model.H, np.array([[25.0]])
        kf.x = np.array([[z[0] - 90.0], [0.0]])
        kf.P = np.diag([25.0, 1e4])
        kf.batch_filter((z - 90.0).reshape(-1, 1, 1))

    base = best_of(filterpy_batch, repeats) / n
    print(f"BENCH ident_filterpy_batch_step_us {base * 1e6:.2f}")
    lean = best_of(lambda: innovation_log_likelihood(model, z, r_tab), repeats) / n
    print(f"BENCH ident_lean_loglik_step_us {lean * 1e6:.2f}")

    trace = synthesize_trace(duration_s=10.0, dt_s=0.02, seed=2)
    tune = best_of(lambda: filter_trace(trace, cal), 1 if args.quick else 3)
    print(f"BENCH ident_tune_trace_s {tune:.3f}")

    fit = best_of(lambda: fit_calibration(sweeps), repeats)
    print(f"BENCH ident_fit_calibration_ms {fit * 1e3:.2f}")
    poly = best_of(lambda: np.polyfit(sweeps.reading, sweeps.angle_deg, 4), repeats)
    print(f"BENCH ident_polyfit_baseline_ms {poly * 1e3:.2f}")

    mapping = cal.map_for()
    angles = np.linspace(1.0, 179.0, 10000)
    inv = best_of(lambda: mapping.angle_to_reading(angles), repeats) / angles.size
    print(f"BENCH ident_angle_to_reading_us_per_value {inv * 1e6:.3f}")
    sub = angles[:: 50 if args.quick else 10]
    lo, hi = mapping.reading_min, mapping.reading_max

    def brent_all():
        for a in sub:
            brentq(lambda p, a=a: mapping.reading_to_angle(p) - a, lo, hi, xtol=1e-10)

    ref = best_of(brent_all, 1 if args.quick else 3) / sub.size
    print(f"BENCH ident_brentq_baseline_us_per_value {ref * 1e6:.3f}")


if __name__ == "__main__":
    main()
