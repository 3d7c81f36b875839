"""Command line: ``python -m cosim.learning.qlearning {learn,reproduce,counts}``.

Bad arguments give a one-line error and exit status 2 before any work starts.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import replace
from pathlib import Path

from cosim.learning.qlearning.errors import QLearningError

__all__ = ["main", "reproduce_cli"]


def _positive_number(text: str, what: str = "a number") -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be finite and > 0, got {text!r}")
    return v


def _positive(text: str) -> float:
    """A duration, s (finite, > 0)."""
    return _positive_number(text, "a number of seconds")


def _reward_args(ap: argparse.ArgumentParser) -> None:
    """``--velocity-scale`` and ``--q0`` (both commands that learn)."""
    ap.add_argument("--velocity-scale", type=_positive_number, default=None, metavar="S",
                    help="reward exp(S * v_f), v_f in m/s (default 1: the thesis's reward in "
                         "m/s; 100 rewards cm/s); the output folder must match the scale")
    ap.add_argument("--q0", type=_positive_number, default=None, metavar="Q",
                    help="initial Q value (default 20, optimistic; 10 = 1/(1-gamma) is the "
                         "value of standing still); the output folder must match")


def _reproduce_args(ap: argparse.ArgumentParser) -> None:
    from cosim.learning.evaluation import add_engine_arguments

    ap.add_argument("--out", type=Path, required=False)
    ap.add_argument("--short", action="store_true", help="CI mode (seconds of learning)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--budget", type=_positive, default=None, help="wall s per run and session")
    ap.add_argument("--period", type=_positive, default=None, help="learning period, s")
    _reward_args(ap)
    add_engine_arguments(ap, default="dask")


def reproduce_cli(run, description: str, argv: list[str] | None = None) -> None:
    """Command line of the ``examples/7x_qlearning_*.py`` reproductions.

    The seeds run on the evaluation engine (``--engine dask`` by default: a 2-worker
    ``LocalCluster``, or ``--scheduler ADDR``); ``--workers 0`` is kept as a spelling of
    ``--engine serial``.
    """
    import loco_io
    from cosim.learning.evaluation import engine_from_args

    ap = loco_io.ArgumentParser(description=description)
    _reproduce_args(ap)
    a = ap.parse_args(argv)
    if a.workers == 0:
        a.engine, a.workers = "serial", None
    if any(s < 0 for s in a.seeds):
        ap.error(f"--seeds must be >= 0, got {a.seeds}")
    engine = engine_from_args(ap, a, progress=True)
    out = a.out or Path("out") / run.__module__
    with engine:
        s = run(out, short=a.short, seeds=tuple(a.seeds), budget_s=a.budget,
                learning_period=a.period, engine=engine, velocity_scale=a.velocity_scale,
                q0=a.q0)
    print(json.dumps({k: v for k, v in s.items() if k != "runs"}, indent=2, default=str))


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m cosim.learning.qlearning``."""
    import loco_io

    ap = loco_io.ArgumentParser(prog="python -m cosim.learning.qlearning")
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("counts", help="print state/action/pair counts")
    c.add_argument("configurations", nargs="+")
    le = sub.add_parser("learn", help="learn (or resume) one run in --out")
    le.add_argument("configuration")
    le.add_argument("--out", type=Path, required=True)
    le.add_argument("--seed", type=int, default=0)
    le.add_argument("--period", type=_positive, default=None, help="learning period, s")
    le.add_argument("--episode", type=_positive, default=None, help="episode duration, s")
    le.add_argument("--eval-every", type=int, default=None)
    le.add_argument("--eval-duration", type=_positive, default=None, help="greedy runs, s")
    _reward_args(le)
    a = ap.parse_args(argv)
    from cosim.learning.qlearning._learn import QLearningRun, thesis_settings, with_reward_options
    from cosim.learning.qlearning._task import LocomotionTask, TaskSettings

    try:
        if a.cmd == "counts":
            for name in a.configurations:
                sp = LocomotionTask(TaskSettings(configuration=name)).spaces
                print(f"{name}: {sp.n_states} states, {sp.n_actions} actions, "
                      f"{sp.n_pairs} state-action pairs")
            return 0
        st = with_reward_options(thesis_settings(a.configuration), a.velocity_scale, a.q0)
        if a.period is not None:
            st = replace(st, learning_period=a.period)
        if a.episode is not None:
            st = replace(st, task=replace(st.task, episode_duration=a.episode))
        if a.eval_every is not None:
            st = replace(st, eval_every=a.eval_every)
        if a.eval_duration is not None:
            st = replace(st, eval_duration=a.eval_duration)
        run = QLearningRun(st, seed=a.seed, out_dir=a.out)
    except QLearningError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    c = run.counts()
    print(f"{a.configuration}: {c['states']} states, {c['actions']} actions, "
          f"{c['state_action_pairs']} state-action pairs", flush=True)
    run.run(progress=lambda r, row: print(f"episode {row[0]} t={row[1]:.2f}", flush=True))
    run.write_outputs()
    return 0
