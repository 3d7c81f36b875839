"""The argument parser of every ``python -m`` entry of the toolkit.

:class:`ArgumentParser` is :class:`argparse.ArgumentParser` with two changes that users meet:

- a usage error is one line, ``prog: error: message`` (exit status 2), not the usage block
  (``--help`` still shows the usage);
- an option's value may start with ``-`` (``--delay -5ms``), see
  :func:`loco_io.arguments.accept_negative_values`: the value reaches the option's type, whose
  error then says what is wrong with it (a duration cannot be negative).
"""

from __future__ import annotations

import argparse
from typing import NoReturn

from loco_io.arguments import accept_negative_values

__all__ = ["ArgumentParser"]


class ArgumentParser(argparse.ArgumentParser):
    """An :class:`argparse.ArgumentParser` with one-line errors and ``-`` leading values."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        accept_negative_values(self)

    def error(self, message: str) -> NoReturn:  # noqa: D102 - argparse's hook
        self.exit(2, f"{self.prog}: error: {message}\n")
