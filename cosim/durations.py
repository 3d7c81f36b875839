"""Parse durations such as ``50ms``, ``0.05s``, ``2min`` and turn seconds into integer ticks."""

from __future__ import annotations

import math
import re

from .errors import DurationError

__all__ = ["ACCEPTED_FORMS", "parse_duration", "to_ticks"]

_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "min": 60.0, "h": 3600.0}
_PATTERN = re.compile(r"^\s*([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(us|ms|s|min|h)\s*$")
ACCEPTED_FORMS = "a number followed by a unit: 250us, 50ms, 0.05s, 2min, 1h (no sign)"


def parse_duration(text: str | float | int, what: str = "duration") -> float:
    """Duration in seconds from a string with a unit, or a plain number of seconds.

    Parameters
    ----------
    text
        ``"50ms"``, ``"0.05s"``, ``"2min"``, ``"250us"``, ``"1h"``; a float/int is taken as
        seconds. Negative or non-finite values are rejected.
    what
        Name used in error messages (e.g. ``"--delay"``).

    Returns
    -------
    float
        Seconds (s), >= 0.

    Raises
    ------
    DurationError
        Malformed text; the message lists the accepted forms.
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
        value = float(m.group(1)) * _UNITS[m.group(2)]
        if value < 0 or m.group(1).startswith("-"):
            raise DurationError(f"{what}: a duration cannot be negative, got {text!r}")
        if value == 0 and any(c in "123456789" for c in m.group(1).split("e")[0].split("E")[0]):
            raise DurationError(
                f"{what}: {text!r} is too small to represent (it would round to 0 s)"
            )
    if not math.isfinite(value) or value < 0:
        raise DurationError(f"{what}: duration must be finite and >= 0 s, got {text!r}")
    return value


def to_ticks(seconds: float, tick: float, what: str = "duration") -> int:
    """Whole number of ``tick``-long ticks in ``seconds``.

    Parameters
    ----------
    seconds
        Duration (s).
    tick
        Base tick of the clock (s).
    what
        Name used in error messages.

    Raises
    ------
    DurationError
        ``seconds`` is not a whole multiple of ``tick`` (relative tolerance 1e-9).
    """
    n = seconds / tick
    k = round(n)
    if abs(n - k) > 1e-9 * max(1.0, abs(n)):
        raise DurationError(
            f"{what} = {seconds!r} s is not a whole number of base ticks of {tick!r} s "
            f"({n:.6g} ticks); choose a multiple of the tick or a finer tick"
        )
    return int(k)
