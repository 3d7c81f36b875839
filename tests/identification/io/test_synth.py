import numpy as np
import pytest

from identification import ModelError
from identification.io import SineMotion, SynthSweepConfig, synthesize_sweeps, synthesize_trace


def test_thesis_statistics_at_the_ends():
    # many sweeps so the sample statistics are close to the model's
    config = SynthSweepConfig(
        sweeps_per_servo=40, servo_offset_sd=0.0, servo_gain_sd=0.0, hysteresis=0.0
    )
    data = synthesize_sweeps(config, seed=3)
    low = data.reading[data.angle_deg == 0]
    high = data.reading[data.angle_deg == 170]  # just outside the end zone
    assert low.mean() == pytest.approx(69.33, abs=0.2)
    top = data.reading[data.angle_deg == 180]
    rel = 4.0 / np.sqrt(2 * (low.size - 1))  # 4 standard errors of a sample SD
    assert top.mean() == pytest.approx(206.23, abs=0.4)
    assert low.std(ddof=1) == pytest.approx(1.96, rel=rel)
    assert high.std(ddof=1) == pytest.approx(config.linear_sd(170), rel=rel)
    assert top.std(ddof=1) == pytest.approx(np.hypot(5.09, 2.0), rel=rel)


def test_default_sweeps_look_like_the_thesis(sweeps):
    low = sweeps.reading[sweeps.angle_deg == 0]
    high = sweeps.reading[sweeps.angle_deg == 180]
    assert 60 < low.min() and low.max() < 78
    assert 185 < high.min() and high.max() < 228  # mean 206 +- 4 SD
    assert 203 < high.mean() < 210 and 4 < high.std() < 7.5
    assert sweeps.servos == [str(i) for i in range(6)]
    assert np.all(np.diff(sweeps.time_s[sweeps.servo == "0"]) > 0)


def test_seeded_and_quantized():
    a = synthesize_sweeps(seed=5)
    b = synthesize_sweeps(seed=5)
    c = synthesize_sweeps(seed=6)
    np.testing.assert_array_equal(a.reading, b.reading)
    assert not np.array_equal(a.reading, c.reading)
    np.testing.assert_array_equal(a.reading, np.round(a.reading))


def test_direction_difference():
    config = SynthSweepConfig(sweeps_per_servo=20, servos=2, hysteresis=3.0)
    data = synthesize_sweeps(config, seed=0)
    up = data.reading[data.direction == "up"].mean()
    down = data.reading[data.direction == "down"].mean()
    assert down - up == pytest.approx(3.0, abs=0.3)


def test_trace_truth_and_validation():
    motion = SineMotion(30.0, 1.0, 0.5, 80.0)
    trace = synthesize_trace(motion, duration_s=2.0, dt_s=0.01, seed=1)
    assert len(trace) == 200
    np.testing.assert_allclose(trace.angle_deg, motion.angle(trace.time_s))
    with pytest.raises(ModelError):
        synthesize_trace(motion, duration_s=1.0, dt_s=0.0)
    with pytest.raises(ModelError):
        SynthSweepConfig(angle_min_deg=10, angle_max_deg=0)
