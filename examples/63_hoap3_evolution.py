"""Thesis 4.3 on HOAP-3: evolving the 55-parameter waveform model-free, against the fit.

The GA/ES hybrid of :mod:`cosim.learning.evolution` (thesis 5.3.1) evolves the reduced walking
vector (period, 4 right-leg joints x 13, ankle-roll amplitudes) within the gene ranges of
:func:`cosim.studies.hoap3.gene_space`. Fitness: the horizontal distance from start to end of the
evaluation after the 4 s crescendo; a fall scores 0; the first generation is seeded only with
random candidates above the threshold 0 (those that stay up). It is compared with the
55-parameter fit of the model-based reference walk (example 62): the thesis found the
evolved gait faster (about 0.1 against 0.05 m/s). Writes ``evolution_history.csv`` /
``evolution.png`` (best and mean fitness per generation, Fig. 4.15), ``evolution.json``
(best genome by gene name, its forward speed, the fit's), ``best.gif`` (a rendered clip of
the best gait) and ``evolution_checkpoint.json`` (resume by running again with the same
``--out``).

Evaluations run one after the other through ``cosim.evolve``; the evaluation engine
(``cosim.learning.evaluation``, batch evaluation on Dask) was not on main when this was
written: :func:`fitness` is the one function to hand it (a genome in, a float out, it builds
its own robot in the worker).

Run: python examples/63_hoap3_evolution.py [--short] [--out DIR]
short: population 6, 2 generations, 8 s evaluations, ~2 min here.
full (SPEC): population 200, 23 generations, 14 s evaluations (4 s crescendo + 10 s): about
4600 evaluations at ~2.5 s CPU each, ~3 h on one core (not run for the docs).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_evolution_history, save_json

from cosim.learning.evolution import EvolutionSettings, evolve
from cosim.studies.hoap3 import RAMP_S, evaluate_genome, fit_reference, gene_space, run_waveform
from multibody import Recording, RenderSettings, WalkPlan, load_humanoid, plan_walk

THESIS_EVOLVED_M_S, THESIS_MODEL_M_S = 0.1, 0.05  # thesis Sec. 4.3


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Evolve (or resume), write CSV/PNG/JSON/GIF into ``out_dir``; the JSON summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    duration = RAMP_S + (4.0 if short else 10.0)
    settings = (
        EvolutionSettings(population=6, elites=1, generations=2, seed_threshold=0.0,
                          max_seed_tries=60, seed=0)
        if short
        else EvolutionSettings(population=200, elites=4, generations=23, seed_threshold=0.0,
                               max_seed_tries=4000, seed=0)
    )  # fmt: skip
    space = gene_space()

    def fitness(genome: np.ndarray) -> float:
        return evaluate_genome(genome, duration)

    res = evolve(fitness, space, settings, checkpoint=out / "evolution_checkpoint.json")
    history = save_evolution_history(out, "evolution", res.history, "distance (m)",
                                     "HOAP-3, 55 genes (Fig. 4.15 analogue)")  # fmt: skip
    best = run_waveform(res.best_genome, duration, record=True)
    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8))
    fitted = fit_reference(gait, n_starts=3 if short else 16)
    model_based = run_waveform(fitted.vector, duration)
    # a rendered clip of the best gait
    from cosim.studies.hoap3 import _sim, waveform_trajectory

    sim = _sim()
    sim.reset()
    rec = Recording(sim)
    q_of_t = waveform_trajectory(res.best_genome)
    for k in range(int(round((3.0 if short else duration) / 0.01))):
        sim.set_targets(q_of_t(k * 0.01))
        if sim.advance(0.01):
            break
        if k % 5 == 0:
            rec.capture(sim)
    rec.save(out / "best.gif", RenderSettings(fps=20, view_radius=0.35, width=480, height=360))
    summary = {
        "settings": {k: getattr(settings, k) for k in settings.__dataclass_fields__},
        "evaluation_s": duration,
        "evaluations": res.evaluations,
        "best_fitness_m": res.best_fitness,
        "best_forward_speed_m_s": best.speed,
        "best_fell": best.fell,
        "best_period_s": float(res.best_genome[0]),
        "best_genome": dict(zip(space.names, map(float, res.best_genome), strict=True)),
        "fitted_model_based_speed_m_s": model_based.speed,
        "fitted_model_based_fell": model_based.fell,
        "thesis_m_s": {"evolved": THESIS_EVOLVED_M_S, "model_based": THESIS_MODEL_M_S},
        "history": history,
    }
    save_json(out / "evolution.json", summary)
    return {k: v for k, v in summary.items() if k not in ("best_genome", "history")}


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
