"""Thesis ch. 4.1-4.2 on HOAP-3: the feature waveform fitted to the reference walk, walked.

The right hip pitch of the model-based reference walk (example 61) is fitted with the
features switched on one at a time, as the thesis built the function up (its Tables 4.1-4.3
and Figs. 4.4, 4.6, 4.9, 4.11): an asymmetric triangle (A, B, C, D, E), dual halves, width
and skew, squareness; then every joint with all features (the right knee: Fig. 4.12). The
right leg's fits form the 55-parameter reduced walking vector (left leg by symmetry, ankle
roll on the hip roll's shape). HOAP-3 starts standing, the set-points grow linearly into the
waveform over 4 s (crescendo, Fig. 4.13), and it walks 10 times from perturbed starts:
success rate and speed. Fig. 4.16: the left knee's set-point and actual angle.

Writes ``features_hip_pitch.csv`` / ``.png`` (tables and figures per feature level),
``fits.csv`` (RMS per joint, own fit and 55-parameter), ``knee.png``, ``crescendo.png``,
``left_knee_tracking.png``, ``runs.csv``, ``p55.json`` and ``summary.json``.

Run: python examples/62_hoap3_waveform_fit.py [--short] [--out DIR]
(full: 16 starts per fit, 10 runs of 14 s, ~3 min; short: 3 starts, 1 run of 8 s, ~40 s)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from cosim.studies.hoap3 import RAMP_S, fit_reference, run_waveform, waveform_trajectory
from multibody import WalkPlan, build_humanoid, load_humanoid, perturbed_runs, plan_walk
from oscillators.controllers import Features, fit_waveform, walking_joint_names

#: Feature levels of the thesis's build-up (Tables 4.1-4.3, Figs. 4.4, 4.6, 4.9, 4.11).
LEVELS = {
    "triangle (Table 4.1, Fig. 4.4)": Features(True, False, False, False, False),
    "dual triangle (Table 4.2, Fig. 4.6)": Features(True, True, False, False, False),
    "width + skew (Table 4.3, Fig. 4.9)": Features(True, True, True, True, False),
    "squareness (Fig. 4.11)": Features(),
}


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Fit, plot and walk; files into ``out_dir``; the JSON summary."""
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = load_humanoid("hoap3")
    gait = plan_walk(model, WalkPlan(n_steps=8 if short else 12))
    n_starts = 3 if short else 16
    t0, t1 = gait.steady_window(2)
    sel = (gait.t >= t0) & (gait.t < t1)
    t, hip = gait.t[sel], gait.joint("r_hip_pitch")[sel]
    rows, fig = [], plt.figure(figsize=(7, 8))
    for k, (label, feats) in enumerate(LEVELS.items()):
        f = fit_waveform(t, hip, feats, period=gait.plan.period, n_starts=n_starts)
        rows.append([label, math.degrees(f.rms), *(f"{n}={v:.4g}" for n, v in f.params.items())])
        ax = fig.add_subplot(len(LEVELS), 1, k + 1)
        ax.plot(t, np.degrees(hip), "k", lw=1, label="reference")
        rms = math.degrees(f.rms)
        ax.plot(t, np.degrees(f.evaluate(t)), "r--", label=f"fit, RMS {rms:.2f} deg")
        ax.set_title(label, fontsize=8)
        ax.set_ylabel("deg")
        ax.legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    save_figure(fig, out / "features_hip_pitch.png")
    save_csv(out / "features_hip_pitch.csv", ["level", "rms_deg", "parameters"],
             [[r[0], r[1], " ".join(r[2:])] for r in rows])  # fmt: skip
    fitted = fit_reference(gait, n_starts=n_starts)
    names = walking_joint_names()
    save_csv(out / "fits.csv", ["joint", "rms_own_fit_deg", "rms_55_parameters_deg"],
             [(n, math.degrees(fitted.rms_direct[n]), math.degrees(fitted.rms_reduced[n]))
              for n in names])  # fmt: skip
    fig, ax = plt.subplots(figsize=(7, 3))
    w = fitted.joint_waveforms(t)
    ax.plot(t, np.degrees(gait.joint("r_knee_pitch")[sel]), "k", label="reference")
    ax.plot(t, np.degrees(w[:, names.index("r_knee_pitch")]), "r--", label="55-parameter waveform")
    ax.set(xlabel="t (s)", ylabel="right knee (deg)", title="Fig. 4.12 analogue")
    ax.legend(fontsize=7)
    save_figure(fig, out / "knee.png")
    q_of_t = waveform_trajectory(fitted.vector, 0.0, RAMP_S)
    tc = np.arange(0.0, RAMP_S + 2 * fitted.period, 0.01)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    qc = np.array([q_of_t(x) for x in tc])
    for j in range(5):
        ax.plot(tc, np.degrees(qc[:, j]), label=names[j])
    ax.set(xlabel="t (s)", ylabel="set-point (deg)", title="crescendo start (Fig. 4.13 analogue)")
    ax.legend(fontsize=6)
    save_figure(fig, out / "crescendo.png")
    duration = 8.0 if short else 14.0
    sim = build_humanoid(model)
    rec = run_waveform(fitted.vector, duration, sim=sim, record=True)
    k = names.index("l_knee_pitch")
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(rec.t, np.degrees(rec.q_ref[:, k]), "k--", lw=0.8, label="set-point")
    ax.plot(rec.t, np.degrees(rec.q[:, k]), "b", lw=0.8, label="actual")
    ax.set(xlabel="t (s)", ylabel="left knee (deg)", title="Fig. 4.16 analogue")
    ax.legend(fontsize=7)
    save_figure(fig, out / "left_knee_tracking.png")
    runs = [rec] if short else perturbed_runs(sim, q_of_t, duration, (RAMP_S, duration), 10)
    save_csv(out / "runs.csv", ["run", "fell", "fall_time_s", "distance_m", "speed_m_s"],
             [(i, r.fell, r.fall_time, r.distance, r.speed) for i, r in enumerate(runs)])
    ok = [r for r in runs if not r.fell]
    save_json(out / "p55.json", dict(zip(_layout_names(), map(float, fitted.vector), strict=True)))
    summary = {
        "fit_rms_deg": {n: math.degrees(fitted.rms_reduced[n]) for n in names},
        "fit_rms_own_deg": {n: math.degrees(fitted.rms_direct[n]) for n in names},
        "hip_pitch_rms_by_level_deg": {r[0]: r[1] for r in rows},
        "runs": len(runs),
        "success_rate": len(ok) / len(runs),
        "mean_speed_m_s": float(np.mean([r.speed for r in ok])) if ok else 0.0,
        "ramp_s": RAMP_S,
        "duration_s": duration,
        "thesis": "cart-table approximation: 100 % success; 0.05 m/s (Sec. 4.3), 0.15 m/s "
        "(summary)",
    }
    save_json(out / "summary.json", summary)
    return summary


def _layout_names() -> tuple[str, ...]:
    from cosim.studies.hoap3 import walking_controller

    return walking_controller().layout.names


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
