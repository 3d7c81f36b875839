"""Thesis 5.3.1: evolving the Y-bot's sinusoidal gait (13 parameters) in simulation.

GA/ES hybrid of :mod:`cosim.learning.evolution` (elites, mutated elite copies, roulette-wheel
parents, intermediate recombination with alpha = 1, mutation rate 1/13); fitness = distance
from start to end of a 10 s crawl of the compiled sinusoidal controller (thesis eq. 3.1,
:class:`oscillators.controllers.SinusoidalController`, generated C) on the Exudyn Y-bot
(:class:`cosim.learning.evaluation.GaitTask`; 0 if the robot ends flipped or the simulation
diverges), with contact spheres on every block corner, since evolved gaits tip modules onto
their sides. Each generation is one batch on the evaluation engine: ``--engine serial``
(default), ``process`` or ``dask`` (``--workers N``, ``--scheduler tcp://host:port`` for a
running cluster); the run is the same on every engine. The thesis used a population of 50;
this example runs 20 x 10 generations (about 25 min serially on one core here, about half
that on a 2-worker engine) and checkpoints after every evaluation: run it again with the
same ``--out`` to resume, on any engine.

Writes evolution_history.csv (best and mean per generation), evolution.png, evolution.json
(best genome by gene name, its speed against the thesis's 6.23 cm/s for the hand-tuned
sinusoidal Y-bot, Table 3.11) and evolution_checkpoint.json into the output folder.

Run: python examples/50_evolution_ybot_sine.py [--short] [--out DIR] [--engine dask --workers 2]
"""

from __future__ import annotations

from pathlib import Path

from _common import cli, save_evolution_history, save_json

from cosim.learning import EvolutionSettings, evolve
from cosim.learning.evaluation import GaitSpec, GaitTask, SerialEngine
from cosim.learning.evolution import GeneSpace

THESIS_YBOT_SINE_CM_S = 6.23  # thesis Table 3.11


def run(out_dir: str | Path, short: bool = False, engine=None) -> dict:
    """Evolve (or resume) on ``engine`` (default serial); write CSV/PNG/JSON into ``out_dir``.

    Returns the JSON summary.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    duration = 2.0 if short else 10.0
    settings = (
        EvolutionSettings(population=4, elites=1, generations=2, seed=0)
        if short
        else EvolutionSettings(population=20, elites=2, generations=10, seed=0)
    )
    # every corner: evolved gaits tip modules onto their sides; tight divergence limits
    # (a crawling module stays below 1 m/s): the GaitSpec defaults
    task = GaitTask.build(GaitSpec(morphology="ybot", controller="sinusoidal", duration=duration))
    space = GeneSpace(task.names, task.lower, task.upper)
    own = engine is None
    engine = SerialEngine() if own else engine
    try:
        res = evolve(
            task,
            space,
            settings,
            checkpoint=out / "evolution_checkpoint.json",
            progress=not short,
            engine=engine,
        )
    finally:
        if own:
            engine.close()
    history = save_evolution_history(
        out,
        "evolution",
        res.history,
        "speed (cm/s)",
        "Y-bot sinusoidal gait, evolved (compiled controller)",
        scale=100 / duration,
        reference=(THESIS_YBOT_SINE_CM_S, "thesis, hand-tuned sine"),
    )
    failures: dict[str, int] = {}
    for e in res.log:
        kind = (e.get("failure") or "").split(":", 1)[0]
        if kind:
            failures[kind] = failures.get(kind, 0) + 1
    summary = {
        "short": short,
        "settings": settings.__dict__,
        "engine": engine.describe(),
        "evaluation_s": duration,
        "evaluations": res.evaluations,
        "failures_this_run": failures,
        "best_distance_m": res.best_fitness,
        "best_speed_cm_s": 100 * res.best_fitness / duration,
        "thesis_hand_tuned_sine_cm_s": THESIS_YBOT_SINE_CM_S,
        "best_genome": dict(zip(space.names, res.best_genome.tolist(), strict=True)),
        "history": history,
    }
    save_json(out / "evolution.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0], engine=True)
