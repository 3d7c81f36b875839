import math

import numpy as np
import pytest

from cosim.trajectory import path_metrics


def test_straight_line_at_constant_heading():
    t = np.linspace(0, 10, 1001)
    pos = np.column_stack([0.02 * t, 0.01 * t, np.zeros_like(t)])
    m = path_metrics(t, pos, np.full_like(t, 0.3))
    d = math.hypot(0.2, 0.1)
    assert m.net_displacement_m == pytest.approx(d, rel=1e-12)
    assert m.path_length_m == pytest.approx(d, rel=1e-12)
    assert m.lateral_drift_m == pytest.approx(0.0, abs=1e-15)
    assert m.heading_drift_rad == pytest.approx(0.0, abs=1e-15)
    assert m.mean_speed_cm_s == pytest.approx(100 * d / 10, rel=1e-12)
    assert m.speed_along_heading_cm_s == pytest.approx(100 * d / 10, rel=1e-12)


def test_semicircle_crawling_along_its_body():
    # radius 0.2 m, half a turn in 20 s, the body tangent to the path (heading turns by pi)
    r, n = 0.2, 20001
    t = np.linspace(0, 20, n)
    a = np.pi * t / 20
    pos = np.column_stack([r * np.sin(a), r * (1 - np.cos(a))])
    m = path_metrics(t, pos, a)
    assert m.net_displacement_m == pytest.approx(2 * r, rel=1e-9)
    assert m.path_length_m == pytest.approx(np.pi * r, rel=1e-6)
    assert m.lateral_drift_ratio == pytest.approx(0.5, rel=1e-6)
    assert m.heading_drift_rad == pytest.approx(np.pi, rel=1e-12)
    # progress along the body: the whole arc length over the duration
    assert m.speed_along_heading_cm_s == pytest.approx(100 * np.pi * r / 20, rel=1e-4)


def test_wrapped_heading_is_unwrapped_and_still_robot_is_inf_ratio():
    t = np.linspace(0, 1, 5)
    m = path_metrics(t, np.zeros((5, 3)), np.array([3.0, 3.1, -3.1, -3.0, -2.9]))
    assert m.heading_drift_rad == pytest.approx(2 * np.pi - 5.9, rel=1e-9)
    assert math.isinf(m.lateral_drift_ratio) and m.net_displacement_m == 0


def test_mismatched_lengths_are_an_error():
    with pytest.raises(ValueError, match="equal length"):
        path_metrics(np.arange(3.0), np.zeros((4, 2)), np.zeros(3))
