"""HOAP-3 in Exudyn: the model's figures, standing still and a push that topples it.

Loads ``multibody/humanoids/hoap3.toml`` (the manual's masses, centres of mass, inertias and
link lengths), prints its mass and centre of mass, stands it for 10 s at zero set-points
(trunk drift, tilt, sole penetration, real-time factor on CPU time) and pushes it sideways
(40 N for 0.3 s at the trunk) until the fall detection triggers. Writes ``bodies.csv`` (mass
and centre of mass per body), ``standing.png`` (trunk height and tilt) and ``summary.json``.

Run: python examples/60_hoap3_model.py [--short] [--out DIR]   (full: ~5 s; short: ~3 s)
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from multibody import build_humanoid, load_humanoid


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Model figures, standing and a push; files into ``out_dir``; the JSON summary."""
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = load_humanoid("hoap3")
    save_csv(out / "bodies.csv", ["body", "mass_kg", "com_x_m", "com_y_m", "com_z_m"],
             [(b.name, b.mass, *b.com) for b in model.bodies])  # fmt: skip
    sim = build_humanoid(model)
    stand = 2.0 if short else 10.0
    sim.reset()
    _, p0 = sim.trunk_pose()
    ts, zs, tilts = [], [], []
    cpu = time.process_time()
    for _ in range(int(round(stand / 0.01))):
        sim.set_targets(np.zeros(sim.n_joints))
        sim.advance(0.01)
        ts.append(sim.time)
        zs.append(sim.trunk_pose()[1][2])
        tilts.append(math.degrees(sim.tilt()))
    cpu = time.process_time() - cpu
    _, p1 = sim.trunk_pose()
    fig, ax = plt.subplots(2, 1, figsize=(6, 4), sharex=True)
    ax[0].plot(ts, 1000 * np.asarray(zs))
    ax[0].set_ylabel("trunk height (mm)")
    ax[1].plot(ts, tilts)
    ax[1].set(ylabel="tilt (deg)", xlabel="t (s)")
    save_figure(fig, out / "standing.png")
    sim.reset()
    for _ in range(50):
        sim.advance(0.01)
    sim.push([0.0, 40.0, 0.0])
    for _ in range(30):
        sim.advance(0.01)
    sim.push([0.0, 0.0, 0.0])
    while not sim.fallen and sim.time < 4.0:
        sim.advance(0.01)
    summary = {
        "mass_kg": model.mass,
        "dof": model.n_dof,
        "driven_joints": list(model.joint_names),
        "com_standing_m": sim.model.com().tolist(),
        "standing_height_m": model.standing_height(),
        "stand_s": stand,
        "stand_drift_mm": 1000 * float(np.linalg.norm(p1[:2] - p0[:2])),
        "stand_max_tilt_deg": max(tilts),
        "stand_rtf_cpu": stand / cpu,
        "push": "40 N sideways for 0.3 s at the trunk's centre of mass, from t = 0.5 s",
        "fell": sim.fallen,
        "fall_time_s": sim.fall_time,
    }
    save_json(out / "summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
