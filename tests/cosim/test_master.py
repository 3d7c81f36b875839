import numpy as np
import pytest

from cosim import (
    FunctionComponent,
    GraphValidationError,
    LinkSettings,
    Master,
    Mux,
    Port,
    ServoLagPlant,
)


def golden_master(ramp_source, echo) -> Master:
    m = Master(tick="1ms", seed=0, trace=True)
    m.add(ramp_source("a", 0.002), echo("b", 0.003), echo("c", 0.004))
    m.connect("a.y", "b.u", LinkSettings(period="4ms", delay="5ms"))
    m.connect("a.y", "c.u", LinkSettings(period="2ms", policy="zero"))
    m.record("b.v", "c.v")
    return m


GOLDEN = [
    ("send", 0, "a.y", "b.u", 5),
    ("send", 0, "a.y", "c.u", 0),
    ("step", 0, "a"),
    ("step", 0, "b"),
    ("recv", 0, "a.y", "c.u", 0),
    ("step", 0, "c"),
    ("send", 2, "a.y", "c.u", 2),
    ("step", 2, "a"),
    ("step", 3, "b"),
    ("send", 4, "a.y", "b.u", 9),
    ("send", 4, "a.y", "c.u", 4),
    ("step", 4, "a"),
    ("recv", 4, "a.y", "c.u", 2),
    ("recv", 4, "a.y", "c.u", 4),
    ("step", 4, "c"),
    ("send", 6, "a.y", "c.u", 6),
    ("step", 6, "a"),
    ("recv", 6, "a.y", "b.u", 0),
    ("step", 6, "b"),
    ("send", 8, "a.y", "b.u", 13),
    ("send", 8, "a.y", "c.u", 8),
    ("step", 8, "a"),
    ("recv", 8, "a.y", "c.u", 6),
    ("recv", 8, "a.y", "c.u", 8),
    ("step", 8, "c"),
    ("recv", 9, "a.y", "b.u", 4),
    ("step", 9, "b"),
    ("send", 10, "a.y", "c.u", 10),
    ("step", 10, "a"),
]


def test_golden_exchange_schedule(make_ramp, make_echo):
    res = golden_master(make_ramp, make_echo).run("12ms")
    assert res.trace == GOLDEN
    tb, vb = res["b.v"]
    np.testing.assert_allclose(tb, [0, 0.003, 0.006, 0.009, 0.012])
    np.testing.assert_array_equal(vb[:, 0], [0, 0, 0, 100, 104])
    tc, vc = res["c.v"]
    np.testing.assert_allclose(tc, [0, 0.004, 0.008, 0.012])
    np.testing.assert_array_equal(vc[:, 0], [0, 100, 104, 108])
    assert res.links["a.y->b.u"]["sent"] == 3
    assert res.links["a.y->b.u"]["delivered"] == 2
    assert res.links["a.y->c.u"]["delivered"] == 5  # the tick-10 message is unread


def test_run_in_pieces_equals_one_run(make_ramp, make_echo):
    whole = golden_master(make_ramp, make_echo).run("12ms")
    m = golden_master(make_ramp, make_echo)
    m.run("5ms")
    parts = m.run("7ms")
    assert parts.trace == whole.trace
    np.testing.assert_array_equal(parts["b.v"][1], whole["b.v"][1])


def test_validation_reports_every_problem_at_once(make_ramp, make_echo):
    ramp_source, echo = make_ramp, make_echo
    m = Master(tick="1ms")
    m.add(ramp_source("a", 0.002), echo("b", 0.0035))
    m.add(ServoLagPlant("p", 0.01, 3))
    m.add(Mux("m1", 0.01, [1], unit="rad"), Mux("m2", 0.01, [1], unit="rad"))
    m.add(echo("b", 0.001))  # duplicate name
    m.connect("a.y", "ghost.u")  # unknown component
    m.connect("a.nope", "b.u")  # unknown output port
    m.connect("a.y", "p.q_ref")  # shape mismatch 1 vs 3
    m.connect("p.qd", "m1.in0")  # unit mismatch rad/s vs rad
    m.connect("m1.out", "m2.in0")
    m.connect("m2.out", "m1.in0")  # m1.in0 fed twice + algebraic loop
    m.connect("a.y", "b.u", LinkSettings(delay="0.5ms"))  # not a whole tick, b.u fed twice
    with pytest.raises(GraphValidationError) as info:
        m.validate()
    text = str(info.value)
    probs = info.value.problems
    for needle in (
        "'b' used more than once",
        "step of component 'b'",
        "unknown component 'ghost'",
        "has no output 'nope'",
        "shape mismatch",
        "unit mismatch",
        "already fed",
        "algebraic loop",
        "whole number of base ticks",
    ):
        assert needle in text, needle
    assert len(probs) >= 9


def test_delay_breaks_algebraic_loop():
    m = Master(tick="1ms")
    m.add(Mux("m1", 0.01, [1], unit="rad"), Mux("m2", 0.01, [1], unit="rad"))
    m.connect("m1.out", "m2.in0")
    m.connect("m2.out", "m1.in0", LinkSettings(delay="1ms"))
    m.validate()
    assert [c.name for c in m._comps] if m._ready else True
    m.initialize()
    assert [c.name for c in m._comps] == ["m1", "m2"]


def test_feedthrough_sees_same_tick_value_and_order_respected(make_ramp):
    ramp_source = make_ramp
    # m2 added first but fed by m1 with zero delay: m1 must step first.
    m = Master(tick="1ms")
    src = ramp_source("a", 0.001, offset=0.0)
    m2 = Mux("m2", 0.001, [1], unit="rad")
    m1 = Mux("m1", 0.001, [1], unit="rad")
    m.add(m2, src, m1)
    m.connect("a.y", "m1.in0")
    m.connect("m1.out", "m2.in0")
    m.record("m2.out")
    res = m.run("5ms")
    t, v = res["m2.out"]
    # value seen at tick k is a's output valid at tick k, i.e. k ms
    np.testing.assert_array_equal(v[1:, 0], [0, 1, 2, 3, 4])
    np.testing.assert_allclose(t[1:], [0, 0.001, 0.002, 0.003, 0.004])


def test_servo_plant_closed_loop_tracks_constant():
    m = Master(tick="1ms")
    m.add(
        FunctionComponent(
            "ref",
            0.01,
            lambda t, dt, u: {"q": [0.3, -0.2]},
            outputs=[Port("q", 2, "rad")],
            initial={"q": [0.3, -0.2]},
        )
    )
    m.add(ServoLagPlant("p", 0.002, 2, tau=0.05, rate=100.0, substeps=10))
    m.connect("ref.q", "p.q_ref")
    m.record("p.q")
    t, q = m.run("1s")["p.q"]
    # first-order lag: q(t) = q_ref (1 - exp(-t/tau)), Euler with h = 0.2 ms
    np.testing.assert_allclose(q[-1], [0.3, -0.2], atol=1e-6)
    k = np.searchsorted(t, 0.05)
    np.testing.assert_allclose(q[k], np.array([0.3, -0.2]) * (1 - np.exp(-1)), rtol=5e-3)
