import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from oscillators.analysis import PhaseLocking, locked_pattern, loop_basis
from oscillators.errors import AnalysisError


def _lock(mean, sd=None, pairs=None, desired=None):
    mean = np.asarray(mean, dtype=float)
    n = len(mean)
    pairs = pairs or [(k, (k + 1) % n) for k in range(n)]
    return PhaseLocking(
        pairs=tuple(pairs), t=np.zeros(1), differences=mean[None, :], mean=mean,
        circular_sd=np.zeros(n) if sd is None else np.asarray(sd), desired=desired,
        error=None, window=(0.0, 1.0), method="test",
    )


def test_ring_in_phase_state_is_winding_minus_one():
    n = 6
    p = locked_pattern(_lock([0.0] * n), desired=[2 * np.pi / n] * n)
    assert p.locked and not p.wanted and p.winding == (-1,)
    assert "WARNING" in p.describe()


def test_wanted_pattern_and_drifting_run():
    n = 5
    d = [2 * np.pi / n] * n
    assert locked_pattern(_lock(d), desired=d).wanted
    assert locked_pattern(_lock(d), desired=d).winding == (0,)
    drifting = locked_pattern(_lock(d, sd=[0.3] * n), desired=d)
    assert not drifting.locked and not drifting.wanted
    assert "not phase locked" in drifting.describe()


def test_a_chain_has_no_loops_and_one_pattern():
    p = locked_pattern(_lock([0.5, 0.5], pairs=[(0, 1), (1, 2)]), desired=[0.5, 0.5])
    assert p.winding == () and p.wanted


def test_missing_desired_is_an_error():
    with pytest.raises(AnalysisError, match="desired"):
        locked_pattern(_lock([0.1, 0.2, 0.3]))


@given(st.integers(min_value=3, max_value=12), st.integers(min_value=-2, max_value=2),
       st.data())
def test_winding_number_of_twisted_ring_states(n, q, data):
    # a twisted state q of a ring: every lag 2 pi q / n away from the wanted lag
    if abs(2 * np.pi * q / n) >= np.pi:  # wrapped lag errors are ambiguous there
        return
    bias = data.draw(st.floats(-np.pi, np.pi))
    desired = np.full(n, bias)
    lags = np.angle(np.exp(1j * (desired + 2 * np.pi * q / n)))
    assert locked_pattern(_lock(lags), desired=desired).winding == (q,)


def test_loop_basis_of_a_triangle_with_a_tail():
    # triangle 0-1-2 plus 2-3: one loop, every sign consistent with its direction
    pairs = [(0, 1), (1, 2), (0, 2), (2, 3)]
    loops = loop_basis(pairs)
    assert len(loops) == 1
    lags = {0: 0.4, 1: 0.3, 2: 0.7, 3: 1.1}  # consistent: lag(0,2) = lag(0,1) + lag(1,2)
    total = sum(s * lags[k] for k, s in loops[0])
    assert abs(total) < 1e-12
