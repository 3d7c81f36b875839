"""Hinge + inertia + servo spring against analytic small-angle periods."""

from __future__ import annotations

import math

import numpy as np
import pytest

from multibody import ContactSettings, SimSettings, build_robot, parse_morphology

EDGE, MASS, FRAC = 0.052, 0.055, 0.8


def _one_module(servo: dict):
    data = {
        "name": "one",
        "types": {"y1": {"edge": EDGE, "mass": MASS, "servo_side_fraction": FRAC, "servo": servo}},
        "parts": [{"name": "m", "type": "y1"}],
    }
    return parse_morphology(data, "pendulum")


def _hinge_inertia() -> tuple[float, float, float]:
    """Mass, COM distance and inertia about the hinge of the free half (box 26x52x52 mm)."""
    m = MASS * (1 - FRAC)
    lx, lz = EDGE / 2, EDGE
    d = lx / 2
    # J_o = m (lx^2 + lz^2) / 12 + m d^2   (rotation about y through the hinge)
    return m, d, m * (lx**2 + lz**2) / 12 + m * d**2


def _period(t: np.ndarray, x: np.ndarray) -> float:
    idx = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    tc = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    assert len(tc) >= 3
    return float(np.mean(np.diff(tc)))


def _trace(sim, T, dt=1e-3):
    ts, qs = [], []
    for _ in range(int(round(T / dt))):
        sim.advance(dt)
        ts.append(sim.time)
        qs.append(sim.joint_positions()[0])
    return np.array(ts), np.array(qs)


def test_gravity_pendulum_small_angle_period():
    # a free hinge: servo parameters must be > 0, so one that exerts at most 1e-12 N m
    # (gravity: ~1.4e-3 N m)
    servo = {"stiffness": 1e-12, "damping": 0.0, "max_torque": 1e-12, "dead_band": 0.0}
    settings = SimSettings(fixed_parts=("m",), contact=ContactSettings(corners="none"))
    sim = build_robot(_one_module(servo), settings)
    hang = math.pi / 2  # +90 deg: segment b (along +x) rotated about +y points down
    sim.reset(q0=[hang - math.radians(3.0)])
    t, q = _trace(sim, 1.6)
    m, d, j = _hinge_inertia()
    # T = 2 pi sqrt(J_o / (m g d))
    expected = 2 * math.pi * math.sqrt(j / (m * 9.81 * d))
    assert _period(t, q - hang) == pytest.approx(expected, rel=5e-3)
    # no numerical blow-up and little numerical damping over ~4 periods
    assert np.max(np.abs(q[-300:] - hang)) == pytest.approx(math.radians(3.0), rel=0.1)


def test_servo_spring_period_in_zero_gravity():
    k = 0.01
    servo = {
        "stiffness": k,
        "damping": 0.0,
        "max_torque": 10.0,
        "dead_band": 0.0,
        "no_load_speed": 1e6,
    }
    settings = SimSettings(fixed_parts=("m",), contact=ContactSettings(corners="none"), gravity=0.0)
    sim = build_robot(_one_module(servo), settings)
    sim.set_targets([0.05])
    t, q = _trace(sim, 1.0)
    _, _, j = _hinge_inertia()
    expected = 2 * math.pi * math.sqrt(j / k)  # T = 2 pi sqrt(J_o / k)
    assert _period(t, q - 0.05) == pytest.approx(expected, rel=5e-3)
