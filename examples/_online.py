"""Shared part of the online-search examples 52, 55, 56, 57: command line, tables, figures.

``online_cli(run, doc)`` is the command line (``loco_io.ArgumentParser``: one-line errors,
exit status 2, before any work): ``--out DIR``, ``--short``, ``--repeats N``, ``--seed S``,
``--budget N`` (Powell evaluations per run) and the engine flags of
:mod:`cosim.learning.evaluation` (``--engine --workers --scheduler --eval-timeout``).
``powell_repeats(...)`` runs the repeats on the engine (checkpointed) and writes the paper's
table (CSV, JSON) and a Fig. 16/19-style figure.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
from _common import _plain, save_csv, save_figure, save_json

import loco_io
from cosim.learning.online_tasks import (
    PAPER,
    OnlineSpec,
    PowellRun,
    evaluate_checkpointed,
    repeat_candidates,
    table_rows,
    table_summary,
)

#: Phases (upload, settle, window) of the short modes (s of robot time).
SHORT_PHASES = (1.0, 2.0, 2.0)
TABLE_COLUMNS = ("v_max_cm_s", "t_max_min", "v_final_cm_s", "t_final_min")


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise ValueError(f"expected a whole number >= 1, got {text!r}") from None
    if v < 1:
        raise ValueError(f"expected a whole number >= 1, got {v}")
    return v


_positive_int.__name__ = "whole number >= 1"


def online_cli(
    run: Callable[..., dict], doc: str, extra: Callable | None = None, powell: bool = True
) -> None:
    """Command line of an online example: parse, check, build the engine, run, print.

    ``extra(parser)`` adds the example's own arguments; ``powell=False`` leaves out
    ``--budget`` and calls ``--repeats`` the trials.
    """
    import matplotlib

    from cosim.learning.evaluation import add_engine_arguments, engine_from_args

    matplotlib.use("Agg")
    ap = loco_io.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out") / run.__module__)
    ap.add_argument("--short", action="store_true", help="short run (seconds of robot time)")
    what = "Powell runs" if powell else "trials per gait and frequency"
    ap.add_argument("--repeats", type=_positive_int, default=None, help=f"{what} (default 6)")
    ap.add_argument("--seed", type=int, default=0, help="run seed (default 0)")
    if powell:
        ap.add_argument("--budget", type=_positive_int, default=None,
                        help="Powell evaluations per run (default: the example's)")
        ap.add_argument("--resume", choices=("rest", "exact"), default="rest",
                        help="a stopped run: replay its log and restart the robot from rest "
                             "(default), or re-simulate the logged evaluations exactly")
    if extra is not None:
        extra(ap)
    add_engine_arguments(ap)
    args = ap.parse_args()
    if args.seed < 0:
        ap.error(f"--seed must be >= 0, got {args.seed}")
    engine = engine_from_args(ap, args, progress=True)
    loco_io.clean_stale_temporaries(args.out)
    kw = {k: v for k, v in vars(args).items()
          if k not in ("out", "short", "engine", "workers", "scheduler", "eval_timeout")}
    with engine:
        summary = run(args.out, short=args.short, engine=engine, **kw)
    print(json.dumps(summary, indent=2, default=_plain))


def powell_repeats(
    out: Path,
    robot: str,
    spec: OnlineSpec,
    repeats: int,
    budget: int,
    seed: int,
    engine=None,
    stem: str | None = None,
    resume: str = "rest",
) -> tuple[list, dict]:
    """Run ``repeats`` Powell runs on ``engine``; write ``<stem>.csv/.json/.png``.

    Returns the records and the JSON summary (rows with the paper's beside ours).
    """
    stem = stem or f"online_{robot}"
    serial = engine is None or engine.name == "serial"
    task = PowellRun(spec, max_evaluations=budget, log_dir=str((out / "logs").resolve()),
                     resume=resume,
                     progress=serial and getattr(engine, "progress", False))
    records = evaluate_checkpointed(
        engine, task, repeat_candidates(repeats, seed), out / f"{stem}_records.json",
        desc=f"{robot} Powell runs",
    )
    rows = table_rows(records, robot)
    header = ["exp", *TABLE_COLUMNS, "evaluations", "converged",
              *[f"paper_{c}" for c in TABLE_COLUMNS]]
    save_csv(out / f"{stem}.csv", header, [[r.get(h, "") for h in header] for r in rows])
    names = records[0].metrics.get("names", []) if records[0].ok else []
    runs = [
        {
            "exp": k + 1,
            "seed": str(r.seed),
            "failure": r.failure,
            **{c: r.metrics.get(c) for c in ("start", "best", "final", "iterations")},
        }
        for k, r in enumerate(records)
    ]
    summary = {
        "robot": robot,
        "space": spec.space,
        "parameters": names,
        "phases_s": [spec.upload_s, spec.settle_s, spec.window_s],
        "repeats": repeats,
        "budget": budget,
        "seed": seed,
        "rows": rows,
        "runs": runs,
        "mean": table_summary(rows, robot),
        "paper_table": PAPER[robot]["table"],
    }
    save_json(out / f"{stem}.json", summary)
    plot_runs(out / f"{stem}.png", robot, records)
    return records, summary


def plot_runs(path: Path, robot: str, records) -> None:
    """Fig. 16/19 style: run 1's parameters (top) and every run's speed (bottom) vs robot time."""
    import matplotlib.pyplot as plt

    ok = [r for r in records if r.ok]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8.5, 6), sharex=True,
                                      layout="constrained")
    if ok:
        first = ok[0].metrics
        t = np.array([e["time_s"] for e in first["log"]]) / 60.0
        x = np.array([e["x"] for e in first["log"]])
        for k, name in enumerate(first["names"]):
            top.plot(t, x[:, k], ".-", ms=3, lw=0.8, label=name)
        ends = [t[i - 1] for i in first["iterations"] if 0 < i <= len(t)]
        for a in (top, bottom):
            for te in ends:
                a.axvline(te, color="grey", ls="--", lw=0.7)
        for k, rec in enumerate(ok):
            m = rec.metrics
            tt = np.array([e["time_s"] for e in m["log"]]) / 60.0
            v = 100 * np.array([e["speed"] for e in m["log"]])
            bottom.plot(tt, v, "-", lw=1.5 if k == 0 else 0.6, alpha=1.0 if k == 0 else 0.6,
                        label="run 1" if k == 0 else None)
    paper = PAPER[robot]["rows"]
    bottom.axhline(np.mean([r[2] for r in paper]), color="k", ls=":", lw=1,
                   label=f"paper mean v_final ({PAPER[robot]['table']})")
    top.set(ylabel="parameter (rad)", title=f"online Powell, YaMoR {robot}: run 1")
    top.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    bottom.set(xlabel="robot time (min)", ylabel="speed (cm/s)")
    bottom.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save_figure(fig, path)


def phases(short: bool) -> dict:
    """Upload, settle and window of the short or the paper's mode."""
    u, s, w = SHORT_PHASES if short else (8.0, 7.0, 8.0)
    return {"upload_s": u, "settle_s": s, "window_s": w}


def powell_example(
    robot: str,
    out_dir: str | Path,
    short: bool = False,
    engine=None,
    repeats: int | None = None,
    budget: int | None = None,
    seed: int = 0,
    full_budget: int = 300,
    resume: str = "rest",
) -> dict:
    """Examples 55 and 56: ``repeats`` online Powell runs of a paper robot; the table."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    repeats = repeats or (2 if short else 6)
    budget = budget or (3 if short else full_budget)
    spec = OnlineSpec.paper(robot, **phases(short))
    records, table = powell_repeats(out, robot, spec, repeats, budget, seed, engine,
                                    resume=resume)
    ok = [r for r in records if r.ok]
    best = max(ok, key=lambda r: r.fitness) if ok else None
    summary = {
        "short": short,
        **{k: table[k] for k in ("robot", "space", "parameters", "phases_s", "repeats",
                                 "budget", "seed", "rows", "mean", "paper_table")},
        "failures": len(records) - len(ok),
        "best_final": None if best is None else {
            "exp": records.index(best) + 1,
            "params": best.metrics["final"],
            "v_final_cm_s": best.metrics["v_final_cm_s"],
        },
        "finals": [r.metrics["final"] if r.ok else None for r in records],
        "paper_rows": [dict(zip(TABLE_COLUMNS, r, strict=True)) for r in PAPER[robot]["rows"]],
    }
    save_json(out / f"online_{robot}_summary.json", summary)
    return summary
