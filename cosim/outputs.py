"""Files of an experiment: time series (CSV, NPZ), JSON summary, PNG plots, optional GIF."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

import loco_io

from .result import atomic_write_text, dump_json

__all__ = ["write_outputs"]


def _held(t_to: np.ndarray, t_from: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Resample a signal onto ``t_to`` by zero-order hold (the last sample at or before)."""
    if t_from.shape == t_to.shape and np.array_equal(t_from, t_to):
        return values
    k = np.searchsorted(t_from, t_to + 1e-12, side="right") - 1
    return values[np.clip(k, 0, len(t_from) - 1)]


def _table(res, info: dict) -> tuple[list[str], np.ndarray]:
    """One table on the plant's time base; signals of other rates are held (multi-rate runs)."""
    names = info["modules"]
    t, q = res["plant.q"]
    cols, head = [t], ["t_s"]
    for k, n in enumerate(names):
        cols.append(q[:, k])
        head.append(f"q_{n}_rad")

    def add(address: str, column: int, label: str) -> None:
        ts, v = res[address]
        cols.append(_held(t, ts, v[:, column]))
        head.append(label)

    for n in names:
        if f"{n}.theta" in res.signals:
            add(f"{n}.theta", 0, f"theta_{n}_rad")
            add(f"{n}.pr", 0, f"phi_{n}_rad")
    if "controller.u" in res.signals:
        for k, n in enumerate(names):
            add("controller.u", k, f"u_{n}_rad")
    for k, axis in enumerate("xyz"):
        add("plant.position", k, f"{axis}_m")
    add("plant.heading", 0, "heading_rad")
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
        files.update(_plots(folder, head, table, info, cfg.outputs.plot_window))
    if cfg.outputs.video:
        files["video"] = str(_video(folder, table, head))
    summary["files"] = files
    files["summary"] = str(folder / "summary.json")
    dump_json(folder / "summary.json", summary)
    return files


def _plots(
    folder: Path,
    head: list[str],
    table: np.ndarray,
    info: dict,
    window: tuple[float, float] | None = None,
) -> dict[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = {h: k for k, h in enumerate(head)}
    t = table[:, 0]
    sel = np.ones(len(t), bool) if window is None else (t >= window[0]) & (t <= window[1])
    names = info["modules"]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    out = {}
    span = "" if window is None else f", {window[0]:g}-{window[1]:g} s"
    # joints: one panel per joint, measurement solid and set-point dashed in the same colour
    fig, axes = plt.subplots(
        len(names), 1, figsize=(9, 1.3 + 1.5 * len(names)), sharex=True, squeeze=False
    )
    for k, n in enumerate(names):
        ax, c = axes[k, 0], colours[k % len(colours)]
        ax.plot(t[sel], table[sel, col[f"q_{n}_rad"]], color=c, lw=1.0, label="measured q")
        ref = f"theta_{n}_rad" if f"theta_{n}_rad" in col else f"u_{n}_rad"
        if ref in col:
            ax.plot(t[sel], table[sel, col[ref]], "--", color=c, lw=0.9, label="set-point")
        ax.set_ylabel(f"{n}\n(rad)")
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(f"Joint angles: measured and set-point{span}")
    axes[0, 0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.12), ncol=2, frameon=False)
    axes[-1, 0].set_xlabel("time (s)")
    out["plot_joints"] = _save(fig, folder / "joints.png")
    if "pairs" in info:
        fig, ax = plt.subplots(figsize=(9, 4))
        for k, ((i, j), want) in enumerate(zip(info["pairs"], info["desired_lags"], strict=True)):
            d = table[sel, col[f"phi_{names[j]}_rad"]] - table[sel, col[f"phi_{names[i]}_rad"]]
            err = np.angle(np.exp(1j * (d - want)))
            err[np.abs(np.diff(err, prepend=err[:1])) > np.pi] = np.nan  # no line across a wrap
            ax.plot(t[sel], err, color=colours[k % len(colours)], label=f"{names[j]} - {names[i]}")
        ax.set(
            xlabel="time (s)",
            ylabel="phase-lag error (rad)",
            title=f"Phase-lag errors: (phi_j - phi_i) - desired{span}",
            ylim=(-np.pi, np.pi),
        )
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, title="pair")
        out["plot_phases"] = _save(fig, folder / "phases.png")
    fig, ax = plt.subplots(figsize=(6.5, 5))
    x, y = 100 * table[:, col["x_m"]], 100 * table[:, col["y_m"]]
    ax.plot(x, y, label="marker track")
    ax.plot(x[0], y[0], "go", label="start")
    ax.plot(x[-1], y[-1], "rs", label="end")
    ax.set(xlabel="x (cm)", ylabel="y (cm)", title="Marker track on the floor")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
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
