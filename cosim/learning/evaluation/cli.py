"""The engine flags every driver's command line shares: ``--engine --workers --scheduler``.

``add_engine_arguments(parser)`` adds them, ``engine_from_args(parser, args)`` checks them
(bad values end the program with exit status 2 and a one-line message, before any work) and
returns the engine.
"""

from __future__ import annotations

import argparse

from .engines import ENGINES, Engine, make_engine
from .records import EvaluationError

__all__ = ["add_engine_arguments", "engine_from_args"]


def add_engine_arguments(parser: argparse.ArgumentParser, default: str = "serial") -> None:
    """Add ``--engine``, ``--workers``, ``--scheduler`` and ``--eval-timeout`` to ``parser``."""
    g = parser.add_argument_group("evaluation engine")
    g.add_argument(
        "--engine",
        choices=ENGINES,
        default=default,
        help=f"where candidates are evaluated (default {default})",
    )
    g.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="local worker processes (process: default CPUs; dask LocalCluster: default 2)",
    )
    g.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help="dask: a running scheduler, tcp://host:port or a scheduler file",
    )
    g.add_argument(
        "--eval-timeout",
        type=float,
        default=None,
        metavar="S",
        help="stop an evaluation after S seconds (a timeout failure, fitness 0)",
    )


def engine_from_args(
    parser: argparse.ArgumentParser, args: argparse.Namespace, progress: bool = False
) -> Engine:
    """The engine the parsed flags ask for; ``parser.error`` (exit 2) on a bad combination."""
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers must be >= 1, got {args.workers}")
    try:
        if args.scheduler is not None and "://" in args.scheduler:
            from .engines import check_scheduler_address

            check_scheduler_address(args.scheduler, "--scheduler")
        return make_engine(
            args.engine, args.workers, args.scheduler, args.eval_timeout, progress=progress
        )
    except EvaluationError as exc:
        parser.error(str(exc))
    raise AssertionError("unreachable")  # pragma: no cover
