"""Paper Fig. 8: cycles to converge vs communication step (1..30 integration steps).

The figure's system: the paper's test chain with an oscillation period of 2 s (omega = pi
rad/s; the caption), integration step 10 ms, five random starts per point (mean and SD);
policies "zero" (option 1: coupling only at message instants, the paper's Fig. 8) and "hold"
(option 2: last message held, "data not shown" in the paper), the 5-oscillator chain alone
and with the YaMoR snake body in
the loop (phases from the measured joint angles; converged once the oscillators are and the
joint lags stay within 0.1 rad of the lags the body settles to). Writes
fig8_convergence.png, .json, .csv into the output folder.

Run: python examples/40_cosim_fig8_convergence.py [--short] [--out DIR]
(full mode: a few minutes for the chain, several more for the Exudyn snake).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from cosim.studies.paper import ChainSetup, convergence_trial

POLICIES = ("zero", "hold")  # the paper's option 1 (its Fig. 8) and option 2
FIG8_OMEGA = np.pi  # rad/s: the figure's 2 s period


def plan(short: bool) -> dict:
    """What to run: comm steps, trials and the longest run (s) for chain and snake."""
    if short:
        return {"chain": ([1, 10], 1, 60.0), "snake": ([1], 1, 40.0)}
    return {"chain": (list(range(1, 31)), 5, 150.0), "snake": ([1, 10, 20, 30], 2, 150.0)}


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Run the sweep, write CSV/JSON/PNG into ``out_dir``; return the JSON summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    # Fig. 8 is 'a system with an oscillation period of 2 s' (caption): omega = pi rad/s
    setup = ChainSetup(omega=FIG8_OMEGA)
    p = plan(short)
    rows = []
    for system in ("chain", "snake"):
        steps, trials, max_duration = p[system]
        for k in steps:
            for policy in POLICIES:
                if system == "snake" and short and policy == "hold":
                    continue  # k = 1: hold and zero are the same run
                for seed in range(trials):
                    c = convergence_trial(setup, k, policy, seed, max_duration, system == "snake")
                    rows.append((system, k, policy, seed, c))
    summary = _summarise(rows, short, p)
    _write(out, rows, summary)
    return summary


def _summarise(rows, short, p) -> dict:
    res: dict = {
        "short": short,
        "tolerance_rad": 0.1,
        "settle_cycles": 2.0,
        "max_duration_s": {s: p[s][2] for s in ("chain", "snake")},
        "trials": {s: p[s][1] for s in ("chain", "snake")},
    }
    for system in ("chain", "snake"):
        for policy in POLICIES:
            sel = [r for r in rows if r[0] == system and r[2] == policy]
            steps = sorted({r[1] for r in sel})
            mean, sd, n_conv = [], [], []
            for k in steps:
                vals = [r[4] for r in sel if r[1] == k]
                finite = [v for v in vals if np.isfinite(v)]
                n_conv.append(len(finite))
                every = len(finite) == len(vals)
                mean.append(float(np.mean(finite)) if every else None)
                # SD over the random starts: the paper's error bars
                sd.append(float(np.std(finite, ddof=1)) if every and len(finite) > 1 else None)
            res[f"{system}_{policy}"] = {
                "comm_steps": steps,
                "mean_cycles": mean,
                "sd_cycles": sd,
                "n_converged": n_conv,
            }
    for key in ("chain_zero", "chain_hold"):
        z = res[key]
        pts = [(k, v) for k, v in zip(z["comm_steps"], z["mean_cycles"], strict=True) if v]
        if len(pts) >= 2:
            slope, icpt = np.polyfit(*zip(*pts, strict=True), 1)
            res[f"{key}_linear_fit"] = {
                "cycles_per_comm_step": float(slope),
                "intercept_cycles": float(icpt),
            }
    return res


def _write(out: Path, rows, summary: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    save_csv(
        out / "fig8_convergence.csv",
        ["system", "comm_steps", "policy", "trial", "cycles_to_converge"],
        rows,
    )
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, system in zip(axes, ("chain", "snake"), strict=True):
        for policy, mk in zip(POLICIES, ("o", "s"), strict=True):
            sel = [r for r in rows if r[0] == system and r[2] == policy and np.isfinite(r[4])]
            if not sel:
                continue
            ax.plot(
                [r[1] for r in sel], [r[4] for r in sel], mk, alpha=0.4, label=f"{policy} (trials)"
            )
            d = summary[f"{system}_{policy}"]
            pts = [
                (k, v, e or 0.0)
                for k, v, e in zip(d["comm_steps"], d["mean_cycles"], d["sd_cycles"], strict=True)
                if v
            ]
            if pts:
                ks, vs, es = zip(*pts, strict=True)
                ax.errorbar(ks, vs, yerr=es, fmt="-", capsize=2, label=f"{policy} mean +- SD")
        title = "5-oscillator chain" if system == "chain" else "with the YaMoR snake body"
        ax.set(xlabel="communication step (integration steps of 10 ms)", title=title)
        ax.legend(fontsize=8, loc="upper left", frameon=False)
    axes[0].set_ylabel("cycles to converge (all lags within 0.1 rad)")
    fig.suptitle("Fig. 8: convergence vs communication step (missing points: not converged)")
    fig.tight_layout()
    save_figure(fig, out / "fig8_convergence.png")
    save_json(out / "fig8_convergence.json", summary)


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
