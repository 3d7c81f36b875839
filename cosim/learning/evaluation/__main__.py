"""``python -m cosim.learning.evaluation evolve``: evolve a compiled controller on a robot.

The GA/ES hybrid (:func:`cosim.learning.evolution.evolve`) over the parameter vector of a compiled
controller (:class:`GaitTask`), every generation evaluated as a batch on the chosen engine
(``--engine serial|process|dask --workers N --scheduler ADDR --eval-timeout S``). With
``--checkpoint`` the run resumes from the file (on any engine); ``--out`` receives a JSON
summary (best parameters by name, distance and speed, history, engine, wall time).
``--controller cpg --space paper_tripod --morphology yamor_tripod`` searches the paper's
6-parameter tripod space (any :data:`~cosim.learning.evaluation.spaces.SPACES` name; a
space that does not fit the controller or morphology is a one-line error, exit 2).

Example: ``python -m cosim.learning.evaluation evolve --engine dask --workers 2
--population 20 --generations 10 --checkpoint evo.json --out evo_summary.json``
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
import time

import loco_io

from .cli import add_engine_arguments, engine_from_args
from .gait import GaitSpec, GaitTask, controller_kinds
from .spaces import space_names


def _parser() -> argparse.ArgumentParser:
    p = loco_io.ArgumentParser(
        prog="python -m cosim.learning.evaluation",
        description="Evaluation engine drivers (see docs/evaluation.md).",
    )
    sub = p.add_subparsers(dest="command", required=True)
    e = sub.add_parser("evolve", help="evolve a compiled controller's parameters on a robot")
    e.add_argument("--morphology", default="ybot", help="built-in name or file (default ybot)")
    e.add_argument("--controller", default="sinusoidal", choices=controller_kinds())
    e.add_argument(
        "--space", default="full",
        help=f"search space ({', '.join(space_names())}; default full: every parameter)",
    )
    h = e.add_mutually_exclusive_group()
    h.add_argument(
        "--homogeneous", dest="homogeneous", action="store_const", const=True, default=None,
        help="one module parameter set for every module",
    )
    h.add_argument(
        "--heterogeneous", dest="homogeneous", action="store_const", const=False,
        help="one parameter set per module (default: the controller's own default)",
    )
    e.add_argument(
        "--start-spread", type=loco_io.number_argument(0.0, math.pi), default=0.0, metavar="RAD",
        help="start joint angles drawn uniformly in +-RAD per candidate (default 0)",
    )
    e.add_argument(
        "--duration", type=loco_io.duration_argument(), default=10.0,
        help="simulated time per evaluation, e.g. 10s (default 10s)",
    )
    e.add_argument(
        "--cof", type=loco_io.number_argument(0.0), default=0.8, help="friction coefficient (0.8)"
    )
    e.add_argument(
        "--population", type=loco_io.integer_argument(2), default=50,
        help="candidates per generation (50)",
    )
    e.add_argument(
        "--elites", type=loco_io.integer_argument(0), default=2, help="elites carried over (2)"
    )
    e.add_argument(
        "--generations", type=loco_io.integer_argument(1), default=20, help="generations (20)"
    )
    e.add_argument("--seed", type=loco_io.integer_argument(0), default=0, help="run seed (0)")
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
        spec = GaitSpec(
            args.morphology,
            args.controller,
            args.duration,
            args.cof,
            homogeneous=args.homogeneous,
            start_spread=args.start_spread,
            space=args.space,
        )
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
                "spec": {
                    k: getattr(spec, k)
                    for k in (
                        "morphology", "controller", "space", "duration", "cof", "homogeneous",
                        "start_spread",
                    )
                },
                "settings": settings.__dict__,
                "engine": engine.describe(),
                "wall_time_s": wall,
                "evaluations": res.evaluations,
                "best_distance_m": res.best_fitness,
                "best_speed_cm_s": 100 * res.best_fitness / spec.duration,
                "best_params": dict(zip(task.names, res.best_genome.tolist(), strict=True)),
                "best_full_params": dict(
                    zip(task.full_names, task.full_vector(res.best_genome).tolist(), strict=True)
                ),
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
