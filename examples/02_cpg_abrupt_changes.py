"""Paper Figs. 6 and 7: abrupt changes of phase-lag signs, amplitudes and offsets.

A chain of 5 oscillators (omega = pi/2 rad/s, Euler 10 ms) starts from random initial
conditions in a travelling wave (varphi_ij = 2 pi / 5 in one direction, -2 pi / 5 in the
other); at t = 10 s the signs of the lags flip, at t = 20 s the amplitudes change, at
t = 30 s the offsets become non-zero. Fig. 6 uses the fast gains a_r = a_x = 20 1/s,
w_ij = 5; Fig. 7 the slow gains a_r = a_x = 2 1/s, w_ij = 2. The new amplitude and offset
values are not printed in the paper: reconstructed as R = 0.5 rad -> (0.2, 0.35, 0.5, 0.65,
0.8) rad and X = 0 -> (-0.3, -0.15, 0, 0.15, 0.3) rad. For each change the summary reports the
time (s) to settle (lags within 0.1 rad; r and x within 1 % of the new values) and the
largest step of theta between two 10 ms steps (smoothness).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_figure, save_json

from oscillators import CpgNetwork, chain
from oscillators.analysis import plot_cpg_run, wrap

N, OMEGA, LAG, DT = 5, np.pi / 2, 2 * np.pi / 5, 0.01
R_NEW = np.array([0.2, 0.35, 0.5, 0.65, 0.8])
X_NEW = np.array([-0.3, -0.15, 0.0, 0.15, 0.3])
GAINS = {"fig6_fast": (20.0, 5.0), "fig7_slow": (2.0, 2.0)}


def _settle_time(net, t, states, p, t0) -> float:
    s = net.split_state(states)
    n = net.n
    lag_des = net.desired_phase_differences(p)
    lag_err = np.abs(wrap(np.diff(s["phi"], axis=1) - lag_des)).max(axis=1)
    amp, off = p[n : 2 * n], p[2 * n : 3 * n]
    r_err = (np.abs(s["r"] - amp) / np.maximum(amp, 1e-3)).max(axis=1)
    x_err = (np.abs(s["x"] - off) / np.maximum(np.abs(off).max(), 0.1)).max(axis=1)
    ok = (lag_err < 0.1) & (r_err < 0.01) & (x_err < 0.01)
    sel = t >= t0
    bad = np.flatnonzero(~ok[sel])
    if not ok[sel][-1]:
        return float("inf")
    return float(t[sel][bad[-1] + 1] - t0) if bad.size else 0.0


def simulate(a: float, w: float, t_phase: float, seed: int):
    """One run of the protocol with gains ``a = a_r = a_x`` (1/s) and weights ``w``."""
    net = CpgNetwork(chain(N, w, LAG))
    p0 = net.parameters(omega=OMEGA, amplitude=0.5, a_r=a, a_x=a)
    p1 = net.parameters(omega=OMEGA, amplitude=0.5, a_r=a, a_x=a, biases=[-LAG] * 4)
    p2 = net.parameters(omega=OMEGA, amplitude=R_NEW, a_r=a, a_x=a, biases=[-LAG] * 4)
    p3 = net.parameters(omega=OMEGA, amplitude=R_NEW, offset=X_NEW, a_r=a, a_x=a, biases=[-LAG] * 4)
    k = int(round(t_phase / DT))
    sim = net.simulator(dt=DT)
    x0 = net.random_state(np.random.default_rng(seed))
    tr = sim.run(x0, p0, 4 * k, schedule=[(k, p1), (2 * k, p2), (3 * k, p3)], states=True)
    return net, tr, [p0, p1, p2, p3], k


def run(out_dir: Path, short: bool = False, seed: int = 6) -> dict:
    """Both figures; PNG + JSON per figure and a combined summary."""
    out_dir = Path(out_dir)
    t_phase = 5.0 if short else 10.0
    summary: dict = {
        "figures": "paper Figs. 6 and 7",
        "t_phase_s": t_phase,
        "seed": seed,
        "R_new_rad": R_NEW,
        "X_new_rad": X_NEW,
    }
    for name, (a, w) in GAINS.items():
        net, tr, ps, k = simulate(a, w, t_phase, seed)
        # r and x: full state output; theta = x + r cos(phi)
        s = net.split_state(tr.y)
        theta = s["x"] + s["r"] * np.cos(s["phi"])
        steps = np.abs(np.diff(theta, axis=0)).max(axis=1)
        res = {"a_r": a, "a_x": a, "w": w}
        for label, m in (("lag_sign_flip", 1), ("amplitude_change", 2), ("offset_change", 3)):
            end = min((m + 1) * k, len(tr.t) - 1)
            res[f"settle_{label}_s"] = _settle_time(
                net, tr.t[: end + 1], tr.y[: end + 1], ps[m], tr.t[m * k]
            )
            res[f"max_theta_step_after_{label}_rad"] = float(steps[m * k : m * k + 50].max())
        res["max_theta_step_rad"] = float(steps.max())
        events = [(tr.t[k], "lags flip"), (tr.t[2 * k], "R change"), (tr.t[3 * k], "X change")]
        fig = plot_cpg_run(
            net, tr.t, tr.y, events, f"abrupt parameter changes, a_r = a_x = {a:g} 1/s, w = {w:g}"
        )
        save_figure(fig, out_dir / f"{name}.png")
        save_json(out_dir / f"{name}.json", res)
        summary[name] = res
    save_json(out_dir / "fig6_fig7_summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
