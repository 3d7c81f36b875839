"""CPG speed: numpy loop vs scipy solve_ivp vs the compiled CasADi path vs hand-written C.

Every figure is measured in this run. Prints ``BENCH <name> <value>`` lines:

* ``cpg_n5_speedup_vs_numpy``   compiled steps/s over the numpy loop, 5-oscillator chain
* ``cpg_n5_slowdown_vs_hand_c`` compiled time per step over hand-written C (same equations)
* ``cpg_ring1000_compile_s``    building + compiling the 1,000-oscillator ring (empty cache)
* ``cpg_step_call_us``          one compiled Euler step called from Python (BufferedCall)
* ``cpg_ring100_ns_per_edge_step`` / ``cpg_ring1000_ns_per_edge_step`` (linear growth check)
* ``cpg_sweep_speedup_vs_numpy_vectorised``: ``CpgNetwork.sweep`` (population kernel, every
  core) over ``oscillators.sweep.numpy_sweep`` (numpy vectorised over the population), the
  same phase-locking analysis of 10,000 (weight, bias) sets of a 5-chain over 20 s at
  10 ms (target >= 10x); with ``cpg_sweep_sets_per_s`` and ``cpg_sweep_ns_per_set_step``

Usage: ``python benchmarks/bench_cpg.py [--quick]``.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from oscillators import CompileOptions, CpgNetwork, chain, ring
from oscillators.sweep import numpy_sweep

HAND_C = r"""
#include <math.h>
/* Euler steps of the CPG on an edge list; writes theta after every step. States under
   1e-280 are flushed to 0 as in oscillators.discrete_step (subnormals are ~7x slower). */
