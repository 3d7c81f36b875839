"""Thesis Tables 3.27-3.28: the inverse sinusoidal controller evolved.

The homogeneous inverse sinusoid (A, O, f, delta) is evolved on each of the five
configurations; each best runs 10 x 100 s from perturbed starts (Table 3.28: mean and SD
speed) and the Quadropod's module-pair phase differences are Table 3.27.

Writes ``table_3_28.csv/.png``, ``invsin_phase_differences.csv``, ``invsin_parameters.csv``
and ``invsin_tables.json``.

Full mode (default): population 50, 10 generations (R), 10 s evolution evaluations,
10 x 100 s trials; about 50 CPU min (docs/thesis-tables.md). Short mode (--short):
seconds.

Run: python examples/83_thesis_invsin_tables.py [--short] [--configs all] [--out DIR]
     [--engine dask --workers N | --scheduler tcp://host:8786]
"""

from __future__ import annotations

import sys

from cosim.studies import thesis


def main(argv: list[str] | None = None) -> int:
    """Parse the command line and run the study; the exit status."""
    return thesis.main("invsin", argv, __doc__.splitlines()[0])


if __name__ == "__main__":
    sys.exit(main())
