"""Paper 5.6, Fig. 21: the quadruped's speed against the oscillators' frequency, two gaits.

Two good quadruped gaits (search space ``paper_quadruped``: R_i, R_o, X_o, varphi_io,
varphi_35) are run at frequencies nu = omega / 2 pi from 0.1 to 0.5 Hz (the paper's axis,
printed there as rad/s), six trials each: every trial is one candidate of the evaluation
engine, started from rest at seeded random CPG phases (the candidate's identity: gait,
frequency, trial), the parameters applied at t = 0, 7 s settling and an 8 s window (at 0.1 Hz
that is 0.8 of a cycle, as the paper's fixed window). Plotted: mean +- SD per frequency and a
least-squares line per gait (slope and R^2 printed). The paper: both gaits about 3.5 cm/s at
nu = 0.3, speed almost linear in nu over [0.1, 0.5].

Gaits: ``--gaits FILE`` takes the two best final gaits (largest v_final) of example 56's
``online_quadruped_summary.json`` (the paper's procedure). Without it, the documented
defaults below (R): the two fastest of a 16-point random scan of the space (uniform, numpy
seed 2026; 15 s from rest, seeded phases; 1.47 and 0.91 cm/s at omega = 0.6 pi), since the
full quadruped search is not run here.

Full mode: 2 gaits x 9 frequencies (0.10, 0.15, ..., 0.50) x 6 trials = 108 evaluations of
15 s; a 15 s quadruped evaluation costs about 1.6 CPU s here (``SimSettings.online()``,
loaded machine), so about 3 CPU min, 2 min on two workers. Finished candidates are kept in
``frequency_records.json``; run again with the same ``--out`` to resume.

Writes speed_vs_frequency.{csv,json,png}.

Run: python examples/57_speed_vs_frequency.py [--short] [--out DIR] [--gaits FILE]
     [--repeats N] [--seed S] [--engine serial|process|dask] [--workers N] [--scheduler ADDR]
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from _common import save_csv, save_figure, save_json
from _online import online_cli

import loco_io
from cosim.errors import EvolutionError
from cosim.learning.online_tasks import (
    PAPER,
    OnlineSpec,
    RestEvaluation,
    evaluate_checkpointed,
    frequency_candidates,
    linear_fit,
)

#: (R) Default gaits A and B (R_i, R_o, X_o, varphi_io, varphi_35; rad), see the docstring.
DEFAULT_GAITS = {
    "A": (0.744, 0.885, 0.680, 5.658, 2.006),
    "B": (0.164, 1.374, 1.253, 3.812, 2.168),
}


def load_gaits(path: str | Path) -> dict[str, tuple[float, ...]]:
    """The two best final gaits of example 56's summary, checked against the space."""
    data = loco_io.read_json(Path(path), "example 56 summary", EvolutionError)
    try:
        rows, finals = data["rows"], data["finals"]
        ranked = sorted(
            (r["v_final_cm_s"], f) for r, f in zip(rows, finals, strict=True)
            if f is not None and math.isfinite(r["v_final_cm_s"])
        )[::-1]
    except (KeyError, TypeError) as exc:
        raise EvolutionError(f"{path}: not an example 56 summary (missing {exc})") from None
    if len(ranked) < 2:
        raise EvolutionError(f"{path}: needs two finished runs, has {len(ranked)}")
    space = OnlineSpec.paper("quadruped").make_space()
    best = zip("AB", ranked[:2], strict=True)
    return {k: tuple(space.check(f, f"{path} gait {k}")) for k, (_, f) in best}


def _gaits_argument(text: str) -> dict:
    try:
        return load_gaits(text)
    except EvolutionError as exc:
        raise ValueError(str(exc)) from None


_gaits_argument.__name__ = "gaits file"


def run(
    out_dir: str | Path,
    short: bool = False,
    engine=None,
    repeats: int | None = None,
    seed: int = 0,
    gaits: dict | str | Path | None = None,
) -> dict:
    """Evaluate both gaits over the frequencies on ``engine``; write files; the summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if gaits is None:
        gaits = DEFAULT_GAITS
    elif not isinstance(gaits, dict):
        gaits = load_gaits(gaits)
    trials = repeats or (2 if short else 6)
    nus = [0.2, 0.4] if short else [round(0.1 + 0.05 * k, 2) for k in range(9)]
    spec = OnlineSpec.paper("quadruped", settle_s=1.0 if short else 7.0,
                            window_s=1.0 if short else 8.0)
    names = list(gaits)
    cands = frequency_candidates([gaits[k] for k in names], nus, trials, seed)
    recs = evaluate_checkpointed(engine, RestEvaluation(spec, frequency=True), cands,
                                 out / "frequency_records.json", desc="speed vs frequency")
    speeds = {(r.generation, r.index, r.trial): 100 * r.fitness for r in recs}
    rows, fits = [], {}
    for g, name in enumerate(names):
        means, sds = [], []
        for i, nu in enumerate(nus):
            v = np.array([speeds[(g, i, t)] for t in range(trials)])
            means.append(float(v.mean()))
            sds.append(float(v.std(ddof=1)) if trials > 1 else 0.0)
            rows.append([name, nu, means[-1], sds[-1], trials, *v.tolist()])
        fits[name] = {**linear_fit(nus, means), "mean_cm_s": means, "sd_cm_s": sds}
        print(f"gait {name}: speed = {fits[name]['slope']:.3f} cm/s per Hz x nu + "
              f"{fits[name]['intercept']:.3f} cm/s, R^2 = {fits[name]['r2']:.3f}")
    save_csv(out / "speed_vs_frequency.csv",
             ["gait", "nu_hz", "mean_cm_s", "sd_cm_s", "trials",
              *[f"trial{t}" for t in range(trials)]], rows)

    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 4.0), sharey=True,
                             layout="constrained")
    for ax, name in zip(np.atleast_1d(axes), names, strict=True):
        f = fits[name]
        ax.errorbar(nus, f["mean_cm_s"], yerr=f["sd_cm_s"], fmt="o", capsize=3,
                    label=f"mean +- SD, {trials} trials")
        xs = np.array([nus[0], nus[-1]])
        ax.plot(xs, f["slope"] * xs + f["intercept"], "-", lw=1,
                label=f"fit: R^2 = {f['r2']:.2f}")
        ax.plot(0.3, PAPER["quadruped"]["frequency"]["speed_at_0.3_cm_s"], "kx", ms=9,
                label="paper: ~3.5 cm/s at 0.3")
        ax.set(xlabel="frequency nu = omega / 2 pi (Hz)", title=f"gait {name}")
        ax.legend(fontsize=7, loc="best")
    np.atleast_1d(axes)[0].set_ylabel("speed (cm/s)")
    save_figure(fig, out / "speed_vs_frequency.png")
    summary = {
        "short": short,
        "gaits": {k: list(v) for k, v in gaits.items()},
        "frequencies_hz": nus,
        "trials": trials,
        "phases_s": {"settle": spec.settle_s, "window": spec.window_s},
        "fits": fits,
        "failures": sum(not r.ok for r in recs),
        "paper": PAPER["quadruped"]["frequency"],
    }
    save_json(out / "speed_vs_frequency.json", summary)
    return summary


def _extra(ap) -> None:
    ap.add_argument("--gaits", type=_gaits_argument, default=None, metavar="FILE",
                    help="example 56's online_quadruped_summary.json (its two best gaits)")


if __name__ == "__main__":
    online_cli(run, __doc__, extra=_extra, powell=False)