void cpg_run(int n, int e, const int *ii, const int *jj, const double *w, const double *b,
             const double *om, const double *R, const double *X, double ar, double ax,
             double dt, int steps, double *s, double *theta) {
  double dphi[100000];
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < n; ++i) dphi[i] = om[i];
    for (int m = 0; m < e; ++m) {
      int i = ii[m], j = jj[m];
      dphi[i] += w[m] * s[5*j+1] * sin(s[5*j] - s[5*i] - b[m]);
    }
    for (int i = 0; i < n; ++i) {
      double *q = s + 5*i;
      double ddr = ar * (ar / 4 * (R[i] - q[1]) - q[2]);
      double ddx = ax * (ax / 4 * (X[i] - q[3]) - q[4]);
      q[0] += dt * dphi[i]; q[1] += dt * q[2]; q[2] += dt * ddr;
      q[3] += dt * q[4]; q[4] += dt * ddx;
      for (int c = 0; c < 5; ++c) if (fabs(q[c]) < 1e-280) q[c] = 0.0; /* as discrete_step */
      theta[(long)k*n + i] = q[3] + q[1] * cos(q[0]);
    }
  }
}
"""


def _edges(net: CpgNetwork):
    d = net.graph.directed()
    return (
        np.array([x[0] for x in d], dtype=np.int32),
        np.array([x[1] for x in d], dtype=np.int32),
        np.array([x[2] for x in d]),
        np.array([x[3] for x in d]),
    )


def numpy_loop(net: CpgNetwork, p: np.ndarray, x0: np.ndarray, steps: int, dt: float) -> float:
    """Seconds per step of a straightforward numpy Euler loop (vectorised over edges; best of
    3, like the compiled and hand-written C paths)."""
    n = net.n
    ii, jj, w, b = _edges(net)
    om, amp, off = p[:n], p[n : 2 * n], p[2 * n : 3 * n]
    ar, ax = p[3 * n], p[3 * n + 1]
    theta = np.empty((steps, n))
    best = np.inf
    for _ in range(3):
        s = x0.reshape(n, 5).copy()
        t0 = time.perf_counter()
        for k in range(steps):
            phi, r, dr, x, dx = s.T
            dphi = om + np.bincount(ii, w * r[jj] * np.sin(phi[jj] - phi[ii] - b), minlength=n)
            ddr = ar * (ar / 4 * (amp - r) - dr)
            ddx = ax * (ax / 4 * (off - x) - dx)
            s = s + dt * np.column_stack([dphi, dr, ddr, dx, ddx])
            theta[k] = s[:, 3] + s[:, 1] * np.cos(s[:, 0])
        best = min(best, time.perf_counter() - t0)
    return best / steps


def scipy_ivp(net: CpgNetwork, p: np.ndarray, x0: np.ndarray, steps: int, dt: float) -> float:
    """Seconds per 10 ms output step of solve_ivp (RK45, default tolerances)."""
    f = net.ode
    n = net.n
    ii, jj, w, b = _edges(net)
    om, amp, off = p[:n], p[n : 2 * n], p[2 * n : 3 * n]
    ar, ax = p[3 * n], p[3 * n + 1]

    def rhs(_t, y):
        s = y.reshape(n, 5)
        phi, r, dr, x, dx = s.T
        dphi = om + np.bincount(ii, w * r[jj] * np.sin(phi[jj] - phi[ii] - b), minlength=n)
        return np.column_stack(
            [dphi, dr, ar * (ar / 4 * (amp - r) - dr), dx, ax * (ax / 4 * (off - x) - dx)]
        ).ravel()

    del f
    t_eval = np.arange(1, steps + 1) * dt
    t0 = time.perf_counter()
    solve_ivp(rhs, (0, steps * dt), x0, t_eval=t_eval)
    return (time.perf_counter() - t0) / steps


def hand_c(net: CpgNetwork, p: np.ndarray, x0: np.ndarray, steps: int, dt: float, lib) -> float:
    """Seconds per step of the hand-written C loop (best of 3)."""
    n = net.n
    ii, jj, w, b = _edges(net)
    om, amp, off = (np.ascontiguousarray(p[k * n : (k + 1) * n]) for k in range(3))
    theta = np.empty(steps * n)
    best = np.inf
    dp = ctypes.POINTER(ctypes.c_double)
    ip = ctypes.POINTER(ctypes.c_int)

    def ptr(a, t):
        return a.ctypes.data_as(t)

    for _ in range(3):
        s = x0.copy()
        t0 = time.perf_counter()
        lib.cpg_run(
            n,
            len(ii),
            ptr(ii, ip),
            ptr(jj, ip),
            ptr(w, dp),
            ptr(b, dp),
            ptr(om, dp),
            ptr(amp, dp),
            ptr(off, dp),
            ctypes.c_double(p[3 * n]),
            ctypes.c_double(p[3 * n + 1]),
            ctypes.c_double(dt),
            steps,
            ptr(s, dp),
            ptr(theta, dp),
        )
        best = min(best, time.perf_counter() - t0)
    return best / steps


def compiled(
    net: CpgNetwork, p: np.ndarray, x0: np.ndarray, steps: int, dt: float, opts: CompileOptions
) -> float:
    """Seconds per step of the compiled CasADi simulator (chunked mapaccum, best of 3)."""
    sim = net.simulator(dt=dt, chunk=100, options=opts)
    sim.run(x0, p, 100)  # compile / load
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        sim.run(x0, p, steps)
        best = min(best, time.perf_counter() - t0)
    return best / steps


def _build_hand_c(folder: Path):
    src = folder / "cpg_hand.c"
    src.write_text(HAND_C)
    so = folder / "cpg_hand.so"
    subprocess.run(
        [
            "gcc",
            "-O3",
            "-march=native",
            "-fno-math-errno",
            "-shared",
            "-fPIC",
            str(src),
            "-o",
            str(so),
            "-lm",
        ],
        check=True,
    )
    lib = ctypes.CDLL(str(so))
    lib.cpg_run.restype = None
    return lib


def sweep_benchmark(quick: bool, opts: CompileOptions) -> None:
    """10,000 (weight, bias) sets of a 5-chain over 20 s: compiled sweep vs numpy vectorised."""
    from oscillators.population import PopulationOptions

    net = CpgNetwork(chain(5, 5.0, 2 * np.pi / 5))
    w, b = np.meshgrid(np.linspace(0.25, 10.0, 100), np.linspace(-np.pi, np.pi, 100))
    ps = net.parameter_sets(weight=w.ravel(), biases=b.ravel())
    x0 = net.random_state(np.random.default_rng(5))
    popts = PopulationOptions(compile=opts)
    duration, dt = 20.0, 0.01
    n_steps = int(round(duration / dt))
    print(
        f"# sweep: load average before {os.getloadavg()[0]:.2f}; kernel threads "
        f"{popts.threads_for(len(ps), n_steps)} (auto)"
    )
    t0 = time.perf_counter()
    net.sweep(ps[:64], x0, duration=dt * 10, options=popts)  # generate + compile
    build = time.perf_counter() - t0
    t_c, res = np.inf, None
    for _ in range(2 if quick else 3):
        t0 = time.perf_counter()
        res = net.sweep(ps, x0, duration=duration, dt=dt, options=popts)
        t_c = min(t_c, time.perf_counter() - t0)
    t_n, ref = np.inf, None
    for _ in range(1 if quick else 2):
        t0 = time.perf_counter()
        ref = numpy_sweep(net, ps, x0, duration=duration, dt=dt)
        t_n = min(t_n, time.perf_counter() - t0)
    agree = float(np.mean(res.converged == ref.converged))
    both = res.converged & ref.converged
    dtime = float(np.max(np.abs(res.convergence_time[both] - ref.convergence_time[both])))
    print(
        f"sweep of {len(ps)} sets x {n_steps} steps (5-chain): compiled {t_c:.2f} s "
        f"(build {build:.2f} s), numpy vectorised {t_n:.2f} s; converged flags agree on "
        f"{agree:.4f} of the sets, convergence times within {dtime:.3g} s; "
        f"{res.converged.mean():.3f} of the sets converge"
    )
    print(f"BENCH cpg_sweep_speedup_vs_numpy_vectorised {t_n / t_c:.2f}")
    print(f"BENCH cpg_sweep_sets_per_s {len(ps) / t_c:.0f}")
    print(f"BENCH cpg_sweep_ns_per_set_step {t_c / len(ps) / n_steps * 1e9:.1f}")
    print(f"# sweep: load average after {os.getloadavg()[0]:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer steps (about two minutes)")
    ap.add_argument("--sweep-only", action="store_true", help="only the parameter sweep")
    args = ap.parse_args()
    if args.sweep_only:
        with tempfile.TemporaryDirectory() as tmp:
            sweep_benchmark(args.quick, CompileOptions(cache=Path(tmp) / "cache"))
        return
    dt = 0.01
    steps = 100_000
    np_steps = 5_000 if args.quick else 30_000
    rng = np.random.default_rng(0)
    with tempfile.TemporaryDirectory() as tmp:
        opts = CompileOptions(cache=Path(tmp) / "cache")
        lib = _build_hand_c(Path(tmp))

        net5 = CpgNetwork(chain(5, 5.0, 2 * np.pi / 5))
        p5, x5 = net5.parameters(), net5.random_state(rng)
        t_np = numpy_loop(net5, p5, x5, np_steps, dt)
        t_sp = scipy_ivp(net5, p5, x5, np_steps, dt)
        t_cc = compiled(net5, p5, x5, steps, dt, opts)
        t_hc = hand_c(net5, p5, x5, steps, dt, lib)
        stepper = net5.simulator(dt=dt, options=opts).stepper()
        stepper.inputs[0][:] = x5
        stepper.inputs[1][:] = p5
        stepper.inputs[2][0] = dt
        call_us = min(stepper.timeit(100_000) for _ in range(3)) * 1e6
        print(f"N=5 chain, Euler {dt * 1e3:g} ms, {steps} steps (numpy/scipy {np_steps}):")
        for name, t in (
            ("numpy loop", t_np),
            ("scipy solve_ivp RK45", t_sp),
            ("compiled CasADi", t_cc),
            ("hand-written C", t_hc),
        ):
            print(f"  {name:22s} {t * 1e6:9.3f} us/step  {1 / t:14,.0f} steps/s")
        print(f"BENCH cpg_n5_speedup_vs_numpy {t_np / t_cc:.1f}")
        print(f"BENCH cpg_n5_speedup_vs_scipy {t_sp / t_cc:.1f}")
        print(f"BENCH cpg_n5_slowdown_vs_hand_c {t_cc / t_hc:.2f}")
        print(f"BENCH cpg_step_call_us {call_us:.3f}")

        per_edge = {}
        for n in (100, 1000):
            t0 = time.perf_counter()
            net = CpgNetwork(ring(n))
            sim = net.simulator(dt=dt, options=opts)
            p, x0 = net.parameters(), net.random_state(rng)
            sim.run(x0, p, 100)
            build = time.perf_counter() - t0
            ring_steps = 2_000 if args.quick else 10_000
            t_c = compiled(net, p, x0, ring_steps, dt, opts)
            t_n = numpy_loop(net, p, x0, min(np_steps, 2_000), dt)
            t_s = scipy_ivp(net, p, x0, 200 if args.quick else 1_000, dt)
            t_h = hand_c(net, p, x0, ring_steps, dt, lib)
            e = len(net.graph.directed())
            per_edge[n] = t_c / e
            print(f"ring N={n} ({e} directed edges): build+compile {build:.2f} s")
            for name, t in (
                ("numpy loop", t_n),
                ("scipy solve_ivp RK45", t_s),
                ("compiled CasADi", t_c),
                ("hand-written C", t_h),
            ):
                print(f"  {name:22s} {t * 1e6:9.2f} us/step  {1 / t:12,.0f} steps/s")
            print(f"BENCH cpg_ring{n}_speedup_vs_numpy {t_n / t_c:.1f}")
            print(f"BENCH cpg_ring{n}_slowdown_vs_hand_c {t_c / t_h:.2f}")
            print(f"BENCH cpg_ring{n}_ns_per_edge_step {t_c / e * 1e9:.2f}")
            if n == 1000:
                print(f"BENCH cpg_ring1000_compile_s {build:.2f}")
        print(f"BENCH cpg_edge_cost_ratio_1000_vs_100 {per_edge[1000] / per_edge[100]:.2f}")
        sweep_benchmark(args.quick, opts)


if __name__ == "__main__":
    main()
