"""A real LocalCluster of two worker processes for these tests.

The evaluations here build robots and load controller libraries on first use inside the
sandbox, which on a loaded machine takes longer than the parent fixture's 20 s: a generous
timeout keeps the sandboxed path without flaky timeouts. Module scope: the cluster (and its
sandboxes, with their built robots) is gone before the other modules run.
"""

import pytest

from cosim.learning.evaluation import DaskEngine


@pytest.fixture(scope="module")
def dask_engine():
    with DaskEngine(workers=2, timeout=180.0) as engine:
        yield engine
