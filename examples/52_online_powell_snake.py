"""Paper 5.3: online Powell on the YaMoR snake (six repeats) and the 9 x 9 systematic search.

The snake (5 modules, CPG chain, omega = 0.6 pi, X = 0; search space ``paper_snake``: shared
amplitude R in [0, 0.6] rad and phase lag varphi in [0, pi]) never stops during a Powell run:
every evaluation uploads new parameters (the old gait runs on for 8 s), settles 7 s and
measures the speed over an 8 s window (distance, any direction). Powell's method (tol_Brent
0.05, tol_Powell 0.02) runs six times, each run one task of the evaluation engine, its repeat
index seeding the random start and the random initial CPG phases (the paper's starts are not
given): a table like the paper's Table 1 (v_maxval, t_maxval, v_final, t_final, robot time).
The systematic search evaluates the 9 x 9 grid as one batch of 81 independent candidates, each
from rest (parameters applied at t = 0, 7 s settling, 8 s window: no upload, there is no old
gait to keep running): the heat map of Fig. 14 with every Powell run's path overlaid. The
paper: R = 0.59 rad, varphi = 0.81 rad, about 2.1 cm/s; Powell's mean final speed 2.05 cm/s,
the grid's best 2.06 cm/s.

Full mode (the paper's settings): 6 runs of up to 120 evaluations of 23 s (the paper's runs
converged within 19-36 min, 50-95 evaluations) plus 81 grid points of 15 s. One 23 s snake
evaluation costs about 1.5 CPU s here (``SimSettings.online()``, loaded machine, 2 cores), so
about 6 x 90 x 1.5 s = 14 CPU min for Powell and 81 x 1 s for the grid: about 8-15 min on two
workers (``--engine process --workers 2`` or ``--engine dask``). Runs checkpoint: run again with the
same ``--out`` to resume (finished runs and grid points from ``*_records.json``, a run's own
evaluations from ``logs/``).

Writes online_snake.{csv,json,png} (the table and Fig. 12/16-style runs), online_grid.csv,
online_powell.png (Fig. 14), online_powell.json (summary) and the checkpoints.

Run: python examples/52_online_powell_snake.py [--short] [--out DIR] [--repeats N]
     [--budget N] [--seed S] [--resume rest|exact] [--engine serial|process|dask]
     [--workers N] [--scheduler ADDR]
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import save_csv, save_figure, save_json
from _online import online_cli, phases, powell_repeats

from cosim.learning.online_tasks import (
    PAPER,
    OnlineSpec,
    RestEvaluation,
    evaluate_checkpointed,
    grid_candidates,
)


def run(
    out_dir: str | Path,
    short: bool = False,
    engine=None,
    repeats: int | None = None,
    budget: int | None = None,
    seed: int = 0,
    resume: str = "rest",
) -> dict:
    """Powell repeats and the grid on ``engine`` (serial when None); write files; summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    repeats = repeats or (2 if short else 6)
    budget = budget or (4 if short else 120)
    n_grid = 2 if short else 9
    spec = OnlineSpec.paper("snake", **phases(short))
    records, table = powell_repeats(out, "snake", spec, repeats, budget, seed, engine,
                                    resume=resume)

    grid_spec = OnlineSpec.paper("snake", **phases(short))
    space = grid_spec.make_space()
    grid = evaluate_checkpointed(
        engine, RestEvaluation(grid_spec), grid_candidates(space, n_grid, seed),
        out / "grid_records.json", desc="9 x 9 grid",
    )
    header = ["amplitude_rad", "lag_rad", "speed_cm_s", "failure"]
    save_csv(out / "online_grid.csv", header,
             [(*r.metrics.get("x", [np.nan, np.nan]), 100 * r.fitness, r.failure or "")
              for r in grid])
    best_grid = max(grid, key=lambda r: r.fitness)

    import matplotlib.pyplot as plt

    speeds = np.array([100 * r.fitness for r in grid]).reshape(n_grid, n_grid)
    amp = np.linspace(*space.bounds[0], n_grid)
    lag = np.linspace(*space.bounds[1], n_grid)
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    mesh = ax.pcolormesh(lag, amp, speeds, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="speed from rest (cm/s)")
    for k, rec in enumerate(r for r in records if r.ok):
        path = np.array([e["x"] for e in rec.metrics["log"]])
        ax.plot(path[:, 1], path[:, 0], "w.", ms=3, alpha=0.7,
                label="Powell evaluations" if k == 0 else None)
        fin = rec.metrics["final"]
        ax.plot(fin[1], fin[0], "r*", ms=11, label="Powell final points" if k == 0 else None)
    opt = PAPER["snake"]["optimum"]
    ax.plot(opt["varphi"], opt["R"], "kx", ms=10, mew=2, label="paper's optimum")
    ax.set(xlabel="phase lag varphi (rad)", ylabel="amplitude R (rad)",
           title=f"YaMoR snake: {n_grid} x {n_grid} search and Powell (Fig. 14)")
    ax.legend(loc="lower right", fontsize=7)
    save_figure(fig, out / "online_powell.png")

    first = records[0]
    m = first.metrics if first.ok else {}
    finals = [row["v_final_cm_s"] for row in table["rows"]]
    summary = {
        "short": short,
        "phases_s": dict(zip(("upload", "settle", "window"), table["phases_s"], strict=True)),
        "powell": {
            "best_amplitude_rad": m.get("best", [None])[0],
            "best_lag_rad": m.get("best", [None, None])[1],
            "best_speed_cm_s": m.get("v_max_cm_s"),
            "final_speed_cm_s": m.get("v_final_cm_s"),
            "evaluations": m.get("evaluations"),
            "converged": m.get("converged"),
            "robot_time_s": None if not m else m["log"][-1]["time_s"],
        },
        "table": table["rows"],
        "mean": table["mean"],
        "powell_mean_final_cm_s": float(np.nanmean(finals)),
        "grid": {
            "n": n_grid,
            "best_amplitude_rad": best_grid.metrics["x"][0],
            "best_lag_rad": best_grid.metrics["x"][1],
            "best_speed_cm_s": 100 * best_grid.fitness,
            "failures": sum(not r.ok for r in grid),
        },
        "paper": {
            "optimum": opt,
            "grid_speed_cm_s": PAPER["snake"]["grid_speed_cm_s"],
            "powell_mean_final_cm_s": PAPER["snake"]["powell_mean_final_cm_s"],
        },
    }
    save_json(out / "online_powell.json", summary)
    return summary


if __name__ == "__main__":
    online_cli(run, __doc__)
