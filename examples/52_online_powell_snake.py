"""Paper 5.2: online optimisation of the YaMoR snake's gait with Powell's method while it moves.

The snake (5 modules, CPG chain, omega = 0.6 pi, X = 0) never stops: every evaluation uploads a
new shared amplitude R in [0, 0.6] rad and phase lag varphi in [0, pi] (the old gait runs on for
8 s), settles 7 s, and measures the speed over an 8 s window (distance, any direction). Powell's
method (tol_Brent 0.05, tol_Powell 0.02) searches from R = 0.3 rad, varphi = pi/2 (R: the
paper's start is not given); the 9 x 9 systematic search runs the same way. The paper found
R = 0.59 rad, varphi = 0.81 rad, about 2.1 cm/s, and 2.06 cm/s on the grid.

Writes online_powell.csv, online_grid.csv, online_powell.png (grid speeds with the Powell path),
online_powell.json, and the evaluation logs (a stopped run resumes from them).

Run: python examples/52_online_powell_snake.py [--short] [--out DIR]
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from cosim.learning.online import OnlineRobot, grid_search, powell_online

PAPER = {"amplitude_rad": 0.59, "lag_rad": 0.81, "speed_cm_s": 2.1, "grid_speed_cm_s": 2.06}


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Run Powell and the grid online; write CSV/PNG/JSON into ``out_dir``; return the summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    phases = (1.0, 2.0, 2.0) if short else (8.0, 7.0, 8.0)
    budget, n_grid = (4, 2) if short else (60, 9)
    robot = OnlineRobot(upload_s=phases[0], settle_s=phases[1], window_s=phases[2])
    powell = powell_online(
        robot, start=(0.3, math.pi / 2), max_evaluations=budget, log=out / "powell_log.json"
    )
    grid_robot = OnlineRobot(upload_s=phases[0], settle_s=phases[1], window_s=phases[2])
    grid = grid_search(grid_robot, n=n_grid, log=out / "grid_log.json")
    header = ["amplitude_rad", "lag_rad", "speed_cm_s", "time_s"]
    for name, res in (("powell", powell), ("grid", grid)):
        rows = [
            (e["amplitude"], e["lag"], 100 * e["speed"], e.get("time_s", float("nan")))
            for e in res.evaluations
        ]
        save_csv(out / f"online_{name}.csv", header, rows)

    import matplotlib.pyplot as plt

    speeds = np.array([100 * e["speed"] for e in grid.evaluations]).reshape(n_grid, n_grid)
    amp = np.linspace(*robot.space.amplitude_bounds, n_grid)
    lag = np.linspace(*robot.space.lag_bounds, n_grid)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    mesh = ax.pcolormesh(lag, amp, speeds, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="speed (cm/s)")
    path = np.array([[e["lag"], e["amplitude"]] for e in powell.evaluations])
    ax.plot(path[:, 0], path[:, 1], "w.-", lw=0.8, ms=4, label="Powell, in order")
    ax.plot(powell.best[1], powell.best[0], "r*", ms=14, label="Powell's best")
    ax.plot(PAPER["lag_rad"], PAPER["amplitude_rad"], "kx", ms=10, label="paper's optimum")
    ax.set(xlabel="phase lag varphi (rad)", ylabel="amplitude R (rad)", title="YaMoR snake, online")
    ax.legend(loc="lower right", fontsize=8)
    save_figure(fig, out / "online_powell.png")
    summary = {
        "short": short,
        "phases_s": {"upload": phases[0], "settle": phases[1], "window": phases[2]},
        "powell": {
            "best_amplitude_rad": float(powell.best[0]),
            "best_lag_rad": float(powell.best[1]),
            "best_speed_cm_s": 100 * powell.best_speed,
            "evaluations": len(powell.evaluations),
            "converged": powell.converged,
            "robot_time_s": powell.evaluations[-1].get("time_s"),
        },
        "grid": {
            "n": n_grid,
            "best_amplitude_rad": float(grid.best[0]),
            "best_lag_rad": float(grid.best[1]),
            "best_speed_cm_s": 100 * grid.best_speed,
        },
        "paper": PAPER,
    }
    save_json(out / "online_powell.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
