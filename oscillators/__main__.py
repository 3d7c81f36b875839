"""``python -m oscillators``: see :mod:`oscillators.demo`."""

import sys

from .demo import main

sys.exit(main())
