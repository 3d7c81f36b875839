"""Durations such as ``50ms``, ``0.05s``, ``2min`` (syntax of :mod:`loco_io`) and ticks."""

from __future__ import annotations

from loco_io import durations as _durations

from .errors import DurationError

__all__ = ["ACCEPTED_FORMS", "parse_duration", "to_ticks"]

ACCEPTED_FORMS = _durations.ACCEPTED_FORMS


def parse_duration(text: str | float | int, what: str = "duration") -> float:
    """Duration in seconds: :func:`loco_io.parse_duration` raising :class:`cosim.DurationError`.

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
    try:
        return _durations.parse_duration(text, what)
    except _durations.DurationError as exc:
        raise DurationError(str(exc)) from None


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
