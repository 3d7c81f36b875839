"""argparse helpers, so a bad value is refused where it is typed (exit status 2, one line).

``integer_argument`` and ``number_argument`` are ``type=`` functions for bounded integers and
finite numbers; argparse prefixes their message with the option (``argument --seed: expected
an integer >= 0, got '-1'``). :func:`accept_negative_values` lets a parser read ``-5ms`` as a
value, so the duration parser can say that a duration cannot be negative instead of argparse
reporting a missing argument.
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable

__all__ = ["accept_negative_values", "integer_argument", "number_argument"]

_NEGATIVE_VALUE = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*[a-zA-Z%]*$")


def accept_negative_values(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Make ``parser`` take ``-5``, ``-0.5`` and ``-5ms`` as values, not as options.

    argparse only treats plain negative numbers as values; this extends its negative-number
    pattern to numbers with a unit. The parser must not define options that look like
    negative numbers (none of the project's do). Returns ``parser``.
    """
    if hasattr(parser, "_negative_number_matcher"):  # argparse's own pattern (3.11-3.13)
        parser._negative_number_matcher = _NEGATIVE_VALUE
    return parser


def integer_argument(minimum: int | None = None) -> Callable[[str], int]:
    """``type=`` of an integer option, at least ``minimum`` when given."""
    want = "an integer" + ("" if minimum is None else f" >= {minimum}")

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}") from None
        if minimum is not None and value < minimum:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}")
        return value

    parse.__name__ = "integer"
    return parse


def number_argument(
    minimum: float | None = None,
    maximum: float | None = None,
    *,
    exclusive_minimum: bool = False,
    exclusive_maximum: bool = False,
) -> Callable[[str], float]:
    """``type=`` of a finite float option within the given bounds."""
    parts = []
    if minimum is not None:
        parts.append(f"{'>' if exclusive_minimum else '>='} {minimum:g}")
    if maximum is not None:
        parts.append(f"{'<' if exclusive_maximum else '<='} {maximum:g}")
    want = "a finite number" + (" " + " and ".join(parts) if parts else "")

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}") from None
        bad = not math.isfinite(value)
        if minimum is not None:
            bad |= value <= minimum if exclusive_minimum else value < minimum
        if maximum is not None:
            bad |= value >= maximum if exclusive_maximum else value > maximum
        if bad:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}")
        return value

    parse.__name__ = "number"
    return parse
