"""``python -m cosim.learning.evaluation evolve``: evolve a compiled controller on a robot.

The GA/ES hybrid (:func:`cosim.learning.evolution.evolve`) over the parameter vector of a compiled
controller (:class:`GaitTask`), every generation evaluated as a batch on the chosen engine
(``--engine serial|process|dask --workers N --scheduler ADDR --eval-timeout S``). With
``--checkpoint`` the run resumes from the file (on any engine); ``--out`` receives a JSON
summary (best parameters by name, distance and speed, history, engine, wall time).

Example: ``python -m cosim.learning.evaluation evolve --engine dask --workers 2
--population 20 --generations 10 --checkpoint evo.json --out evo_summary.json``
"""

from __future__ import annotations

import argparse
import logging
import sys
import time

import loco_io

from .cli import add_engine_arguments, engine_from_args
from .gait import GaitSpec, GaitTask, controller_kinds


def _parser() -> argparse.ArgumentParser:
    p = loco_io.ArgumentParser(
        prog="python -m cosim.learning.evaluation",
        description="Evaluation engine drivers (see docs/evaluation.md).",
    )
    sub = p.add_subparsers(dest="command", required=True)
    e = sub.add_parser("evolve", help="evolve a compiled controller's parameters on a robot")
    e.add_argument("--morphology", default="ybot", help="built-in name or file (default ybot)")
    e.add_argument("--controller", default="sinusoidal", choices=controller_kinds())
    e.add_argument("--duration", type=float, default=10.0, help="s per evaluation (10)")
    e.add_argument("--cof", type=float, default=0.8, help="friction coefficient (0.8)")
    e.add_argument("--population", type=int, default=50, help="candidates per generation (50)")
    e.add_argument("--elites", type=int, default=2, help="elites carried over (2)")
    e.add_argument("--generations", type=int, default=20, help="generations (20)")
    e.add_argument("--seed", type=int, default=0, help="run seed (0)")
    e.add_argument("--checkpoint", default=None, help="JSON checkpoint, resumed when it exists")
    e.add_argument("--out", default=None, help="write the JSON summary here")
    e.add_argument("--progress", action="store_true", help="progress bars")
    e.add_argument("-v", "--verbose", action="store_true", help="log every new best and failure")
    add_engine_arguments(e)
    return p


def _evolve(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    from multibody import MultibodyError

    from ...errors import CosimError
    from ...result import dump_json
    from ..evolution import EvolutionSettings, GeneSpace, evolve
    from .records import EvaluationError

    try:
        spec = GaitSpec(args.morphology, args.controller, args.duration, args.cof)
        settings = EvolutionSettings(
            population=args.population,
            elites=args.elites,
            generations=args.generations,
            seed=args.seed,
        )
        task = GaitTask.build(spec)
    except (EvaluationError, CosimError, MultibodyError, OSError) as exc:
        parser.error(str(exc).splitlines()[0])
    engine = engine_from_args(parser, args, progress=False)
    space = GeneSpace(task.names, task.lower, task.upper)
    if args.verbose:
        logging.basicConfig(level=logging.WARNING, format="%(message)s")
        logging.getLogger("cosim.learning.evaluation").setLevel(logging.INFO)
    t0 = time.perf_counter()
    try:
        with engine:
            res = evolve(
                task, space, settings, args.checkpoint, progress=args.progress, engine=engine
            )
    except CosimError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    wall = time.perf_counter() - t0
    for h in res.history:
        print(
            f"generation {h['generation']}: best {h['best_fitness']:.4f} m, "
            f"mean {h['mean_fitness']:.4f} m"
        )
    print(
        f"best {res.best_fitness:.4f} m in {spec.duration:g} s "
        f"({100 * res.best_fitness / spec.duration:.2f} cm/s); {res.evaluations} evaluations, "
        f"{wall:.1f} s on {engine.describe()}"
    )
    if args.out:
        dump_json(
            args.out,
            {
                "spec": {k: getattr(spec, k) for k in ("morphology", "controller", "duration")}
                | {"cof": spec.cof},
                "settings": settings.__dict__,
                "engine": engine.describe(),
                "wall_time_s": wall,
                "evaluations": res.evaluations,
                "best_distance_m": res.best_fitness,
                "best_speed_cm_s": 100 * res.best_fitness / spec.duration,
                "best_params": dict(zip(task.names, res.best_genome.tolist(), strict=True)),
                "failures": sum(1 for e in res.log if e.get("failure")),
                "history": res.history,
            },
        )
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    return _evolve(parser, args)


if __name__ == "__main__":
    sys.exit(main())
