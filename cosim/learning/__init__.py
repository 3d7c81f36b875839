"""Learning and optimisation drivers of gaits, and the evaluation engine they share.

:mod:`cosim.learning.evaluation`: candidates evaluated serially, in local processes or on a
Dask cluster, one record per candidate.
"""

__all__: list[str] = []
