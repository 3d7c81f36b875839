"""What ``python -m <module>`` does for a library module that is not a command of its own.

Every ``python -m`` entry answers ``--help``; a module that holds library code (the online
search, embodied evaluation, the paper's studies) says so in one line and names the command or
example that runs it, instead of printing nothing.
"""

from __future__ import annotations

import sys


def library_module(module: str, doc: str | None, instead: str) -> int:
    """Answer ``python -m module [--help]``: 0 with a usage note for ``--help``, else 2.

    Parameters
    ----------
    module
        The module's name (``cosim.learning.online``).
    doc
        Its docstring (the first line is printed).
    instead
        The command or example to run instead.
    """
    first = (doc or "").strip().splitlines()[0] if doc else module
    note = f"{module}: {first}\nIt is a library module, not a command; run {instead}."
    if any(a in ("-h", "--help") for a in sys.argv[1:]):
        print(f"usage: python -m {module} --help\n\n{note}")
        return 0
    print(f"python -m {module}: error: a library module, not a command; run {instead}",
          file=sys.stderr)
    return 2
