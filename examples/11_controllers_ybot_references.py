"""Reference trajectories of every controller for one Y-bot parameter set.

Sinusoidal (13 parameters), ffc (17) and tfc (25) Fourier, the CPG on a 4-module chain,
the feature waveform (dual halves off, 33) and the two closed-loop controllers (neural
oscillator, inverse sinusoid) running against a first-order servo lag standing in for the
body. Writes ``references.png``,
``references.csv`` and ``summary.json`` (per controller: parameter count, range per module,
number of set-point changes).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_figure, save_json

from oscillators import chain
from oscillators.controllers import (
    CpgController,
    Features,
    FeatureWaveformController,
    FourierController,
    InverseSinusoidalController,
    NeuralOscillatorController,
    ServoLag,
    ServoLimits,
    SinusoidalController,
)

YBOT = ("head_l", "head_r", "spine", "tail")


def gaits() -> dict:
    """A hand-picked Y-bot parameter set per controller (``{name: (controller, params)}``)."""
    sin = SinusoidalController(YBOT)
    p_sin = sin.parameters(
        {
            "f": 1.0,
            "A[head_l]": 0.6,
            "A[head_r]": 0.6,
            "A[spine]": 0.3,
            "A[tail]": 0.8,
            "phi[head_r]": math.pi,
            "phi[spine]": math.pi / 2,
            "phi[tail]": 3 * math.pi / 2,
            "O[tail]": 0.2,
        }  # fmt: skip
    )
    ffc = FourierController(YBOT, 1)
    p_ffc = ffc.parameters(
        {
            "w": 2 * math.pi,
            "a1[head_r]": 0.5,
            "b1[head_r]": -0.5,
            "a0[tail]": 0.3,
            "A[spine]": 0.4,
        }  # fmt: skip
    )
    tfc = FourierController(YBOT, 2)
    p_tfc = tfc.parameters(
        {
            "w": 2 * math.pi,
            "a2[head_l]": 0.6,
            "b2[spine]": 0.5,
            "a1[tail]": 0.4,
            "a2[tail]": -0.3,
        }  # fmt: skip
    )
    cpg = CpgController(chain(4, bias=math.pi / 2, names=YBOT))
    p_cpg = cpg.parameters({f"omega[{m}]": 2 * math.pi for m in YBOT})
    neural = NeuralOscillatorController(YBOT)
    p_neural = neural.parameters(w_in=2.0, b_h=0.1, w_out=-3.0, b_o=0.0, w_th=0.5)
    inv = InverseSinusoidalController(YBOT)
    p_inv = inv.parameters(A=0.7, O=0.0, f=1.0, delta=0.35)
    # feature waveform without dual halves (1 + 4 x 8 = 33 parameters): a travelling
    # triangle/sawtooth wave, heads in anti-phase, a squarer spine, a narrow tail pulse
    wave = FeatureWaveformController(YBOT, Features(dual=False))
    p_wave = wave.parameters(
        {
            "T": 1.0,
            "A_up[head_l]": 0.6,
            "A_up[head_r]": 0.6,
            "C[head_r]": 0.5,
            "A_up[spine]": 0.3,
            "q_up[spine]": 0.4,
            "C[spine]": 0.25,
            "A_up[tail]": 0.8,
            "E_up[tail]": 0.6,
            "alpha_up[tail]": 0.6,
            "C[tail]": 0.75,
        }  # fmt: skip
    )
    return {
        "sinusoidal": (sin, p_sin),
        "ffc": (ffc, p_ffc),
        "tfc": (tfc, p_tfc),
        "cpg": (cpg, p_cpg),
        "neural": (neural, p_neural),
        "invsin": (inv, p_inv),
        "waveform": (wave, p_wave),
    }


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Simulate each controller for 4 s (1 s when short) at 10 ms; plot and summarise."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n_steps = 100 if short else 400
    plant = ServoLag(0.06)
    limits = ServoLimits(max_rate=6.0)
    summary, columns = {}, {}
    g = gaits()
    fig, axes = plt.subplots(len(g), 1, figsize=(7, 1.8 * len(g)), sharex=True)
    for ax, (name, (c, p)) in zip(axes, g.items(), strict=True):
        res = c.simulate(p, n_steps, limits=limits, plant=plant)
        u = res.setpoints[0]
        for k, mod in enumerate(c.modules):
            ax.plot(res.t, u[:, k], label=mod)
            columns[f"{name}:{mod}"] = u[:, k]
        ax.set_title(f"{name} ({c.n_params} parameters)", fontsize=9)
        ax.set_ylabel("rad")
        summary[name] = {
            "n_params": c.n_params,
            "closed_loop": c.closed_loop,
            "min_rad": u.min(axis=0).round(4).tolist(),
            "max_rad": u.max(axis=0).round(4).tolist(),
            "setpoint_changes": int(np.count_nonzero(np.diff(u[:, 0]))),
        }
    axes[0].legend(fontsize=7, ncol=4, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, out / "references.png")
    t = np.arange(n_steps) * 0.01
    rows = ([f"{t[k]:.2f}", *(f"{c[k]:.6g}" for c in columns.values())] for k in range(n_steps))
    save_csv(out / "references.csv", ["t_s", *columns], rows)
    save_json(out / "summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
