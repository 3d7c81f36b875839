"""Thesis 6.5.2: Q-learning of the Tripod's gait (343 states, 27 actions, 6859 pairs).

Thesis settings (learning period 50,000 s simulated; the values of Table 6.1 are lost in the
extraction and reconstructed, see docs/qlearning.md), two seeds on a Dask LocalCluster of two
processes, each checkpointed in ``<out>/seed<k>/``: run again with the same ``--out`` to resume.
``--budget`` bounds the wall time per run per session. Writes per seed the learning curves
(CSV, PNG), the greedy evaluation (PNG, oscillation and phase tables) and
``qlearning_tripod.json`` (counts, the thesis's figures, the learnt speed against a sine gait
evolved on this plant and the thesis's Table 3.11).

Run: python examples/71_qlearning_tripod.py [--short] [--out DIR] [--budget S] [--period S]
"""

from __future__ import annotations

from cosim.learning.qlearning import reproduce_cli

CONFIGURATION = "tripod"


def run(out_dir, short: bool = False, **kw) -> dict:
    """Learn (or resume) and compare; returns the JSON summary."""
    from cosim.learning.qlearning import reproduce

    return reproduce(CONFIGURATION, out_dir, short=short, **kw)


if __name__ == "__main__":
    reproduce_cli(run, __doc__.splitlines()[0])
