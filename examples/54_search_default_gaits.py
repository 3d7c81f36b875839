"""Default CPG gaits for the shipped robots without one: a travelling wave, searched.

For each robot (Minibot, Tripod, Quadropod, Lizard, the YaMoR tripod and quadruped) the
travelling wave of ``python -m cosim.run`` (every module the same amplitude R and offset X,
module k at phase ``k * lag``) is searched over (f, R, X, lag) on the run command's setting
(``_gait_search.py``: 50 ms delay, seeded random initial phases, the default contact),
scored by the net speed of a straight, upright crawl. 16 Latin-hypercube samples and 4
rounds of 4 local candidates over 10 s, the best three re-run with seeds 1 and 2; about
2-4 min per robot on two quiet cores. The winners are the ``[cpg]`` tables of
``multibody/morphologies/<robot>.gaits.toml``.

Writes ``<robot>/search.{csv,png,json}`` and ``summary.json`` (every robot's best gait).

Run: python examples/54_search_default_gaits.py [--short] [--out DIR]
"""

from __future__ import annotations

import math
from pathlib import Path

from _common import cli, save_json
from _gait_search import SearchSpace, search, travelling_wave

ROBOTS = ("minibot", "tripod", "quadropod", "lizard", "yamor_tripod", "yamor_quadruped")


def space(robot: str) -> SearchSpace:
    """(f, R, X, lag) for ``robot``."""
    return SearchSpace(robot, ("f", "R", "X", "lag"), (0.3, 0.1, -0.4, -math.pi),
                       (2.0, 0.9, 0.4, math.pi), travelling_wave)


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Search every robot; write its files and ``summary.json``; return the summary."""
    out = Path(out_dir)
    robots = ROBOTS[:1] if short else ROBOTS
    plan = dict(duration=2.0, n_random=3, n_rounds=1, lam=2) if short else dict(
        duration=10.0, n_random=16, n_rounds=4, lam=4)
    res = {r: search(space(r), out / r, **plan) for r in robots}
    summary = {"short": short, "robots": {r: {k: v[k] for k in ("best_gait", "best_metrics_seed0",
                                                            "best_worst_score_over_seeds_0_2")}
                                          for r, v in res.items()}}
    save_json(out / "summary.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
