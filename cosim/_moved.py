"""Old module paths of moved modules: each is an alias of the new one that warns once.

``cosim.evolution`` is :mod:`cosim.learning.evolution` (the same module object, private names
included) and importing it raises a :class:`DeprecationWarning` naming the new path. The
aliases stay for one release.
"""

from __future__ import annotations

import importlib
import runpy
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


def alias(old: str, run_name: str | None = None) -> None:
    """Make module ``old`` (being imported) the module it moved to, with a warning.

    Parameters
    ----------
    old
        The old module path (the shim's ``__spec__.name``).
    run_name
        The shim's ``__name__``: ``"__main__"`` under ``python -m <old>``, which then runs
        the new module as ``python -m <new>`` would.
    """
    new = MOVED[old]
    warnings.warn(
        f"{old} moved to {new}; import it from there ({old} is removed in the next release)",
        DeprecationWarning,
        stacklevel=_caller_level(),
    )
    if run_name == "__main__":
        with warnings.catch_warnings():  # its package imported it already: harmless here
            warnings.filterwarnings("ignore", "'cosim.", RuntimeWarning)
            runpy.run_module(new, run_name="__main__", alter_sys=True)
        return
    sys.modules[old] = importlib.import_module(new)
