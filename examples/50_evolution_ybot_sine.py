"""Thesis 5.3.1: evolving the Y-bot's sinusoidal gait (13 parameters) in simulation.

GA/ES hybrid of :mod:`cosim.learning.evolution` (elites, mutated elite copies, roulette-wheel
parents, intermediate recombination with alpha = 1, mutation rate 1/13); fitness = distance
from start to end of a 10 s crawl through the co-simulation master
(:class:`cosim.learning.GaitEvaluator`; 0 if the robot flips or the simulation diverges), with
contact spheres on every block corner, since evolved gaits tip modules onto their sides. The thesis
used a population of 50; this example runs 20 x 10 generations (about 12 min here) and
checkpoints after every evaluation: run it again with the same ``--out`` to resume.

Writes evolution_history.csv (best and mean per generation), evolution.png, evolution.json
(best genome by gene name, its speed against the thesis's 6.23 cm/s for the hand-tuned
sinusoidal Y-bot, Table 3.11) and evolution_checkpoint.json into the output folder.

Run: python examples/50_evolution_ybot_sine.py [--short] [--out DIR]
"""

from __future__ import annotations

from pathlib import Path

from _common import cli, save_evolution_history, save_json

from cosim.learning import EvolutionSettings, GaitEvaluator, evolve, sine_gait_space
from multibody import ContactSettings, SimSettings

THESIS_YBOT_SINE_CM_S = 6.23  # thesis Table 3.11


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Evolve (or resume), write CSV/PNG/JSON into ``out_dir``; return the JSON summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    duration = 2.0 if short else 10.0
    settings = (
        EvolutionSettings(population=4, elites=1, generations=2, seed=0)
        if short
        else EvolutionSettings(population=20, elites=2, generations=10, seed=0)
    )
    # every corner: evolved gaits tip modules onto their sides (with bottom corners a body fell
    # through the ground at 8.18 s of one evaluation); tight divergence limits (a crawling
    # module stays below 1 m/s)
    settings_sim = SimSettings(
        contact=ContactSettings(corners="all"), max_speed=2.0, max_angular_speed=60.0
    )
    # the gait through the co-simulation master; a flip or a divergence gives fitness 0
    fitness = GaitEvaluator("ybot", duration, settings_sim)
    space = sine_gait_space(fitness.joint_names)
    res = evolve(
        fitness, space, settings, checkpoint=out / "evolution_checkpoint.json", progress=not short
    )
    fitness.close()
    history = save_evolution_history(
        out,
        "evolution",
        res.history,
        "speed (cm/s)",
        "Y-bot sinusoidal gait, evolved",
        scale=100 / duration,
        reference=(THESIS_YBOT_SINE_CM_S, "thesis, hand-tuned sine"),
    )
    summary = {
        "short": short,
        "settings": settings.__dict__,
        "evaluation_s": duration,
        "evaluations": res.evaluations,
        "diverged_this_run": fitness.diverged,
        "best_distance_m": res.best_fitness,
        "best_speed_cm_s": 100 * res.best_fitness / duration,
        "thesis_hand_tuned_sine_cm_s": THESIS_YBOT_SINE_CM_S,
        "best_genome": dict(zip(space.names, res.best_genome.tolist(), strict=True)),
        "history": history,
    }
    save_json(out / "evolution.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
