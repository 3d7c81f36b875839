"""HOAP-3's model-based reference walk: cart-table ZMP preview control and leg IK.

Stands for the cart-table trajectories the thesis took from Monje et al. (its Figs. 4.1 and
4.2): footsteps of 40 mm every 0.6 s (0.15 s double support), the ZMP reference on the
support sole, the centre of mass from the preview servo (python-control ``dlqr``, preview
1.6 s), the 10 leg joints from the analytic IK. Plots the plan (``plan.png``: ZMP, reference
and CoM, lateral and forward), the joint trajectories (``joints.png``, right and left leg)
and walks the model 10 times with perturbed starts (joint angles SD 0.5 deg, start
velocity up to 2 cm/s in x and y): success rate and speed (``runs.csv``, ``summary.json``).

Run: python examples/61_hoap3_reference_walk.py [--short] [--out DIR]
(full: 12 steps, 10 runs, ~1 min; short: 6 steps, 2 runs, ~15 s)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from multibody import (
    LEG_ORDER,
    WalkPlan,
    build_humanoid,
    inside_polygon,
    load_humanoid,
    perturbed_runs,
    plan_walk,
)


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Plan, plot and walk; files into ``out_dir``; the JSON summary."""
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = load_humanoid("hoap3")
    plan = WalkPlan(n_steps=6 if short else 12)
    gait = plan_walk(model, plan)
    outside = sum(not inside_polygon(gait.zmp[k], gait.support_polygon(k))
                  for k in range(gait.t.size))  # fmt: skip
    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for i, lab in enumerate("xy"):
        ax[i].plot(gait.t, gait.zmp_ref[:, i], "k--", lw=0.8, label="ZMP reference")
        ax[i].plot(gait.t, gait.zmp[:, i], "r", lw=0.8, label="ZMP (cart-table)")
        ax[i].plot(gait.t, gait.com[:, i], "b", label="CoM")
        ax[i].set_ylabel(f"{lab} (m)")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("t (s)")
    save_figure(fig, out / "plan.png")
    fig, ax = plt.subplots(5, 2, figsize=(8, 9), sharex=True)
    for j, name in enumerate(LEG_ORDER):
        a = ax[j % 5, j // 5]
        a.plot(gait.t, np.degrees(gait.q[:, j]))
        a.set_ylabel(name, fontsize=7)
    for a in ax[-1]:
        a.set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, out / "joints.png")
    sim = build_humanoid(model)
    window = (plan.walk_start, plan.duration)
    runs = perturbed_runs(sim, gait.at, plan.duration, window, 2 if short else 10)
    save_csv(out / "runs.csv", ["run", "fell", "fall_time_s", "distance_m", "speed_m_s", "cpu_s"],
             [(i, r.fell, r.fall_time, r.distance, r.speed, r.cpu_time)
              for i, r in enumerate(runs)])  # fmt: skip
    ok = [r for r in runs if not r.fell]
    summary = {
        "plan": {k: getattr(plan, k) for k in plan.__dataclass_fields__},
        "preview": {k: getattr(gait.preview, k) for k in gait.preview.__dataclass_fields__},
        "zmp_samples_outside_support": int(outside),
        "runs": len(runs),
        "success_rate": len(ok) / len(runs),
        "mean_speed_m_s": float(np.mean([r.speed for r in ok])) if ok else 0.0,
        "planned_speed_m_s": plan.step_length / plan.step_time,
        "rtf_cpu": float(np.mean([plan.duration / r.cpu_time for r in runs])),
    }
    save_json(out / "summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
