"""Test-wide settings: a per-session compile cache, headless plotting."""

import importlib.util
import os
import sys
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

# Keep compiled CasADi libraries of the test run out of the user's cache unless told otherwise.
os.environ.setdefault(
    "LOCO_COSIM_CACHE", os.path.join(os.path.dirname(__file__), "..", ".pytest_cache", "casadi")
)


EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load_example(filename: str):
    """Import ``examples/<filename>`` (numbered files are not importable by name)."""
    sys.path.insert(0, str(EXAMPLES))
    try:
        spec = importlib.util.spec_from_file_location(Path(filename).stem, EXAMPLES / filename)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    finally:
        sys.path.remove(str(EXAMPLES))


@pytest.fixture
def load_example():
    """Fixture: ``load_example("01_cpg_limit_cycle.py")`` returns the example's module."""
    return _load_example
