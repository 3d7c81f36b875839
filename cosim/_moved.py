"""Old module paths of moved modules: each is an alias of the new one that warns once.

``cosim.evolution`` is :mod:`cosim.learning.evolution` (the same module object, private names
included) and importing it raises a :class:`DeprecationWarning` naming the new path. The
aliases stay for one release.
"""

from __future__ import annotations

import importlib
import sys
import warnings

__all__ = ["MOVED", "alias"]

#: Old module path -> new module path.
MOVED = {
    "cosim.evolution": "cosim.learning.evolution",
    "cosim.online": "cosim.learning.online",
    "cosim.embodied": "cosim.learning.embodied",
    "cosim.paper": "cosim.studies.paper",
}


def _caller_level() -> int:
    """Stack level of the first frame outside the import machinery and this module."""
    frame, level = sys._getframe(1), 1
    while frame is not None and (
        frame.f_code.co_filename.startswith("<frozen importlib")
        or frame.f_globals.get("__name__") in MOVED
        or frame.f_globals.get("__name__") == __name__
    ):
        frame, level = frame.f_back, level + 1
    return level


def alias(old: str) -> None:
    """Make module ``old`` (being imported) the module it moved to, with a warning."""
    new = MOVED[old]
    warnings.warn(
        f"{old} moved to {new}; import it from there ({old} is removed in the next release)",
        DeprecationWarning,
        stacklevel=_caller_level(),
    )
    sys.modules[old] = importlib.import_module(new)
