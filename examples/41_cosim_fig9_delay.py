"""Paper Fig. 9: mean and max phase-lag error after 50 s vs link delay (0..300 ms).

Integration step 10 ms, communication step 50 ms, delays 0-300 ms (paper 5.1.2); policies
zero (the paper's option 1, used for its Fig. 9), hold (option 2) and extrapolate (option 3,
untested in the paper); the 5-oscillator chain alone (5 random starts, mean and SD) and with
the YaMoR snake body in the loop
(joint phases from peaks; the error is against the same body, start and duration with a
message every step and no delay). Writes fig9_delay.png, .json, .csv into the output folder.

Run: python examples/41_cosim_fig9_delay.py [--short] [--out DIR]
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from cosim.studies.paper import ChainSetup, body_reference_lags, delay_trial

POLICIES = ("zero", "hold", "extrapolate")
COMM_PERIOD = 0.05


def plan(short: bool) -> dict:
    """Delays (s), trials, duration (s) and start for chain and snake."""
    if short:
        return {"chain": ([0.0, 0.1, 0.3], 1, 20.0, "random"), "snake": ([0.1], 1, 20.0, "locked")}
    return {
        "chain": ([round(0.025 * k, 3) for k in range(13)], 5, 50.0, "random"),
        "snake": ([0.0, 0.05, 0.1, 0.2, 0.3], 1, 50.0, "random"),
    }


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Run the sweep, write CSV/JSON/PNG into ``out_dir``; return the JSON summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    setup = ChainSetup()
    p = plan(short)
    rows, references = [], {}
    for system, pols in (("chain", POLICIES), ("snake", ("hold",))):
        delays, trials, duration, start = p[system]
        for seed in range(trials):
            ref = None
            if system == "snake":  # the same body with ideal communication
                ref = references[seed] = body_reference_lags(setup, duration, start, seed)
            for d in delays:
                for policy in pols:
                    mean, mx = delay_trial(
                        setup, d, policy, COMM_PERIOD, seed, duration, system == "snake", ref, start
                    )
                    rows.append((system, d, policy, seed, mean, mx))
    summary: dict = {
        "short": short,
        "comm_period_s": COMM_PERIOD,
        "snake_reference_lags_rad": {k: v.tolist() for k, v in references.items()},
        "runs": {
            s: {"delays_s": p[s][0], "trials": p[s][1], "duration_s": p[s][2], "start": p[s][3]}
            for s in ("chain", "snake")
        },
    }
    for system, pols in (("chain", POLICIES), ("snake", ("hold",))):
        for policy in pols:
            sel = [r for r in rows if r[0] == system and r[2] == policy]
            ds = sorted({r[1] for r in sel})
            summary[f"{system}_{policy}"] = {
                "delay_s": ds,
                "mean_error_rad": [float(np.mean([r[4] for r in sel if r[1] == d])) for d in ds],
                # SD over the random starts, the paper's error bars
                "mean_error_sd_rad": [_sd([r[4] for r in sel if r[1] == d]) for d in ds],
                "max_error_rad": [float(np.max([r[5] for r in sel if r[1] == d])) for d in ds],
            }
    _write(out, rows, summary)
    return summary


def _sd(values) -> float:
    """Sample SD over the trials (0 for one trial)."""
    return float(np.std(values, ddof=1)) if len(values) > 1 else 0.0


def _write(out: Path, rows, summary: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    save_csv(
        out / "fig9_delay.csv",
        ["system", "delay_s", "policy", "trial", "mean_error_rad", "max_error_rad"],
        rows,
    )
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, d in summary.items():
        if not isinstance(d, dict) or "delay_s" not in d:
            continue
        x = 1000 * np.array(d["delay_s"])
        line = ax.errorbar(
            x, d["mean_error_rad"], yerr=d["mean_error_sd_rad"], fmt="o-", capsize=2,
            label=f"{key} mean +- SD",
        )[0]
        ax.plot(x, d["max_error_rad"], "--", color=line.get_color(), label=f"{key} max")
    ax.set(
        xlabel="link delay (ms)",
        ylabel="phase-lag error at the end (rad)",
        title=f"Fig. 9: phase-lag error vs delay (communication step "
        f"{1000 * summary['comm_period_s']:.0f} ms)",
    )
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.tight_layout()
    save_figure(fig, out / "fig9_delay.png")
    save_json(out / "fig9_delay.json", summary)


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
