"""Foundation shared by every package: atomic file output and the one duration syntax.

- :mod:`loco_io.atomic`: write text, bytes, JSON, NPZ, a matplotlib figure or a finished
  temporary file atomically, all with mode 0644; clean temporaries an interrupted run left;
- :mod:`loco_io.durations`: ``50ms``, ``0.05s``, ``2min`` to seconds, for CLIs and files.

It imports no other project package, so :mod:`oscillators`, :mod:`multibody`,
:mod:`identification`, :mod:`hardware` and :mod:`cosim` may all import it.
"""

from loco_io.atomic import (
    FILE_MODE,
    TEMP_PREFIX,
    atomic_path,
    clean_stale_temporaries,
    move_into_place,
    open_atomic,
    save_figure,
    write_bytes,
    write_json,
    write_npz,
    write_text,
)
from loco_io.durations import ACCEPTED_FORMS, UNITS, duration_argument, parse_duration
from loco_io.errors import DurationError, LocoIOError

__all__ = [
    "ACCEPTED_FORMS",
    "FILE_MODE",
    "TEMP_PREFIX",
    "UNITS",
    "DurationError",
    "LocoIOError",
    "atomic_path",
    "clean_stale_temporaries",
    "duration_argument",
    "move_into_place",
    "open_atomic",
    "parse_duration",
    "save_figure",
    "write_bytes",
    "write_json",
    "write_npz",
    "write_text",
]
