"""The built-in Y-bot gait of ``python -m cosim.run``: a search for a fast, straight crawl.

The run command's default experiment (Y-bot, distributed CPG, 50 ms link delay, seeded random
initial phases, the default contact) is evaluated for candidate gaits over 20 s
(``_gait_search.py``). The gaits are mirror-symmetric: both Head modules get the same
amplitude, offset and phase (their hinges are images of each other under the hub's 120 deg
rotation, so equal angles are symmetric about the spine), which removes the steering that
made the 0.2 gait run a semicircle. Nine genes remain: the frequency, (R, X) of the heads,
the spine and the tail, and the spine's and tail's phases relative to the heads.
48 Latin-hypercube samples, 8 rounds of 6 local candidates, the best three re-run with seeds
1 and 2: 102 evaluations, about 3 min on two quiet cores. Its best is the ``[cpg]`` gait of
``multibody/morphologies/ybot.gaits.toml``.

Writes ``search.csv`` (every evaluation), ``search.png`` (score per evaluation, and the best
track), ``search.json`` (the best gait and its metrics).

Run: python examples/53_search_straight_ybot.py [--short] [--out DIR]
"""

from __future__ import annotations

import math
from pathlib import Path

from _common import cli
from _gait_search import SearchSpace, search, symmetric_ybot_gait

SPACE = SearchSpace(
    morphology="ybot",
    genes=("f", "R_head", "X_head", "R_spine", "X_spine", "R_tail", "X_tail", "psi_spine",
           "psi_tail"),
    low=(0.6, 0.0, -0.5, 0.0, -0.5, 0.0, -0.5, -math.pi, -math.pi),
    high=(2.0, 0.9, 0.5, 0.9, 0.5, 0.9, 0.5, math.pi, math.pi),
    to_gait=symmetric_ybot_gait,
)


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Search, write CSV/PNG/JSON into ``out_dir``; return the JSON summary."""
    if short:
        return search(SPACE, Path(out_dir), duration=2.0, n_random=4, n_rounds=1, lam=2)
    return search(SPACE, Path(out_dir), duration=20.0, n_random=48, n_rounds=8, lam=6)


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
