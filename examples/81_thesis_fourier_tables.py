"""Thesis Tables 3.14-3.18: the Fourier controllers evolved (ffc, tfc).

ffc Minibot (Table 3.14), tfc Minibot (3.15), ffc Y-bot (3.16), tfc Y-bot (3.17) and
tfc Lizard (3.18): the last two with the first generation seeded only with random
candidates above a speed threshold (R: 0.5 cm/s; the thesis's value is lost). Each best
is evaluated 10 times from perturbed starts (mean and SD speed).

Writes ``fourier_parameters.csv``, ``fourier_speeds.csv/.png`` and ``fourier_tables.json``.

Full mode (default): population 50, 10 generations (R), 10 s evaluations, 10 trials;
about 65-90 CPU min (docs/thesis-tables.md).
Short mode (--short): seconds.

Run: python examples/81_thesis_fourier_tables.py [--short] [--configs all] [--out DIR]
     [--engine dask --workers N | --scheduler tcp://host:8786]
"""

from __future__ import annotations

import sys

from cosim.studies import thesis


def main(argv: list[str] | None = None) -> int:
    """Parse the command line and run the study; the exit status."""
    return thesis.main("fourier", argv, __doc__.splitlines()[0])


if __name__ == "__main__":
    sys.exit(main())
