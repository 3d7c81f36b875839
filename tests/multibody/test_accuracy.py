"""Equal-accuracy selection (benchmark logic) on a toy problem whose converged answer is known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from multibody import SettingsError, fastest_accurate, largest_accurate_step, relative_error


def euler_decay(h: float) -> list[float]:
    """Explicit Euler on x' = -x, x(0) = 1, to t = 1 and t = 2: exact e^-1, e^-2."""
    n = round(1.0 / h)
    x1 = (1.0 - h) ** n
    return [x1, x1 * (1.0 - h) ** n]


def test_toy_reference_is_converged():
    ref = euler_decay(1e-5)
    assert relative_error(ref, [math.exp(-1.0), math.exp(-2.0)]) < 2e-5


def test_largest_step_within_five_percent_of_the_converged_answer():
    # relative error of Euler ~ t h / 2 at t = 2: h = 0.05 -> ~5.1 %, h = 0.04 -> ~4.1 %
    steps = [0.2, 0.1, 0.05, 0.04, 0.025, 0.0125]
    choice = largest_accurate_step(euler_decay, steps, 1e-5, 0.05)
    exact = [math.exp(-1.0), math.exp(-2.0)]
    # the chosen step passes against the exact answer too, the next larger one does not
    assert choice.step == 0.04
    assert relative_error(euler_decay(0.04), exact) < 0.05
    assert relative_error(euler_decay(0.05), exact) > 0.05
    assert choice.errors[0.2] > choice.errors[0.1] > choice.errors[0.05] > 0.05
    assert choice.reference == pytest.approx(exact, rel=2e-5)


def test_a_coarse_step_agreeing_by_chance_is_not_chosen():
    def wobbly(h):  # right at h = 0.2 by chance, wrong at 0.1, converged below
        if h == 0.2:
            return [1.0]
        return [1.0 + (0.3 if h == 0.1 else h * 0.1)]

    choice = largest_accurate_step(wobbly, [0.2, 0.1, 0.05], 1e-4, 0.05)
    assert choice.errors[0.2] < 1e-4 and choice.step == 0.05


def test_no_step_accurate_enough_gives_none():
    choice = largest_accurate_step(euler_decay, [0.5, 0.3], 1e-4, 0.01)
    assert choice.step is None


def test_fastest_accurate_candidate_each_against_its_own_reference():
    ref = [np.array([1.0, 0.0]), np.array([0.0, 2.0])]
    other = [np.array([2.0, 0.0]), np.array([0.0, 2.0])]
    cands = {
        "fast_wrong": (10.0, [np.array([1.2, 0.0]), np.array([0.0, 2.0])], ref),
        "medium_ok": (5.0, [np.array([1.03, 0.0]), np.array([0.0, 1.95])], ref),
        "slow_ok": (1.0, ref, ref),
        "own_reference_ok": (7.0, [np.array([2.02, 0.0]), np.array([0.0, 2.0])], other),
    }
    best, errors = fastest_accurate(cands, 0.05)
    assert best == "own_reference_ok"
    assert errors["fast_wrong"] == pytest.approx(0.2)
    assert errors["medium_ok"] == pytest.approx(0.03)
    assert fastest_accurate({"x": cands["fast_wrong"]})[0] is None


def test_bad_inputs_are_refused():
    with pytest.raises(SettingsError, match="reference step"):
        largest_accurate_step(euler_decay, [0.1, 1e-6], 1e-5)
    with pytest.raises(SettingsError, match="2 results against 1"):
        relative_error([1.0, 2.0], [1.0])
