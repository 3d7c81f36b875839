"""HOAP-3 reference walk: the cart-table preview servo, the plan's ZMP, walking the model."""

from __future__ import annotations

import json

import numpy as np
import pytest

from multibody import (
    FEED_KINDS,
    HUMANOID_FEED,
    PreviewSettings,
    SettingsError,
    SimSettings,
    WalkPlan,
    ZmpPreview,
    build_humanoid,
    inside_polygon,
    load_humanoid,
    plan_walk,
    run_trajectory,
)


@pytest.fixture(scope="module")
def model():
    return load_humanoid("hoap3")


@pytest.fixture(scope="module")
def gait(model):
    return plan_walk(model, WalkPlan(n_steps=6))


def test_preview_servo_reaches_a_step_without_steady_error_and_obeys_the_cart_table():
    zp = ZmpPreview(PreviewSettings(dt=0.01, z_c=0.28))
    n = 400
    ref = np.where(np.arange(n) < 150, 0.0, 0.05)
    states, zmp = zp.track(ref)
    # the cart-table output equation, independently: p = c - z_c / g c''
    np.testing.assert_allclose(zmp, states[:, 0] - 0.28 / 9.81 * states[:, 2], atol=1e-12)
    assert abs(states[-1, 0] - 0.05) < 1e-4 and abs(states[-1, 1]) < 1e-3
    # preview: the CoM starts moving before the reference steps
    assert states[140, 0] > 1e-3
    assert np.all(np.isfinite(zp.g_p)) and abs(zp.g_p[-1]) < 1e-2 * abs(zp.g_p).max()


def test_bad_preview_and_plan_settings_are_clear():
    with pytest.raises(SettingsError, match="PreviewSettings.z_c must be > 0"):
        PreviewSettings(z_c=0.0)
    with pytest.raises(SettingsError, match="WalkPlan.double_support must be in"):
        WalkPlan(double_support=0.7)


def test_planned_zmp_stays_inside_the_support_polygon(gait):
    margin = 2e-3  # m
    for k in range(gait.t.size):
        hull = gait.support_polygon(k)
        assert inside_polygon(gait.zmp[k], hull, margin), (gait.t[k], gait.zmp[k], hull)
    # and it tracks its reference: mean error under 3 mm
    assert np.mean(np.linalg.norm(gait.zmp - gait.zmp_ref, axis=1)) < 3e-3


def test_plan_moves_the_feet_by_the_step_length_and_the_joints_stay_in_range(model, gait):
    p = gait.plan
    for side in "rl":
        a = gait.ankles[side]
        assert a[-1, 0] == pytest.approx(p.n_steps * p.step_length, abs=1e-9)
        assert a[:, 2].max() == pytest.approx(model.dimensions["leg_link4"] + p.step_height,
                                              abs=1e-3)  # fmt: skip
    lo = np.array([j.q_min for j in model.joints])
    hi = np.array([j.q_max for j in model.joints])
    assert np.all(gait.q >= lo) and np.all(gait.q <= hi)
    assert np.all(gait.q[0] == 0.0)  # starts from the standing pose


def test_reference_walk_walks_the_model(model, gait):
    sim = build_humanoid(model)
    p = gait.plan
    r = run_trajectory(sim, gait.at, p.duration, window=(p.walk_start, p.duration))
    assert not r.fell
    expected = p.n_steps * p.step_length  # the feet's planned advance
    assert r.distance == pytest.approx(expected, rel=0.15)
    assert abs(r.pelvis[-1, 1]) < 0.03  # no large sideways drift


def _walk(model, gait, settings):
    sim = build_humanoid(model, settings)
    p = gait.plan
    r = run_trajectory(sim, gait.at, p.duration, window=(p.walk_start, p.duration))
    return r, np.array([sim.sole_centre(s) for s in "rl"])


