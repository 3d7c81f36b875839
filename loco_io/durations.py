"""The one duration syntax of every command line and file: ``50ms``, ``0.05s``, ``2min``.

A duration is a non-negative number followed by a unit (``us``, ``ms``, ``s``, ``min``,
``h``); from Python a plain int/float is taken as seconds. Values are turned into seconds once,
where they enter (CLI option, file field), and kept as floats after that.
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable

from loco_io.errors import DurationError

__all__ = ["ACCEPTED_FORMS", "UNITS", "duration_argument", "parse_duration"]

UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "min": 60.0, "h": 3600.0}
"""Seconds per unit."""

_PATTERN = re.compile(r"^\s*([-+]?)([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(us|ms|s|min|h)\s*$")
ACCEPTED_FORMS = "a number followed by a unit: 250us, 50ms, 0.05s, 2min, 1h (no sign)"


def parse_duration(text: str | float | int, what: str = "duration") -> float:
    """Duration in seconds from a string with a unit, or a plain number of seconds.

    Parameters
    ----------
    text : str or float or int
        ``"50ms"``, ``"0.05s"``, ``"2min"``, ``"250us"``, ``"1h"``; a float/int is taken as
        seconds.
    what : str
        Name used in error messages (e.g. ``"--delay"``).

    Returns
    -------
    float
        Seconds (s), >= 0.

    Raises
    ------
    DurationError
        Malformed text (the message lists the accepted forms), a negative or non-finite
        value, or a non-zero value so small that it becomes 0 s.
    """
    if isinstance(text, bool):
        raise DurationError(f"{what}: expected a duration, got the boolean {text!r}")
    if isinstance(text, int | float):
        value = float(text)
    else:
        m = _PATTERN.match(str(text))
        if m is None:
            raise DurationError(
                f"{what}: cannot read {text!r} as a duration; accepted forms: {ACCEPTED_FORMS}"
            )
        sign, number, unit = m.groups()
        nonzero = any(c in "123456789" for c in number.split("e")[0].split("E")[0])
        if sign == "-" and nonzero:
            raise DurationError(
                f"{what}: a duration cannot be negative, got {text!r}; accepted forms: "
                f"{ACCEPTED_FORMS}"
            )
        value = float(number) * UNITS[unit]
        if nonzero and value == 0:
            raise DurationError(f"{what}: {text!r} is too small to represent, it would be 0 s")
    if not math.isfinite(value) or value < 0:
        raise DurationError(f"{what}: duration must be finite and >= 0 s, got {text!r}")
    return value


def duration_argument() -> Callable[[str], float]:
    """An argparse ``type=`` for a duration option (argparse names the option in errors).

    Use :func:`loco_io.accept_negative_values` on the parser, so that ``--delay -5ms`` reaches
    this parser (and is refused as negative) instead of looking like an option to argparse.
    """

    def parse(text: str) -> float:
        try:
            return parse_duration(text, "value")
        except DurationError as exc:
            raise argparse.ArgumentTypeError(str(exc).removeprefix("value: ")) from None

    parse.__name__ = "duration"
    return parse
