"""``python -m cosim ...`` is the same as ``python -m cosim.run ...``."""

import sys

from .run import main

sys.exit(main())
