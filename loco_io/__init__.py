"""Foundation shared by every package: atomic file output and the one duration syntax.

- :mod:`loco_io.atomic`: write text, bytes, JSON, NPZ, a matplotlib figure or a finished
  temporary file atomically, all with mode 0644; clean temporaries an interrupted run left;
- :mod:`loco_io.durations`: ``50ms``, ``0.05s``, ``2min`` to seconds, for CLIs and files;
- :mod:`loco_io.checks`: before a run, can its output be written and does it fit in memory;
- :mod:`loco_io.arguments`: argparse types for bounded integers and finite numbers, and
  negative values such as ``-5ms`` read as values;
- :mod:`loco_io.cli`: the argument parser of every ``python -m`` entry (one-line errors);
- :mod:`loco_io.files`: reading input files with errors that name the file.

It imports no other project package, so :mod:`oscillators`, :mod:`multibody`,
:mod:`identification`, :mod:`hardware` and :mod:`cosim` may all import it.
"""

from loco_io.arguments import accept_negative_values, integer_argument, number_argument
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
from loco_io.checks import (
    available_memory_bytes,
    check_memory,
    check_output_file,
    check_output_folder,
)
from loco_io.cli import ArgumentParser
from loco_io.durations import ACCEPTED_FORMS, UNITS, duration_argument, parse_duration
from loco_io.errors import (
    DurationError,
    InputFileError,
    LocoIOError,
    OutputPathError,
    ResourceLimitError,
)
from loco_io.files import MAX_INPUT_BYTES, read_text

__all__ = [
    "ACCEPTED_FORMS",
    "ArgumentParser",
    "InputFileError",
    "MAX_INPUT_BYTES",
    "DurationError",
    "FILE_MODE",
    "LocoIOError",
    "OutputPathError",
    "ResourceLimitError",
    "TEMP_PREFIX",
    "UNITS",
    "accept_negative_values",
    "atomic_path",
    "available_memory_bytes",
    "check_memory",
    "check_output_file",
    "check_output_folder",
    "clean_stale_temporaries",
    "duration_argument",
    "integer_argument",
    "move_into_place",
    "number_argument",
    "open_atomic",
    "parse_duration",
    "read_text",
    "save_figure",
    "write_bytes",
    "write_json",
    "write_npz",
    "write_text",
]
