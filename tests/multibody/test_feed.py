"""Set-point feeds: what the servo law sees between two set_targets calls."""

from __future__ import annotations

import math

import numpy as np
import pytest

from multibody import (
    FEED_KINDS,
    ContactSettings,
    FeedSettings,
    SettingsError,
    SimSettings,
    build_robot,
    load_morphology,
    parse_morphology,
)
from multibody._exudyn import exu
from multibody._feed import SetpointFeed

LO, HI = np.array([-1.5]), np.array([1.5])


def _feed(kind: str, **kw) -> SetpointFeed:
    f = SetpointFeed(FeedSettings(kind=kind, **kw), LO, HI)
    f.reset(np.zeros(1))
    return f


def _symbolic(feed: SetpointFeed, t: float) -> float:
    """The servo function's commanded angle, evaluated by Exudyn's symbolic engine."""
    return feed.expression(0, exu.symbolic.Real("t", t)).Evaluate()


@pytest.mark.parametrize("kind", FEED_KINDS)
def test_symbolic_feed_equals_its_python_mirror(kind):
    f = _feed(kind)
    for k, q in enumerate([0.1, 0.3, 0.2, -0.4]):
        f.set(np.array([q]), 0.01 * k)
        for t in 0.01 * k + np.array([0.0, 0.002, 0.005, 0.01, 0.03]):
            assert _symbolic(f, t) == pytest.approx(f.commanded(t)[0], abs=1e-15)


def test_zero_hold_holds_and_extrapolation_continues_the_slope_one_period_at_most():
    z, e = _feed("zero_hold"), _feed("extrapolate")
    for f in (z, e):
        f.set(np.array([0.0]), 0.0)
        f.set(np.array([0.1]), 0.01)
    assert z.commanded(0.015)[0] == 0.1
    assert e.commanded(0.015)[0] == pytest.approx(0.15)
    # capped at one set-point period: held at 0.2 after t = 0.02
    assert e.commanded(0.02)[0] == pytest.approx(0.2)
    assert e.commanded(0.5)[0] == pytest.approx(0.2)


def test_set_points_far_apart_are_held_not_extrapolated():
    e = _feed("extrapolate", hold_after=0.05)
    e.set(np.array([0.0]), 0.0)
    e.set(np.array([0.5]), 0.1)  # 100 ms later: a stale slope is not followed
    assert e.commanded(0.15)[0] == 0.5


def test_interpolation_reaches_the_set_point_one_period_later_continuously():
    f = _feed("interpolate")
    f.set(np.array([0.0]), 0.0)
    f.set(np.array([0.2]), 0.01)
    assert f.commanded(0.01)[0] == pytest.approx(0.0)  # continuous at the new set-point
    assert f.commanded(0.015)[0] == pytest.approx(0.1)
    assert f.commanded(0.02)[0] == pytest.approx(0.2)
    before = f.commanded(0.017)[0]
    f.set(np.array([-0.2]), 0.017)  # early: starts from where the ramp was
    assert f.commanded(0.017)[0] == pytest.approx(before)


def test_filter_is_a_first_order_lag():
    f = _feed("filter", time_constant=0.01)
    f.set(np.array([0.0]), 0.0)
    f.set(np.array([1.0]), 0.01)
    assert f.commanded(0.01)[0] == pytest.approx(0.0)
    assert f.commanded(0.02)[0] == pytest.approx(1.0 - math.exp(-1.0))
    assert f.commanded(0.2)[0] == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("kind", FEED_KINDS)
def test_the_feed_never_commands_beyond_the_servo_range(kind):
    """A master ramping into the end stop: the extrapolation would run 0.3 rad past it."""
    f = _feed(kind)
    ts = np.linspace(0.0, 0.2, 2001)
    for k, q in enumerate([1.2, 1.5, 1.5, 1.2, 1.5]):
        f.set(np.clip([q + 0.3 * (k % 2)], LO, HI), 0.01 * k)
        seen = [f.commanded(t)[0] for t in 0.01 * k + ts[:101]]
        seen += [_symbolic(f, t) for t in 0.01 * k + ts[:101:10]]
        assert max(seen) <= HI[0]
    for q in (-1.0, -1.5):
        f.set(np.array([q]), f.t0 + 0.01)
    assert min(f.commanded(t)[0] for t in f.t0 + ts) >= LO[0]


def test_a_robot_driven_into_its_end_stop_stays_in_range():
    """The hinge follows the clipped command: no overshoot past the range by extrapolation."""
    one = {"name": "one", "parts": [{"name": "m", "type": "y1"}]}
    rig = SimSettings(fixed_parts=("m",), contact=ContactSettings(corners="none"), gravity=0.0)
    sim = build_robot(parse_morphology(one, "rig"), rig)
    hi = math.pi / 2
    peak = 0.0
    for k in range(60):  # 6 rad/s towards and beyond the end stop, 10 ms set-points
        sim.set_targets([min(0.06 * k, 3.0)])
        sim.advance(0.01)
        assert sim.commanded_angles()[0] <= hi
        peak = max(peak, sim.joint_positions()[0])
    assert hi - math.radians(1.0) < peak <= hi + math.radians(0.1)


def test_bad_feed_settings_name_the_field():
    with pytest.raises(SettingsError, match="SimSettings.feed: unknown feed 'spline'"):
        SimSettings(feed="spline")
    with pytest.raises(SettingsError, match="FeedSettings.hold_after"):
        SimSettings(feed=FeedSettings(hold_after=0.0))
    with pytest.raises(SettingsError, match="FeedSettings.time_constant"):
        SimSettings(feed=FeedSettings(kind="filter", time_constant=float("nan")))


def test_the_0_2_preset_is_zero_hold_with_25_newton_iterations():
    st = SimSettings.v0_2()
    assert st.feed_settings.kind == "zero_hold" and st.solver.max_iterations == 25
    assert SimSettings().feed_settings.kind == "interpolate"
    assert SimSettings().solver.max_iterations == 5
    # 0.2.0 had no contact gate: every sphere active, unless the caller's settings say otherwise
    assert st.contact_settings.activation_margin is None
    assert SimSettings().contact_settings.activation_margin == 0.003
    own = ContactSettings(activation_margin=0.02)
    assert SimSettings.v0_2(contact=own).contact_settings is own
    assert SimSettings.v0_2(contact="sweep").contact_settings.stiffness == 1.0e3
    sim = build_robot(load_morphology("minibot"), st)
    sim.set_targets([0.3, -0.2])
    sim.advance(0.01)
    np.testing.assert_array_equal(sim.commanded_angles(), [0.3, -0.2])
