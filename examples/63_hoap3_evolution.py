"""Thesis 4.3 on HOAP-3: evolving the 55-parameter waveform model-free, against the fit.

The GA/ES hybrid of :mod:`cosim.learning.evolution` (thesis 5.3.1) evolves the reduced walking
vector (period, 4 right-leg joints x 13, ankle-roll amplitudes) within the gene ranges of
:func:`cosim.studies.hoap3.gene_space`, on the evaluation engine: every generation is one batch
of :class:`cosim.learning.hoap3_task.Hoap3Task` candidates (serial, local processes or Dask:
``--engine --workers --scheduler``; the robot is built once per worker). Fitness: the forward
distance of the pelvis over the evaluation after the 4 s crescendo; a fall is a ``"fell"``
record with fitness 0. The first generation is seeded only with random candidates above the
threshold 0 (a candidate that falls or walks backwards is replaced by a new random one,
evaluated in the next batch), as SPEC says. The best gait is compared with the 55-parameter
fit of the model-based reference walk (example 62) on the same task: the thesis found the
evolved gait faster (about 0.1 against 0.05 m/s).

Writes ``evolution_history.csv`` / ``evolution.png`` (best and mean fitness per generation,
Fig. 4.15), ``comparison.csv`` (evolved vs fitted vs the thesis: forward speed, distance,
falls), ``robustness.csv`` (both gaits walked from 10 perturbed starts, example 61's
perturbation: falls, speed), ``gait_character.csv`` (what kind of walk each is:
:func:`multibody.gait_character`'s duty factors, steps, sole slip, clearance, turning),
``friction_check.csv`` (both walked again with the sole friction's regularisation velocity
lowered from the model's 3e-2 m/s to 1e-2 and 3e-3 m/s),
``evolution.json`` (the summary, the best genome by gene name), ``best.gif`` (a rendered
clip of the best gait) and ``evolution_checkpoint.json`` (written after every record; run
again with the same ``--out`` to resume, on any engine: the result is the uninterrupted run's;
a finished run only redoes the comparison, the checks and the clip).

Run: python examples/63_hoap3_evolution.py [--short] [--out DIR] [--engine dask --workers 2]
short: population 6, 2 generations, 8 s evaluations (4 s crescendo + 4 s), ~1-2 min here.
full (SPEC): population 200, 23 generations, 14 s evaluations (4 s crescendo + 10 s): 4600
evaluations plus the seeding's replacements (about half of the random candidates fall or walk
backwards). Run 2026-12-17 on two Dask workers: 5,153 evaluations (641 seeding tries), 2 h
18 min wall, ~4 CPU h; the checks after it 3.5 min (docs/notes/hoap3-evolution.md).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from _common import cli, save_csv, save_evolution_history, save_json

from cosim.learning.evaluation import SerialEngine, candidates_of
from cosim.learning.evolution import EvolutionSettings, evolve
from cosim.learning.hoap3_task import Hoap3Spec, Hoap3Task
from cosim.studies.hoap3 import fit_reference, waveform_trajectory
from multibody import (
    Recording,
    RenderSettings,
    WalkPlan,
    build_humanoid,
    gait_character,
    load_humanoid,
    perturbed_runs,
    plan_walk,
)

THESIS_EVOLVED_M_S, THESIS_MODEL_M_S = 0.1, 0.05  # thesis Sec. 4.3
#: Friction regularisation velocities (m/s) of the friction check, below the model's 3e-2.
FRICTION_CHECK = (1.0e-2, 3.0e-3)


def settings_for(short: bool) -> EvolutionSettings:
    """The evolution's settings: SPEC's HOAP-3 run, or the CI short mode."""
    if short:
        return EvolutionSettings(population=6, elites=1, generations=2, seed_threshold=0.0,
                                 max_seed_tries=60, seed=0)  # fmt: skip
    return EvolutionSettings(population=200, elites=4, generations=23, seed_threshold=0.0,
                             max_seed_tries=4000, seed=0)  # fmt: skip


def walk_checks(out: Path, spec: Hoap3Spec, gaits: dict, n_runs: int) -> dict:
    """What kind of walk each gait is, how robust, and how much it owes to the friction model.

    Writes ``gait_character.csv``, ``robustness.csv`` (``n_runs`` perturbed starts each) and
    ``friction_check.csv`` (the same walk with the sole friction's regularisation velocity
    at the model's value and at :data:`FRICTION_CHECK`: a gait that needs the regularised
    friction's creep loses ground or falls as it shrinks).
    """
    model = load_humanoid("hoap3")
    window = (spec.ramp, spec.duration)
    trajectories = {k: waveform_trajectory(g, ramp=spec.ramp) for k, g in gaits.items()}
    sim = build_humanoid(model, spec.sim_settings())
    robustness, table, character = {}, [], {}
    for label, q_of_t in trajectories.items():
        character[label] = gait_character(sim, q_of_t, spec.duration, window).as_dict()
        runs = perturbed_runs(sim, q_of_t, spec.duration, window, n_runs)
        table += [(label, i, r.fell, r.fall_time, r.distance, r.speed) for i, r in enumerate(runs)]
        ok = [r.speed for r in runs if not r.fell]
        robustness[label] = {
            "runs": n_runs,
            "success_rate": len(ok) / n_runs,
            "mean_speed_m_s": float(np.mean(ok)) if ok else 0.0,
            "speed_sd_m_s": float(np.std(ok)) if ok else 0.0,
        }
    save_csv(out / "robustness.csv",
             ["gait", "run", "fell", "fall_time_s", "forward_m", "speed_m_s"], table)  # fmt: skip
    labels = list(gaits)
    save_csv(out / "gait_character.csv", ["figure", *labels],
             [(k, *(character[g][k] for g in labels)) for k in character[labels[0]]])  # fmt: skip
    friction = []
    model_reg = model.contact.get("friction_regularization")
    for reg in (model_reg, *FRICTION_CHECK):
        if reg == model_reg:
            found = character
        else:
            soft = replace(model, contact={**model.contact, "friction_regularization": reg})
            sim_r = build_humanoid(soft, spec.sim_settings())
            found = {k: gait_character(sim_r, q, spec.duration, window).as_dict()
                     for k, q in trajectories.items()}  # fmt: skip
        for label in labels:
            c = found[label]
            friction.append({"gait": label, "friction_regularization_m_s": reg, "fell": c["fell"],
                             "forward_m": c["forward_m"],
                             "slip_ratio": (c["r_slip_ratio"] + c["l_slip_ratio"]) / 2,
                             "steps": c["r_steps"] + c["l_steps"]})  # fmt: skip
    save_csv(out / "friction_check.csv", list(friction[0]), [list(r.values()) for r in friction])
    return {"perturbed_starts": robustness, "gait_character": character,
            "friction_check": friction}  # fmt: skip


def run(out_dir: str | Path, short: bool = False, engine=None) -> dict:
    """Evolve (or resume) on ``engine`` (default serial); write the files into ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    task = Hoap3Task.build(Hoap3Spec(walk=4.0 if short else 10.0))
    settings = settings_for(short)
    engine = engine or SerialEngine()
    res = evolve(task, task.space(), settings, checkpoint=out / "evolution_checkpoint.json",
                 engine=engine)  # fmt: skip
    history = save_evolution_history(out, "evolution", res.history, "forward distance (m)",
                                     "HOAP-3, 55 genes (Fig. 4.15 analogue)")  # fmt: skip
    # the evolved and the fitted model-based gait on the same task
    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8))
    fitted = fit_reference(gait, n_starts=3 if short else 16)
    best_rec, fit_rec = SerialEngine().evaluate(
        task, candidates_of([res.best_genome, fitted.vector], run_seed=settings.seed)
    )
    rows = [
        ("evolved (best)", best_rec.metrics.get("speed_m_s", 0.0),
         best_rec.metrics.get("forward_m", 0.0), best_rec.failure or "", THESIS_EVOLVED_M_S),
        ("fitted model-based", fit_rec.metrics.get("speed_m_s", 0.0),
         fit_rec.metrics.get("forward_m", 0.0), fit_rec.failure or "", THESIS_MODEL_M_S),
    ]  # fmt: skip
    save_csv(out / "comparison.csv",
             ["gait", "forward_speed_m_s", "forward_m", "failure", "thesis_m_s"], rows)  # fmt: skip
    checks = walk_checks(out, task.spec, {"evolved": res.best_genome, "fitted": fitted.vector},
                         n_runs=2 if short else 10)  # fmt: skip
    # a rendered clip of the best gait
    sim = build_humanoid(load_humanoid("hoap3"), task.spec.sim_settings())
    sim.reset()
    rec = Recording(sim)
    q_of_t = waveform_trajectory(res.best_genome, ramp=task.spec.ramp)
    for k in range(int(round((3.0 if short else task.spec.duration) / 0.01))):
        sim.set_targets(q_of_t(k * 0.01))
        if sim.advance(0.01):
            break
        if k % 5 == 0:
            rec.capture(sim)
    rec.save(out / "best.gif", RenderSettings(fps=20, view_radius=0.35, width=480, height=360))
    summary = {
        "settings": {k: getattr(settings, k) for k in settings.__dataclass_fields__},
        "engine": engine.name,
        "evaluation_s": task.spec.duration,
        "evaluations": res.evaluations,
        "best_fitness_m": res.best_fitness,
        "best_forward_speed_m_s": best_rec.metrics.get("speed_m_s", 0.0),
        "best_failure": best_rec.failure,
        "best_period_s": float(res.best_genome[0]),
        "best_genome": dict(zip(task.names, map(float, res.best_genome), strict=True)),
        "fitted_model_based_speed_m_s": fit_rec.metrics.get("speed_m_s", 0.0),
        "fitted_model_based_failure": fit_rec.failure,
        **checks,
        "thesis_m_s": {"evolved": THESIS_EVOLVED_M_S, "model_based": THESIS_MODEL_M_S},
        "history": history,
    }
    save_json(out / "evolution.json", summary)
    return {k: v for k, v in summary.items() if k not in ("best_genome", "history")}


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0], engine=True)
