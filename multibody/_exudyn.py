"""Exudyn imported once, quietly: the fast build (no range checks), its banner off stdout.

Exudyn prints "Imported exudyn fast version without range checks" on import; a command's
stdout is its result, so the line is dropped. Imported first by :mod:`multibody`.
"""

import contextlib
import io
import sys

sys.exudynFast = True  # must precede the first import of exudyn
with contextlib.redirect_stdout(io.StringIO()):
    import exudyn  # noqa: F401
