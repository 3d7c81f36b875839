"""Foundation shared by every package of the toolkit (imports no other project package).

- :mod:`loco_io.cli`: the argument parser of every ``python -m`` entry (one-line errors);
- :mod:`loco_io.files`: reading input files with errors that name the file.
"""

from loco_io.cli import ArgumentParser
from loco_io.files import MAX_INPUT_BYTES, read_text

__all__ = ["MAX_INPUT_BYTES", "ArgumentParser", "read_text"]
