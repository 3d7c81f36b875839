"""Test-wide settings: a per-session compile cache, headless plotting."""

import os

import matplotlib

matplotlib.use("Agg")

# Keep compiled CasADi libraries of the test run out of the user's cache unless told otherwise.
os.environ.setdefault(
    "LOCO_COSIM_CACHE", os.path.join(os.path.dirname(__file__), "..", ".pytest_cache", "casadi")
)
