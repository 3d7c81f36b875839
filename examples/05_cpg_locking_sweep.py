"""Locking region of a 5-oscillator chain: convergence time over (coupling weight, phase bias).

A chain of 5 oscillators (a_r = a_x = 20 1/s, R_i = 0.5 rad, Euler 10 ms) with slightly
detuned intrinsic frequencies (omega_i = pi/2 + DETUNE (i - 2) rad/s) starts from one
random state (seeded) for every set. Every (weight w, bias varphi) of a grid -- the same
weight on all 4 couplings, the same bias ``varphi_{i,i+1}`` on each -- is simulated for
20 s by ``CpgNetwork.sweep`` (one population kernel, every core) and analysed as
``oscillators.analysis`` does (lags within 0.1 rad of the desired ``varphi`` for good;
circular SD over the last half). Below a weight the detuning keeps the lags off the
desired pattern (phase locked with an offset, or drifting): no convergence. A few sets are
cross-checked against the scalar compiled simulator + ``cycles_to_converge``.

Writes ``locking_sweep.png`` (heat map of the convergence time of the sets that lock into
the desired pattern, the others grey, and the largest lag error), ``locking_sweep.csv``
(one row per set), ``locking_sweep.npz`` (the grids) and ``summary.json``. Full: 100 x 100
sets; ``--short``: 24 x 24 over 10 s.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

import loco_io
from oscillators import CpgNetwork, chain
from oscillators.analysis import cycles_to_converge, phases_from_states

N, DT, DETUNE, TOL = 5, 0.01, 0.1, 0.1
OMEGA = np.pi / 2 + DETUNE * (np.arange(N) - (N - 1) / 2)


def _crosscheck(net, x0, ps, res, picks, n_steps) -> float:
    """Largest |convergence time| difference (s) against the scalar path + analysis."""
    sim = net.simulator(dt=DT)
    pairs = [(k, k + 1) for k in range(N - 1)]
    worst = 0.0
    for k in picks:
        tr = sim.run(x0, ps[k], n_steps, states=True)
        phases = phases_from_states(tr.t, net.split_state(tr.y)["phi"])
        conv = cycles_to_converge(phases, pairs, net.desired_phase_differences(ps[k]), 1.0, TOL)
        a, b = conv.time, res.convergence_time[k]
        worst = max(worst, 0.0 if (np.isinf(a) and np.isinf(b)) else abs(a - b))
    return worst


def run(out_dir: Path, short: bool = False, seed: int = 7) -> dict:
    """Sweep, analyse, write PNG + CSV + NPZ + JSON; return the summary."""
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    n_w = n_b = 24 if short else 100
    duration = 10.0 if short else 20.0
    weights = np.linspace(0.25, 10.0, n_w)
    biases = np.linspace(-np.pi, np.pi, n_b, endpoint=False)
    net = CpgNetwork(chain(N, 5.0, 2 * np.pi / 5))
    ww, bb = np.meshgrid(weights, biases, indexing="ij")  # (n_w, n_b)
    ps = net.parameter_sets(weight=ww.ravel(), biases=bb.ravel(), omega=OMEGA, amplitude=0.5)
    x0 = net.random_state(np.random.default_rng(seed))
    t0 = time.perf_counter()
    res = net.sweep(ps, x0, duration=duration, dt=DT, tol=TOL)
    wall = time.perf_counter() - t0
    n_steps = res.settings["n_steps"]
    rng = np.random.default_rng(seed + 1)
    picks = sorted(rng.choice(len(ps), size=4 if short else 12, replace=False).tolist())
    check = _crosscheck(net, x0, ps, res, picks, n_steps)

    # the heat map shows sets that lock into the desired pattern for good: converged and
    # phase locked over the last half (a drifting set can pass within tol at the very end)
    conv_t = np.where(res.locked, res.convergence_time, np.inf).reshape(n_w, n_b)
    err = np.max(np.abs(res.lag_error), axis=1).reshape(n_w, n_b)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    extent = (biases[0], biases[-1] + (biases[1] - biases[0]), weights[0], weights[-1])
    cmap = plt.get_cmap("viridis").with_extremes(bad="0.8")
    im = axes[0].imshow(
        np.ma.masked_invalid(conv_t), origin="lower", aspect="auto", extent=extent, cmap=cmap
    )
    fig.colorbar(im, ax=axes[0], label="convergence time (s)")
    axes[0].set(
        xlabel="phase bias varphi (rad)",
        ylabel="coupling weight w (1/s)",
        title=f"time to lock within {TOL} rad (grey: not locked in {duration:g} s)",
    )
    im2 = axes[1].imshow(
        np.log10(np.maximum(err, 1e-6)), origin="lower", aspect="auto", extent=extent
    )
    fig.colorbar(im2, ax=axes[1], label="log10 max |lag error| (rad), last half")
    axes[1].set(xlabel="phase bias varphi (rad)", ylabel="coupling weight w (1/s)")
    fig.suptitle(
        f"5-chain, detuning {DETUNE} rad/s per oscillator: {len(ps)} sets in {wall:.2f} s"
    )
    save_figure(fig, out_dir / "locking_sweep.png")
    rows = [
        (
            float(ps[k, 3 * N + 2]),
            float(ps[k, 3 * N + 2 + net.layout.n_edges]),
            bool(res.converged[k]),
            bool(res.phase_locked[k]),
            bool(res.locked[k]),
            float(res.convergence_time[k]),
            float(np.max(np.abs(res.lag_error[k]))),
            float(np.max(res.lag_sd[k])),
        )
        for k in range(len(ps))
    ]
    save_csv(
        out_dir / "locking_sweep.csv",
        [
            "weight",
            "bias_rad",
            "converged",
            "phase_locked",
            "locked",
            "convergence_time_s",
            "max_lag_error_rad",
            "max_lag_sd_rad",
        ],
        rows,
    )
    loco_io.write_npz(
        out_dir / "locking_sweep.npz",
        dict(
            weights=weights,
            biases=biases,
            convergence_time=conv_t,
            converged=res.converged.reshape(n_w, n_b),
            phase_locked=res.phase_locked.reshape(n_w, n_b),
            locked=res.locked.reshape(n_w, n_b),
            max_lag_error=err,
        ),
    )
    locked = res.locked.reshape(n_w, n_b)
    lowest = weights[np.argmax(locked.any(axis=1))] if locked.any() else float("inf")
    every = locked.all(axis=1)
    lowest_all = weights[np.argmax(every)] if every.any() else float("inf")
    fin = np.isfinite(conv_t)
    summary = {
        "settings": {
            "N": N,
            "omega_rad_s": OMEGA.tolist(),
            "R_rad": 0.5,
            "a_r": 20.0,
            "a_x": 20.0,
            "dt_s": DT,
            "duration_s": duration,
            "tol_rad": TOL,
            "seed": seed,
            "weights": [float(weights[0]), float(weights[-1]), n_w],
            "biases_rad": [float(biases[0]), float(biases[-1]), n_b],
        },
        "n_sets": len(ps),
        "sweep_wall_s": wall,
        "fraction_converged": float(res.converged.mean()),
        "fraction_phase_locked": float(res.phase_locked.mean()),
        "fraction_locked": float(res.locked.mean()),
        "lowest_locking_weight": float(lowest),
        "lowest_weight_locking_at_every_bias": float(lowest_all),
        "median_convergence_time_s": float(np.median(conv_t[fin])) if fin.any() else None,
        "crosscheck_sets": picks,
        "crosscheck_max_time_difference_s": check,
    }
    save_json(out_dir / "summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
