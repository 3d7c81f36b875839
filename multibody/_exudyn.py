"""Exudyn, imported in its fast build (no range checks; the flag must precede the import).

Every multibody module takes Exudyn from here: importing any ``exudyn`` module first would load
the checked build, which runs slower and gives different round-off. Exudyn prints "Imported
exudyn fast version without range checks" on import; a command's stdout is its result, so the
line is dropped.
"""

from __future__ import annotations

import contextlib
import io
import sys

sys.exudynFast = True
with contextlib.redirect_stdout(io.StringIO()):
    import exudyn as exu  # noqa: E402
import exudyn.itemInterface as eii  # noqa: E402
from exudyn.advancedUtilities import CreateSymbolicUserFunction  # noqa: E402
from exudyn.rigidBodyUtilities import RotationMatrix2EulerParameters  # noqa: E402
from exudyn.utilities import InertiaCuboid, InertiaCylinder, RigidBodyInertia  # noqa: E402

__all__ = [
    "CreateSymbolicUserFunction",
    "InertiaCuboid",
    "InertiaCylinder",
    "RigidBodyInertia",
    "RotationMatrix2EulerParameters",
    "eii",
    "exu",
]
