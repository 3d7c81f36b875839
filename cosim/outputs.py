"""Files of an experiment: time series (CSV, NPZ), JSON summary, PNG plots, optional GIF."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

import loco_io

from .result import atomic_write_text, dump_json

__all__ = ["write_outputs"]


def _table(res, info: dict) -> tuple[list[str], np.ndarray]:
    names = info["modules"]
    t, q = res["plant.q"]
    cols, head = [t], ["t_s"]
    for k, n in enumerate(names):
        cols.append(q[:, k])
        head.append(f"q_{n}_rad")
    for n in names:
        key = f"{n}.theta"
        if key in res.signals:
            cols.append(res[key][1][:, 0])
            head.append(f"theta_{n}_rad")
            cols.append(res[f"{n}.pr"][1][:, 0])
            head.append(f"phi_{n}_rad")
    if "controller.u" in res.signals:
        u = res["controller.u"][1]
        for k, n in enumerate(names):
            cols.append(u[:, k])
            head.append(f"u_{n}_rad")
    pos = res["plant.position"][1]
    cols += [pos[:, 0], pos[:, 1], pos[:, 2], res["plant.heading"][1][:, 0]]
    head += ["x_m", "y_m", "z_m", "heading_rad"]
    return head, np.column_stack(cols)


def write_outputs(folder: Path, res, info: dict, summary: dict, cfg) -> dict[str, str]:
    """Write every output file into ``folder``; return ``{kind: path}``."""
    files: dict[str, str] = {}
    head, table = _table(res, info)
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(head)
    w.writerows(np.round(table, 9).tolist())
    files["csv"] = str(atomic_write_text(folder / "timeseries.csv", buf.getvalue()))
    files["npz"] = str(res.save_npz(folder / "timeseries.npz"))
    if cfg.outputs.plot:
        files.update(_plots(folder, head, table, info))
    if cfg.outputs.video:
        files["video"] = str(_video(folder, table, head))
    summary["files"] = files
    files["summary"] = str(folder / "summary.json")
    dump_json(folder / "summary.json", summary)
    return files


def _plots(folder: Path, head: list[str], table: np.ndarray, info: dict) -> dict[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = {h: k for k, h in enumerate(head)}
    t = table[:, 0]
    names = info["modules"]
    out = {}
    fig, ax = plt.subplots(figsize=(8, 4))
    for n in names:
        ax.plot(t, table[:, col[f"q_{n}_rad"]], label=f"q {n}")
        if f"theta_{n}_rad" in col:
            ax.plot(t, table[:, col[f"theta_{n}_rad"]], "--", lw=0.8, label=f"set-point {n}")
    ax.set(xlabel="time (s)", ylabel="joint angle (rad)", title="Joint angles")
    ax.legend(fontsize=7, ncol=2)
    out["plot_joints"] = _save(fig, folder / "joints.png")
    if "pairs" in info:
        fig, ax = plt.subplots(figsize=(8, 4))
        for (i, j), want in zip(info["pairs"], info["desired_lags"], strict=True):
            d = table[:, col[f"phi_{names[j]}_rad"]] - table[:, col[f"phi_{names[i]}_rad"]]
            err = np.angle(np.exp(1j * (d - want)))
            ax.plot(t, err, label=f"{names[i]}-{names[j]}")
        ax.set(xlabel="time (s)", ylabel="phase-lag error (rad)", title="Phase differences")
        ax.axhline(0, color="k", lw=0.5)
        ax.legend(fontsize=7)
        out["plot_phases"] = _save(fig, folder / "phases.png")
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(table[:, col["x_m"]], table[:, col["y_m"]])
    ax.plot(table[0, col["x_m"]], table[0, col["y_m"]], "go", label="start")
    ax.plot(table[-1, col["x_m"]], table[-1, col["y_m"]], "rs", label="end")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="Marker trajectory on the floor")
    ax.axis("equal")
    ax.legend()
    out["plot_trajectory"] = _save(fig, folder / "trajectory.png")
    return out


def _save(fig, path: Path) -> str:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    loco_io.save_figure(fig, path, dpi=100)
    plt.close(fig)
    return str(path)


def _video(folder: Path, table: np.ndarray, head: list[str], fps: int = 10) -> Path:
    """Top view of the marker and its heading as an animated GIF (multibody's writer)."""
    import matplotlib.pyplot as plt

    from multibody import save_animation

    col = {h: k for k, h in enumerate(head)}
    t, x, y, h = (table[:, col[k]] for k in ("t_s", "x_m", "y_m", "heading_rad"))
    every = max(1, int(round(1 / fps / max(t[1] - t[0], 1e-9))))
    frames = list(range(0, len(t), every))
    fig, ax = plt.subplots(figsize=(4, 4))
    pad = 0.1
    ax.set(xlim=(x.min() - pad, x.max() + pad), ylim=(y.min() - pad, y.max() + pad))
    ax.set_aspect("equal")
    (trail,) = ax.plot([], [], lw=1)
    (arrow,) = ax.plot([], [], "r-", lw=2)
    label = ax.set_title("")

    def draw(i: int) -> None:
        k = frames[i]
        trail.set_data(x[: k + 1], y[: k + 1])
        arrow.set_data([x[k], x[k] + 0.05 * np.cos(h[k])], [y[k], y[k] + 0.05 * np.sin(h[k])])
        label.set_text(f"t = {t[k]:.1f} s")

    try:
        return save_animation(fig, draw, len(frames), folder / "top_view.gif", fps)
    finally:
        plt.close(fig)
