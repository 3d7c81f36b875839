"""Thesis Tables 3.23-3.26: the neural oscillator evolved and cross-evaluated.

The homogeneous neural-oscillator controller (5 parameters) is evolved on each of the
five configurations; each best then runs on every configuration (5 x 5, 10 trials of
100 s from perturbed starts): Table 3.26 with the thesis's rules, "N/A" when the robot
tipped over in 4+ of 10 trials, "U/P" when a module pair's phase-difference SD is above
0.5 rad (R) in 4+ of 10, and the count of stable off-diagonal cells (thesis: 15 of 20).
The phase differences of the Tripod, Quadropod and Y-bot (Tables 3.23-3.25) come from
the first trial of each robot's own controller.

Writes ``table_3_26.csv/.png``, ``neural_phase_differences.csv``, ``neural_tables.json``.

Full mode (default): population 50, 10 generations (R), 10 s evolution evaluations,
10 x 100 s trials per cell; about 80-160 CPU min (docs/thesis-tables.md). Short mode
(--short): seconds.

Run: python examples/82_thesis_neural_tables.py [--short] [--configs all] [--out DIR]
     [--engine dask --workers N | --scheduler tcp://host:8786]
"""

from __future__ import annotations

import sys

from cosim.studies import thesis


def main(argv: list[str] | None = None) -> int:
    """Parse the command line and run the study; the exit status."""
    return thesis.main("neural", argv, __doc__.splitlines()[0])


if __name__ == "__main__":
    sys.exit(main())
