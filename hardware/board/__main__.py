"""``python -m hardware.board``: serve a simulated board (see :mod:`hardware.board.cli`)."""

import sys

from hardware.board.cli import main

sys.exit(main())
