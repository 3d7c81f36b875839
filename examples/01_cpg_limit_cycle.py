"""Paper Fig. 4: a 5-oscillator chain converges from a random start and after a perturbation.

Chain of 5 bidirectionally coupled oscillators, omega = pi/2 rad/s, a_r = a_x = 20 1/s,
w_ij = 5, explicit Euler at 10 ms (paper section 3.1). The biases, amplitudes and offsets of
the figure are not given in the text: reconstructed as varphi_ij = 2 pi / 5 (as in Fig. 6),
R_i = 0.5 rad and X_i = 0. At t = 6 s every phi_i, r_i and x_i receives a random kick
(normal, SD 0.5 rad). Writes ``fig4_limit_cycle.png``, ``fig4_floquet.png`` and
``fig4_summary.json`` (convergence and recovery times, closed-form error, Floquet multipliers).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_figure, save_json

from oscillators import CpgNetwork, chain
from oscillators.analysis import (
    compare_closed_form,
    cycles_to_converge,
    periodic_orbit,
    phases_from_states,
    plot_cpg_run,
)

N, OMEGA, W, LAG = 5, np.pi / 2, 5.0, 2 * np.pi / 5


def run(out_dir: Path, short: bool = False, seed: int = 4) -> dict:
    """Simulate, analyse, write PNG + JSON; return the summary."""
    out_dir = Path(out_dir)
    rng = np.random.default_rng(seed)
    net = CpgNetwork(chain(N, W, LAG))
    p = net.parameters(omega=OMEGA, amplitude=0.5, offset=0.0)
    sim = net.simulator(dt=0.01)
    t_kick, t_end = 6.0, (9.0 if short else 12.0)
    k_kick = int(round(t_kick / 0.01))
    first = sim.run(net.random_state(rng), p, k_kick, states=True)
    kicked = first.x_end + rng.normal(0, 0.5, 5 * N)
    second = sim.run(kicked, p, int(round((t_end - t_kick) / 0.01)), states=True)
    t = np.concatenate([first.t, t_kick + second.t[1:]])
    states = np.vstack([first.y, second.y[1:]])
    pairs = [(k, k + 1) for k in range(N - 1)]
    f_hz = OMEGA / (2 * np.pi)
    conv0 = cycles_to_converge(
        phases_from_states(first.t, net.split_state(first.y)["phi"]), pairs, [LAG] * 4, f_hz
    )
    conv1 = cycles_to_converge(
        phases_from_states(second.t, net.split_state(second.y)["phi"]), pairs, [LAG] * 4, f_hz
    )
    cf = compare_closed_form(net, p, t, states, window=2.0)
    orbit = periodic_orbit(net, p)
    fig = plot_cpg_run(
        net,
        t,
        states,
        [(t_kick, "random perturbation")],
        "CPG limit cycle: 5-oscillator chain (paper Fig. 4)",
    )
    save_figure(fig, out_dir / "fig4_limit_cycle.png")
    save_figure(orbit.plot(), out_dir / "fig4_floquet.png")
    summary = {
        "figure": "paper Fig. 4",
        "settings": {
            "N": N,
            "omega_rad_s": OMEGA,
            "w": W,
            "bias_rad": LAG,
            "R_rad": 0.5,
            "X_rad": 0.0,
            "a_r": 20.0,
            "a_x": 20.0,
            "dt_s": 0.01,
            "method": "euler",
            "seed": seed,
            "t_perturbation_s": t_kick,
            "t_end_s": t_end,
        },
        "cycles_to_converge_from_random_start": conv0.cycles,
        "cycles_to_recover_after_perturbation": conv1.cycles,
        "closed_form_max_error_rad": cf.max_error,
        "period_s": orbit.period,
        "floquet_multipliers_abs_largest6": np.sort(np.abs(orbit.multipliers))[::-1][:6],
        "floquet_trivial_error": orbit.trivial_error,
    }
    save_json(out_dir / "fig4_summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
