"""Servo model: speed and torque saturation, clipping, dead band."""

from __future__ import annotations

import math

import numpy as np
import pytest

from multibody import FUTABA_S3003, ContactSettings, SimSettings, build_robot, parse_morphology

RIG = SimSettings(fixed_parts=("m",), contact=ContactSettings(corners="none"), gravity=0.0)


def _module(load_mass=0.055):
    data = {
        "name": "one",
        "types": {"y1": {"mass": load_mass}},
        "parts": [{"name": "m", "type": "y1"}],
    }
    return parse_morphology(data, "servo rig")


def _step(sim, target, T=1.0, dt=2e-3):
    sim.set_targets([target])
    out = []
    for _ in range(int(round(T / dt))):
        sim.advance(dt)
        s = sim.read_sensors()
        out.append((s.time, s.q[0], s.qd[0], s.torque[0]))
    return np.array(out)


def test_step_response_respects_speed_and_torque_limits():
    sim = build_robot(_module(), RIG)
    tr = _step(sim, math.radians(60.0))
    t, q, qd, tau = tr.T
    servo = FUTABA_S3003
    # back-EMF caps the speed at the no-load speed; the implicit integrator overshoots by
    # ~11 % in the first step only (motor time constant 0.15 ms << 1 ms step)
    assert np.max(np.abs(qd)) <= servo.no_load_speed * 1.15
    assert np.max(np.abs(qd[t > 0.02])) <= servo.no_load_speed * 1.005
    slewing = (t > 0.02) & (q < math.radians(40.0))
    assert np.median(qd[slewing]) == pytest.approx(servo.no_load_speed, rel=0.01)
    assert np.max(np.abs(tau)) <= servo.max_torque * (1 + 1e-9)
    # the target is tracked (the stall torque itself is checked under load below)
    assert abs(q[-1] - math.radians(60.0)) < servo.dead_band + math.radians(1.0)
    # 60 deg cannot be covered faster than at no-load speed
    t_reach = t[np.argmax(q > math.radians(59.0))]
    assert t_reach >= math.radians(59.0) / servo.no_load_speed


def test_heavy_load_is_torque_limited():
    """A half too heavy to lift (0.5 N m of gravity torque): the torque saturates at stall."""
    heavy = 0.5 / (9.81 * 0.013) / 0.2  # module mass whose free half weighs 0.5 N m at 13 mm
    sim = build_robot(
        _module(load_mass=heavy),
        SimSettings(fixed_parts=("m",), contact=ContactSettings(corners="none")),
    )
    tr = _step(sim, math.radians(-60.0), T=0.5)
    tau = tr[:, 3]
    assert np.max(np.abs(tau)) == pytest.approx(FUTABA_S3003.max_torque, rel=1e-6)
    # it cannot hold the half up: it sags downwards (towards +90 deg), away from the target
    assert tr[-1, 1] > 0.5


def test_set_points_are_clipped_to_the_range():
    sim = build_robot(_module(), RIG)
    sim.set_targets([3.0])
    assert sim.read_sensors().q_target[0] == pytest.approx(math.pi / 2)
    sim.set_targets([-3.0])
    assert sim.read_sensors().q_target[0] == pytest.approx(-math.pi / 2)


def test_dead_band_holds_small_errors():
    sim = build_robot(
        _module(),
        SimSettings(fixed_parts=("m",), contact=ContactSettings(corners="none"), gravity=0.0),
    )
    tr = _step(sim, 0.5 * FUTABA_S3003.dead_band, T=0.2)
    assert np.max(np.abs(tr[:, 1])) < 1e-9
    assert np.max(np.abs(tr[:, 3])) < 1e-12
