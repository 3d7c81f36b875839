"""The stepping API used by the co-simulation master; divergence detection; sensors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from multibody import (
    ContactSettings,
    PotentiometerModel,
    SettingsError,
    SimSettings,
    SimulationDiverged,
    SineGait,
    build_robot,
    load_morphology,
    run_gait,
    validation_gaits,
)
from multibody._geometry import euler_angles_zyx


@pytest.fixture(scope="module")
def minibot():
    return build_robot(load_morphology("minibot"))


def test_reset_restarts_time_without_rebuilding_and_is_deterministic(minibot):
    sim = minibot
    mbs = sim._sys.mbs
    g = SineGait((0.7, 0.7), (0.0, 2.0))
    a = run_gait(sim, g, 1.0)
    assert sim.time == pytest.approx(1.0)
    sim.reset()
    assert sim.time == 0.0
    assert sim._sys.mbs is mbs
    b = run_gait(sim, g, 1.0)
    np.testing.assert_array_equal(a.displacement, b.displacement)


def test_macro_steps_accumulate_exactly(minibot):
    minibot.reset()
    for _ in range(100):
        minibot.advance(0.01)
    assert minibot.time == pytest.approx(1.0, abs=1e-9)


def test_reset_to_joint_configuration(minibot):
    q0 = np.array([0.4, -0.3])
    minibot.reset(q0)
    s = minibot.read_sensors()
    np.testing.assert_allclose(s.q, q0, atol=1e-9)
    np.testing.assert_allclose(s.q_target, q0)
    # placed on (not into) the ground
    assert minibot.max_penetration() < 1e-6
    minibot.advance(1.0)  # servos hold the pose
    np.testing.assert_allclose(minibot.read_sensors().q, q0, atol=np.radians(3.0))
    minibot.reset()


def test_bad_arguments_raise_settings_error(minibot):
    with pytest.raises(SettingsError, match=r"shape \(2,\)"):
        minibot.set_targets([0.1, 0.2, 0.3])
    with pytest.raises(SettingsError, match="finite"):
        minibot.set_targets([np.nan, 0.0])
    with pytest.raises(SettingsError, match="dt must be > 0"):
        minibot.advance(0.0)
    with pytest.raises(SettingsError, match="unknown preset"):
        SimSettings(contact="mushy")
    with pytest.raises(SettingsError, match="cof"):
        SimSettings(cof=-1.0)
    with pytest.raises(SettingsError, match="minimum_impact_velocity .* got -0.01"):
        SimSettings(contact=ContactSettings(minimum_impact_velocity=-0.01))
    with pytest.raises(SettingsError, match="corners must be .* got 'top'"):
        SimSettings(contact=ContactSettings(corners="top"))


def test_hub_robots_are_kinematic_trees_and_reset_to_any_pose():
    # the inner CPG loop of the YaMoR tripod is a graph loop, not a kinematic one
    sim = build_robot(load_morphology("yamor_tripod"))
    assert not sim.morphology.has_loops
    q0 = np.linspace(-0.3, 0.3, sim.n_joints)
    sim.reset(q0)
    np.testing.assert_allclose(sim.read_sensors().q, q0, atol=1e-9)


def test_exploding_velocity_is_reported_with_time_and_body():
    sim = build_robot(load_morphology("minibot"), SimSettings(max_speed=0.05))
    g = SineGait((0.7, 0.7), (0.0, 2.0))
    with pytest.raises(SimulationDiverged) as exc:
        run_gait(sim, g, 5.0)
    err = exc.value
    assert 0.0 < err.time < 5.0
    assert err.body in sim.body_names
    assert f"{err.time:.4f}" in str(err) and err.body in str(err)


def test_sensors_shapes_and_signs(minibot):
    minibot.reset()
    minibot.set_targets([0.5, 0.0])
    minibot.advance(0.5)
    s = minibot.read_sensors()
    assert s.q.shape == s.qd.shape == s.torque.shape == (2,)
    np.testing.assert_array_equal(minibot.joint_torques(), s.torque)
    np.testing.assert_array_equal(minibot.joint_positions(), s.q)
    assert s.marker_position.shape == (3,)
    assert s.contact_forces.shape[1] == 3
    # the contacts carry the robot's weight (2 x 0.055 kg) when at rest
    assert s.contact_forces[:, 2].sum() == pytest.approx(0.11 * 9.81, rel=0.05)
    # torque holds the head bent against gravity: q ~ target, within the dead band + sag
    assert abs(s.q[0] - 0.5) < np.radians(3.0)
    assert s.upright


def test_potentiometer_noise_statistics():
    model = PotentiometerModel(
        gain=2.0, offset=0.1, sigma0=0.01, sigma_slope=0.02, sigma_edge=0.2, edge_start=1.5
    )
    rng = np.random.default_rng(1)
    q = np.full(20000, 0.5)
    r = model.read(q, rng)
    assert r.mean() == pytest.approx(0.1 + 2.0 * 0.5, abs=1e-3)
    assert r.std() == pytest.approx(0.01 + 0.02 * 0.5, rel=0.03)
    edge = model.read(np.full(20000, 1.55), rng)
    assert edge.std() == pytest.approx(0.2, rel=0.03)
    with pytest.raises(SettingsError, match="Generator"):
        model.read(q, 42)


def test_sensors_potentiometer_uses_true_positions(minibot):
    minibot.reset(np.array([0.2, -0.2]))
    s = minibot.read_sensors()
    r = s.potentiometer(PotentiometerModel(), np.random.default_rng(0))
    np.testing.assert_allclose(r, s.q)
    minibot.reset()


@settings(max_examples=50, deadline=None)
@given(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))
def test_heading_roll_pitch_match_scipy(yaw, pitch, roll):
    rot = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    y, p, r = euler_angles_zyx(rot)
    assert (y, p, r) == pytest.approx((yaw, pitch, roll), abs=1e-9)


def test_jacobian_reuse_across_advance_calls_keeps_the_solution():
    """Keeping the Newton matrix between set-point intervals saves Jacobians, not accuracy.

    Summed over Minibot's four validation gaits (3 s each): measured 3093 Jacobians with reuse
    against 3785 without. It is not a saving on every gait (phase +2: 1309 against 1155), so
    the test does not pick one.
    """
    morph = load_morphology("minibot")
    totals = {True: 0, False: 0}
    for gait in validation_gaits("minibot"):
        runs = {}
        for reuse in (True, False):
            s = SimSettings(setpoint_block=1)  # one solver call per set-point interval
            sim = build_robot(morph, s.with_(solver=replace(s.solver, reuse_jacobian=reuse)))
            d = run_gait(sim, gait, 3.0).displacement[:2]
            runs[reuse] = (d, sim.solver_statistics())
            totals[reuse] += runs[reuse][1]["jacobians"]
        (d_on, st_on), (d_off, st_off) = runs[True], runs[False]
        assert st_off["jacobians_reused"] == 0
        # most of the 300 set-point intervals start without a new Jacobian
        assert st_on["jacobians_reused"] > 200
        # the step count covers at least 3 s at the 2 ms maximum step
        assert st_on["steps"] >= 1500 and st_off["steps"] >= 1500
        # same physics: the ~5 cm xy crawls agree within 8 % (measured <= 5.3 %; both are
        # within 10 % of the stiff reference, test_robots.py)
        assert np.linalg.norm(d_on - d_off) < 0.08 * np.linalg.norm(d_off), gait.name
    assert totals[True] < 0.9 * totals[False]


def _every_reading(sim, n=30, seed=0):
    """Drive ``sim`` with jumping random set-points; every state and sensor array per step."""
    rng = np.random.default_rng(seed)
    sd = sim._sys.mbs.systemData
    out = []
    for _ in range(n):
        sim.set_targets(rng.uniform(-1.0, 1.0, sim.n_joints))
        sim.advance(0.01)
        s = sim.read_sensors()
        out.append(
            [
                np.asarray(sd.GetODE2Coordinates()),
                np.asarray(sd.GetODE2Coordinates_t()),
                np.asarray(sd.GetDataCoordinates()),
                s.q,
                s.qd,
                s.q_target,
                s.torque,
                s.marker_position,
                np.array([s.time, s.heading, s.roll, s.pitch, s.upright]),
                s.contact_forces,
                np.array(list(sim.solver_statistics().values())),
            ]
        )
    return out


@pytest.mark.parametrize("name", ["minibot", "ybot"])
def test_reset_then_run_equals_a_fresh_build_to_the_last_bit(name):
    """Jumping set-points stress the solver's step-size control: the run after each reset
    repeats the fresh build's run exactly (re-initialising the old solver did not: it kept
    its step-size history, and resets differed by up to 5 rad/s)."""
    morph = load_morphology(name)
    fresh = _every_reading(build_robot(morph))
    sim = build_robot(morph)
    for _ in range(3):
        run = _every_reading(sim)
        for k, (a, b) in enumerate(zip(run, fresh, strict=True)):
            for x, y in zip(a, b, strict=True):
                assert np.array_equal(x, y), f"{name}: step {k} differs after a reset"
        sim.reset()
    assert sim.time == 0.0 and sim.solver_steps == 0


def test_marker_state_is_the_sensors_pose(minibot):
    minibot.reset()
    run_gait(minibot, SineGait((0.7, 0.7), (0.0, 2.0)), 0.5)
    pos, heading, upright = minibot.marker_state()
    s = minibot.read_sensors()
    assert np.array_equal(pos, s.marker_position)
    assert heading == s.heading == minibot.heading()
    assert upright is s.upright is minibot.upright() is True
