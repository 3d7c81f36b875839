"""Shared output helpers of the numbered examples: atomic JSON/PNG/CSV files in one folder."""

from __future__ import annotations

import argparse
import csv
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

import loco_io


def _plain(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o)}")


def _folder(path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def save_json(path: Path, data: dict) -> Path:
    """Write ``data`` as indented JSON, atomically."""
    return loco_io.write_json(_folder(path), data, default=_plain)


def save_csv(path: Path, header: list[str], rows) -> Path:
    """Write a header and rows (sequences of values) as CSV, atomically."""
    with loco_io.open_atomic(_folder(path)) as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return Path(path)


def save_figure(fig, path: Path) -> Path:
    """Save a matplotlib figure as PNG, atomically, and close it."""
    import matplotlib.pyplot as plt

    loco_io.save_figure(fig, _folder(path), dpi=120, format="png")
    plt.close(fig)
    return Path(path)


def cli(run: Callable[..., dict], description: str, engine: bool = False) -> None:
    """Standard command line of an example: ``--out DIR`` and ``--short``.

    With ``engine``, also the evaluation engine's ``--engine --workers --scheduler
    --eval-timeout`` (checked before any work); ``run`` then gets ``engine=`` the engine.
    """
    import matplotlib

    matplotlib.use("Agg")
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", type=Path, default=Path("out") / run.__module__)
    ap.add_argument("--short", action="store_true", help="short run (used by the tests)")
    if engine:
        from cosim.learning.evaluation import add_engine_arguments, engine_from_args

        add_engine_arguments(ap)
    args = ap.parse_args()
    eng = engine_from_args(ap, args, progress=True) if engine else None  # exit 2 before work
    loco_io.clean_stale_temporaries(args.out)
    if eng is not None:
        with eng:
            summary = run(args.out, short=args.short, engine=eng)
    else:
        summary = run(args.out, short=args.short)
    print(json.dumps(summary, indent=2, default=_plain))


def save_evolution_history(
    out: Path,
    stem: str,
    history: list[dict],
    ylabel: str,
    title: str,
    scale: float = 1.0,
    reference: tuple[float, str] | None = None,
) -> list[dict]:
    """Best and mean fitness per generation as ``<stem>_history.csv`` and ``<stem>.png``.

    ``scale`` multiplies the fitness for the plot (e.g. m -> cm/s); ``reference`` is an
    optional ``(value, label)`` horizontal line. Returns the rows for a JSON summary.
    """
    import matplotlib.pyplot as plt

    rows = [{k: h[k] for k in ("generation", "best_fitness", "mean_fitness")} for h in history]
    save_csv(
        Path(out) / f"{stem}_history.csv",
        ["generation", "best_fitness", "mean_fitness"],
        [(r["generation"], r["best_fitness"], r["mean_fitness"]) for r in rows],
    )
    fig, ax = plt.subplots(figsize=(6, 3.5))
    gens = [r["generation"] for r in rows]
    ax.plot(gens, [scale * r["best_fitness"] for r in rows], "o-", label="best")
    ax.plot(gens, [scale * r["mean_fitness"] for r in rows], "s--", label="mean")
    if reference is not None:
        ax.axhline(reference[0], color="grey", lw=0.8, label=reference[1])
    ax.set(xlabel="generation", ylabel=ylabel, title=title)
    ax.legend()
    save_figure(fig, Path(out) / f"{stem}.png")
    return rows
