"""Command-line parsing shared by every ``python -m`` entry of the toolkit.

:class:`ArgumentParser` is :class:`argparse.ArgumentParser` with two changes that users meet:

- a usage error is one line, ``prog: error: message`` (exit status 2), not the usage block;
- an option's value may start with ``-`` (``--delay -5ms``): argparse would take ``-5ms`` for
  an option and answer "expected one argument"; here the value reaches the option's type,
  whose error then says what is wrong with it (e.g. that a duration cannot be negative).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

__all__ = ["ArgumentParser"]


class ArgumentParser(argparse.ArgumentParser):
    """An :class:`argparse.ArgumentParser` with one-line errors and ``-`` leading values."""

    def error(self, message: str):  # noqa: D102 - argparse's hook
        self.exit(2, f"{self.prog}: error: {message}\n")

    def parse_known_args(self, args: Sequence[str] | None = None, namespace=None):  # noqa: D102
        argv = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(self._join_dash_values(argv), namespace)

    def _join_dash_values(self, argv: list[str]) -> list[str]:
        """``--opt -value`` -> ``--opt=-value`` for options that take one value."""
        takes_value = {
            s
            for a in self._actions
            if a.option_strings and a.nargs is None and not isinstance(a, _FLAG_ACTIONS)
            for s in a.option_strings
            if s.startswith("--")
        }
        out: list[str] = []
        k = 0
        while k < len(argv):
            a = argv[k]
            nxt = argv[k + 1] if k + 1 < len(argv) else None
            if (
                a in takes_value
                and nxt is not None
                and nxt.startswith("-")
                and nxt not in self._option_string_actions
                and not nxt.startswith("--")
            ):
                out.append(f"{a}={nxt}")
                k += 2
                continue
            out.append(a)
            k += 1
        return out


_FLAG_ACTIONS = (
    argparse._StoreTrueAction,
    argparse._StoreFalseAction,
    argparse._StoreConstAction,
    argparse._CountAction,
    argparse._HelpAction,
    argparse._VersionAction,
    argparse.BooleanOptionalAction,
)
