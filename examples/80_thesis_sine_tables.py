"""Thesis Tables 3.3-3.11: the sinusoidal controller evolved on the five configurations.

Per configuration (Minibot, Tripod, Quadropod, Y-bot, Lizard twice: two epochs as the
thesis's forward and lateral gaits) the GA/ES hybrid evolves the compiled sine controller
(eq. 3.1; A, O, phi per module and a common f) on the evaluation engine; the best is then
evaluated 10 times from perturbed starts (Table 3.11: mean and SD of the speed, cm/s).

Writes ``sine_parameters.csv`` (Tables 3.3-3.7, 3.9), ``sine_phase_differences.csv``
(3.8, 3.10), ``table_3_11.csv/.png`` (ours beside the thesis's) and ``sine_tables.json``;
checkpoints under ``checkpoints/``, trials under ``trials/`` (a rerun resumes).

Full mode (default): population 50, 10 generations (R), 10 s evaluations, 10 trials;
about 90 CPU min, ~45 min on two workers (docs/thesis-tables.md). Short mode (--short): seconds.

Run: python examples/80_thesis_sine_tables.py [--short] [--configs all] [--out DIR]
     [--engine dask --workers N | --scheduler tcp://host:8786]
"""

from __future__ import annotations

import sys

from cosim.studies import thesis


def main(argv: list[str] | None = None) -> int:
    """Parse the command line and run the study; the exit status."""
    return thesis.main("sine", argv, __doc__.splitlines()[0])


if __name__ == "__main__":
    sys.exit(main())