def _check_against_stiff_reference(model, gait, feed):
    settings = None if feed is None else SimSettings(feed=feed)
    kind = feed or HUMANOID_FEED
    r, feet = _walk(model, gait, settings)
    ref, feet_ref = _walk(model, gait, SimSettings.reference(feed=kind))
    assert not r.fell and not ref.fell
    assert r.distance == pytest.approx(ref.distance, rel=0.05)  # issue 13/16: within 5 %
    assert np.abs(feet - feet_ref)[:, :2].max() < 0.01  # m, final sole centres
    n = min(len(r.pelvis), len(ref.pelvis))
    assert np.mean(np.abs(r.pelvis[:n, 2] - ref.pelvis[:n, 2])) < 1e-3  # m, trunk height


def test_default_feed_walk_is_within_5_pct_of_its_stiff_reference(model, gait):
    assert build_humanoid(model).settings.feed_settings.kind == HUMANOID_FEED == "interpolate"
    _check_against_stiff_reference(model, gait, None)


@pytest.mark.slow
@pytest.mark.parametrize("feed", [k for k in FEED_KINDS if k != HUMANOID_FEED])
def test_every_other_feed_walk_is_within_5_pct_of_its_stiff_reference(model, gait, feed):
    _check_against_stiff_reference(model, gait, feed)


def test_feeds_reach_the_servos_clipped_to_the_range(model):
    hold = build_humanoid(model, SimSettings(feed="zero_hold"))
    ramp = build_humanoid(model)
    hi = np.array([j.q_max for j in model.joints])
    target = np.where(np.arange(len(hi)) == 0, hi + 1.0, 0.05)  # joint 0 beyond its range
    for sim in (hold, ramp):
        sim.reset()
        sim.set_targets(np.zeros(sim.n_joints))  # a master's first set-point, then 10 ms later
        sim.advance(0.01)
        sim.set_targets(target)
    expect = np.minimum(target, hi)
    np.testing.assert_allclose(hold.commanded_angles(), expect, atol=0)  # held at once
    np.testing.assert_allclose(ramp.commanded_angles(), 0.0, atol=1e-15)  # ramp starts at 0
    for sim in (hold, ramp):
        sim.advance(0.005)
    np.testing.assert_allclose(ramp.commanded_angles(), expect / 2, atol=1e-12)  # halfway
    for sim in (hold, ramp):
        sim.advance(0.005)
        np.testing.assert_allclose(sim.commanded_angles(), expect, atol=1e-12)
        assert np.all(sim.commanded_angles() <= hi)


def test_gait_character_of_the_reference_walk_and_of_standing(model, gait):
    from multibody import gait_character

    sim = build_humanoid(model)
    p = gait.plan
    walk_end = p.walk_start + p.n_steps * p.step_time  # the last step brings the feet together
    c = gait_character(sim, gait.at, walk_end, (p.walk_start, walk_end))
    assert not c.walk.fell and c.flight == 0.0  # a walk: never both feet in the air
    # 6 planned steps: 3 swings of ~2 cm per foot (each moves 2 step lengths), stance ~ 3/4 of
    # the time; the rear foot also rocks on its edge in the weight transfer (extra touchdowns)
    for f in c.feet.values():
        assert f.steps == 3 and f.touchdowns >= f.steps
        assert 0.5 < f.duty_factor < 0.9
        assert 0.01 < f.clearance_m < 0.04  # m, the plan's 2 cm swing height
        assert f.slip_ratio < 0.3  # the soles move in the air, not on the ground
    assert 0.4 < c.step_frequency_hz < 2.5 and abs(c.heading_change_deg) < 5.0
    # standing at zero targets: both feet loaded all along, nothing moves
    still = gait_character(sim, lambda t: np.zeros(sim.n_joints), 2.0, (0.5, 2.0))
    assert still.double_support == 1.0 and still.step_frequency_hz == 0.0
    assert all(f.slip_m < 1e-3 and f.touchdowns == f.steps == 0 for f in still.feet.values())
    assert set(c.as_dict()) >= {"r_slip_ratio", "l_duty_factor", "flight", "speed_m_s"}
    json.dumps(c.as_dict())  # JSON-ready: plain Python numbers
    with pytest.raises(SettingsError, match="fewer than two ticks"):
        gait_character(sim, lambda t: np.zeros(sim.n_joints), 0.5, (0.2, 0.205))
