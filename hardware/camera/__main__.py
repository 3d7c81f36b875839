"""``python -m hardware.camera``: see :mod:`hardware.camera._cli`."""

import sys

from hardware.camera._cli import main

sys.exit(main())
