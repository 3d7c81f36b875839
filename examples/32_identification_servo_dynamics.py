"""Servo dynamics and the CPG's amplitude/offset dynamics as linear systems (python-control).

1. A rate-limited second-order servo (wn 30 rad/s, zeta 0.7, 200 deg/s) answers a 60 deg step
   and a 1.5 Hz sine with 0.3 deg measurement noise; the model is fitted back from the two
   responses and exported as a python-control transfer function.
2. The CPG's amplitude dynamics r'' = a (a/4 (R - r) - r') (paper eq. 2) are critically damped
   with a double pole at -a/2: step response, settling time and Bode plot from python-control
   against the closed form, for a = 20 1/s (paper) and a = 5 1/s.
Writes ``servo_fit.png``, ``cpg_amplitude.png``, ``cpg_step.csv`` and ``dynamics_summary.json``.
"""

from __future__ import annotations

from pathlib import Path

import control
import numpy as np
from _common import cli, save_figure, save_json
from matplotlib.figure import Figure

from identification.io import write_table_csv
from identification.servo import ServoModel, ServoResponse, fit_servo_model
from oscillators.analysis import analyse_cpg_amplitude, cpg_amplitude_step, cpg_amplitude_system


def _servo_part(out_dir: Path, short: bool, rng: np.random.Generator) -> dict:
    truth = ServoModel(wn=30.0, zeta=0.7, rate_limit=200.0)
    t = np.arange(0.0, 1.0 if short else 2.0, 0.005)
    commands = {"step": np.where(t > 0.1, 60.0, 0.0), "sine": 30.0 * np.sin(2 * np.pi * 1.5 * t)}
    responses = {
        k: ServoResponse(t, u, truth.simulate(t, u) + rng.normal(0, 0.3, t.size))
        for k, u in commands.items()
    }
    fit = fit_servo_model(list(responses.values()))
    fig = Figure(figsize=(10, 3.8), layout="constrained")
    for ax, (name, r) in zip(fig.subplots(1, 2), responses.items(), strict=True):
        ax.plot(t, r.command, "k:", label="command")
        ax.plot(t, r.position, ".", ms=2, color="0.5", label="measured")
        ax.plot(t, fit.model.simulate(t, r.command), "C3-", label="fitted model")
        ax.set(xlabel="time (s)", ylabel="angle (deg)", title=f"{name} response")
        ax.legend(fontsize=8)
    save_figure(fig, out_dir / "servo_fit.png")
    tf = fit.model.to_control()
    return {
        "true": {"wn": truth.wn, "zeta": truth.zeta, "rate_limit": truth.rate_limit},
        "fitted": {"wn": fit.model.wn, "zeta": fit.model.zeta, "rate_limit": fit.model.rate_limit},
        "rmse_deg": fit.rmse_deg,
        "transfer_function": {"num": np.ravel(tf.num[0][0]), "den": np.ravel(tf.den[0][0])},
    }


def _cpg_part(out_dir: Path) -> dict:
    gains = (20.0, 5.0)
    t = np.linspace(0.0, 2.0, 801)
    fig = Figure(figsize=(11, 4), layout="constrained")
    ax_step, ax_mag = fig.subplots(1, 2)
    table = {"time_s": t}
    reports = {}
    w = np.logspace(-1, 3, 400)
    for a in gains:
        sys = cpg_amplitude_system(a)
        y = control.step_response(sys, T=t).outputs
        ax_step.plot(t, y, label=f"a = {a:g} 1/s (python-control)")
        ax_step.plot(t, cpg_amplitude_step(a, t), "k:", lw=1)
        mag = control.frequency_response(sys, w).magnitude
        ax_mag.loglog(w, np.ravel(mag), label=f"a = {a:g} 1/s")
        table[f"step_a{a:g}"] = y
        rep = analyse_cpg_amplitude(a)
        reports[f"a={a:g}"] = {
            "poles": [[p.real, p.imag] for p in rep.poles],
            "settling_time_s": rep.settling_time_s,
            "settling_time_analytic_s": rep.settling_time_analytic_s,
            "rise_time_s": rep.rise_time_s,
            "overshoot_pct": rep.overshoot_pct,
            "bandwidth_rad_s": rep.bandwidth_rad_s,
        }
    ax_step.set(xlabel="time (s)", ylabel="r / R", title="amplitude step (dotted: closed form)")
    ax_step.legend(fontsize=8)
    ax_mag.set(xlabel="frequency (rad/s)", ylabel="|G(jw)|", title="Bode magnitude")
    ax_mag.legend(fontsize=8)
    save_figure(fig, out_dir / "cpg_amplitude.png")
    write_table_csv(out_dir / "cpg_step.csv", table)
    return reports


def run(out_dir: Path, short: bool = False, seed: int = 3) -> dict:
    """Fit the servo, analyse the CPG amplitude dynamics, write PNG + CSV + JSON."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    summary = {
        "servo": _servo_part(out_dir, short, np.random.default_rng(seed)),
        "cpg_amplitude": _cpg_part(out_dir),
    }
    save_json(out_dir / "dynamics_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
