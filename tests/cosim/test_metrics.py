"""Metrics observed by the master: against the recorded signals and analytic values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim import (
    Distance,
    Falls,
    FunctionComponent,
    GraphValidationError,
    Heading,
    Master,
    Metric,
    PhaseLagError,
    Port,
    Speed,
)


def walker(step: float = 0.01, speed=(0.03, 0.04)) -> FunctionComponent:
    """A marker moving at a constant planar velocity (m/s), flipping during [0.5, 0.7) s."""

    def fn(t, dt, u):
        tt = t + dt
        return {
            "position": [speed[0] * tt, speed[1] * tt, 0.05],
            "heading": [0.1 * tt],
            "upright": [0.0 if 0.5 <= tt < 0.7 else 1.0],
        }

    return FunctionComponent(
        "w",
        step,
        fn,
        outputs=[Port("position", 3, "m"), Port("heading", 1, "rad"), Port("upright", 1, "")],
        initial={"upright": 1.0},
    )


def test_metrics_follow_the_outputs_step_by_step():
    m = Master(tick="1ms")
    m.add(walker())
    m.record("w.position")
    m.add_metric("distance", Distance("w.position"))
    m.add_metric("speed", Speed("w.position"))
    m.add_metric("heading", Heading("w.heading"))
    m.add_metric("falls", Falls("w.upright"))
    res = m.run(1.0)
    v = m.metric_values()
    assert v["distance"] == pytest.approx(0.05, abs=1e-12)  # |(0.03, 0.04)| * 1 s
    assert v["speed"] == pytest.approx(0.05, abs=1e-12)
    assert v["heading"] == pytest.approx(0.1, abs=1e-12)
    assert v["falls"] == 1 and m.metric("falls").upright
    t, pos = res["w.position"]  # the metric saw what the recorder saw
    d = m.metric("distance")
    np.testing.assert_array_equal(d.p0, pos[0])
    np.testing.assert_array_equal(d.p1, pos[-1])
    assert (d.t0, d.t1) == (t[0], t[-1])
    assert all(isinstance(x, Metric) for x in m.metrics.values())


def test_restart_metric_measures_a_window_of_a_longer_run():
    m = Master(tick="1ms")
    m.add(walker())
    m.add_metric("window", Speed("w.position"))
    m.run(0.3)
    m.restart_metric("window")
    m.run(0.4)
    w = m.metric("window")
    assert (w.t0, w.t1) == pytest.approx((0.3, 0.7), abs=1e-12)
    assert w.value() == pytest.approx(0.05, abs=1e-12)
    m.initialize()  # a fresh start resets every metric and observes time 0
    assert m.metric("window").t0 == 0.0 and m.metric("window").value() == 0.0


def test_phase_lag_error_of_two_oscillators_locked_at_a_known_lag():
    omega, lag = 2 * math.pi, 0.5  # the second leads by 0.5 rad; desired 0.4 rad

    def osc(name, shift):
        return FunctionComponent(
            name,
            0.01,
            lambda t, dt, u: {"pr": [omega * (t + dt) + shift, 1.0]},
            outputs=[Port("pr", 2, "rad")],
            initial={"pr": [shift, 1.0]},
        )

    m = Master(tick="1ms")
    m.add(osc("a", 0.0), osc("b", lag))
    m.add_metric("lag", PhaseLagError(["a.pr", "b.pr"], [(0, 1)], [0.4]))
    m.run(4.0)
    v = m.metric("lag").value()
    assert v["window_s"] == pytest.approx([2.0, 4.0])
    assert v["mean_abs_error_rad"] == pytest.approx(0.1, abs=1e-9)
    assert v["max_abs_error_rad"] == pytest.approx(0.1, abs=1e-9)
    assert v["per_pair_mean_error_rad"] == pytest.approx([0.1], abs=1e-9)
    assert v["per_pair_sd_rad"] == pytest.approx([0.0], abs=1e-6)


def test_bad_metric_addresses_and_names_are_reported():
    m = Master(tick="1ms")
    m.add(walker())
    m.add_metric("d", Distance("w.nowhere"))
    with pytest.raises(GraphValidationError, match="metric 'd'.*no output 'nowhere'"):
        m.validate()
    with pytest.raises(GraphValidationError, match="used more than once"):
        m.add_metric("d", Distance("w.position"))
    with pytest.raises(KeyError, match="metrics: \\['d'\\]"):
        m.metric("x")
