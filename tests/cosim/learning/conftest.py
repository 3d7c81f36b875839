"""Engines shared by the evaluation tests (a real LocalCluster of two worker processes)."""

import pytest

from cosim.learning.evaluation import DaskEngine, ProcessEngine


@pytest.fixture(scope="session")
def dask_engine():
    with DaskEngine(workers=2, timeout=60.0) as engine:
        yield engine


@pytest.fixture(scope="session")
def process_engine():
    with ProcessEngine(workers=2, timeout=60.0) as engine:
        yield engine
