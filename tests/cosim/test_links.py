import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cosim import GilbertElliott, Link, LinkSettings, LinkSettingsError, Master


def drive(settings: LinkSettings, n: int, seed: int = 0, value=lambda t: float(t)):
    """Sample a ramp every tick and read every tick; returns the values read."""
    link = Link("a.y", "b.u", settings, 0.001, 1, np.random.default_rng(seed))
    out = np.zeros(1)
    seen = []
    for t in range(n):
        link.sample(t, np.array([value(t)]))
        link.read(t, out)
        seen.append(out[0])
    return np.array(seen), link


periods = st.integers(1, 8)
delays = st.integers(0, 15)


@settings(max_examples=60, deadline=None)
@given(p=periods, d=delays, n=st.integers(1, 60))
def test_hold_is_last_message_sent_delay_ago(p, d, n):
    seen, link = drive(LinkSettings(period=p * 0.001, delay=d * 0.001), n)
    for t, v in enumerate(seen):
        sends = [s for s in range(0, t + 1) if s % p == 0 and s + d <= t]
        assert v == (sends[-1] if sends else 0.0)
    assert link.stats.sent == len(range(0, n, p))
    assert link.stats.delivered == len([s for s in range(0, n, p) if s + d < n])


@settings(max_examples=60, deadline=None)
@given(p=periods, d=delays, n=st.integers(1, 60))
def test_zero_policy_only_at_arrivals(p, d, n):
    seen, _ = drive(LinkSettings(period=p * 0.001, delay=d * 0.001, policy="zero"), n)
    for t, v in enumerate(seen):
        s = t - d
        assert v == (s if s >= 0 and s % p == 0 else 0.0)


@settings(max_examples=60, deadline=None)
@given(p=periods, d=delays, n=st.integers(1, 60))
def test_extrapolate_recovers_a_ramp(p, d, n):
    seen, _ = drive(LinkSettings(period=p * 0.001, delay=d * 0.001, policy="extrapolate"), n)
    for t, v in enumerate(seen):
        arrived = [s for s in range(0, t + 1) if s % p == 0 and s + d <= t]
        if len(arrived) >= 2:
            assert v == pytest.approx(t, abs=1e-9)  # linear signal: delay fully compensated
        elif arrived:
            assert v == arrived[-1]
        else:
            assert v == 0.0


@settings(max_examples=40, deadline=None)
@given(d=delays, j=st.integers(0, 10), seed=st.integers(0, 2**31), n=st.integers(5, 80))
def test_jitter_never_goes_back_and_latency_in_bounds(d, j, seed, n):
    s = LinkSettings(period=0.001, delay=d * 0.001, jitter=j * 0.001)
    seen, link = drive(s, n, seed)
    assert np.all(np.diff(seen) >= 0)  # stale messages are dropped
    for t, v in enumerate(seen):
        assert v == 0.0 or d <= t - v <= d + j
    st_ = link.stats
    assert st_.delivered + st_.stale + len(link._queue) == st_.sent
    if st_.delivered:
        mean = st_.latency_ticks / st_.delivered
        assert d <= mean <= d + j


@settings(max_examples=30, deadline=None)
@given(loss=st.floats(0, 1), seed=st.integers(0, 2**31))
def test_loss_accounting_and_reproducibility(loss, seed):
    s = LinkSettings(period=0.002, delay=0.003, loss=loss, burst=GilbertElliott(0.1, 0.3))
    a, la = drive(s, 200, seed)
    b, lb = drive(s, 200, seed)
    np.testing.assert_array_equal(a, b)
    assert la.stats == lb.stats
    st_ = la.stats
    assert st_.delivered + st_.lost + st_.stale + len(la._queue) == st_.sent


def test_iid_loss_rate_matches_probability():
    _, link = drive(LinkSettings(period=0.001, loss=0.3), 20000, seed=7)
    ratio = link.stats.lost / link.stats.sent
    # binomial sd = sqrt(0.3*0.7/20000) = 0.0032; 4 sd
    assert abs(ratio - 0.3) < 0.013


def test_gilbert_elliott_burst_statistics():
    ge = GilbertElliott(p_good_bad=0.05, p_bad_good=0.25, loss_good=0.0, loss_bad=1.0)
    seen, link = drive(LinkSettings(period=0.001, burst=ge, policy="zero"), 40000, seed=3)
    lost = seen == 0.0
    lost[0] = False
    # stationary bad fraction = p_gb / (p_gb + p_bg) = 1/6; mean burst length = 1/p_bg = 4
    assert abs(lost.mean() - 1 / 6) < 0.02
    edges = np.flatnonzero(np.diff(lost.astype(int)) == 1)
    ends = np.flatnonzero(np.diff(lost.astype(int)) == -1)
    lengths = ends[ends > edges[0]][: len(edges) - 1] - edges[: len(edges) - 1]
    assert abs(lengths.mean() - 4.0) < 0.4
    assert link.stats.lost_burst == link.stats.lost


def test_outage_loses_exactly_the_scheduled_messages():
    s = LinkSettings(period=0.001, outages=((0.010, 0.020),))
    seen, link = drive(s, 40)
    assert link.stats.lost_outage == 10
    np.testing.assert_array_equal(seen[10:20], 9.0)  # hold the last before the outage
    assert seen[20] == 20.0


def test_bad_settings_are_rejected_with_the_value():
    with pytest.raises(LinkSettingsError, match="'bogus'"):
        LinkSettings(policy="bogus")
    with pytest.raises(LinkSettingsError, match="1.5"):
        LinkSettings(loss=1.5)
    with pytest.raises(LinkSettingsError):
        LinkSettings(outages=((2.0, 1.0),))
    with pytest.raises(LinkSettingsError):
        GilbertElliott(1.2, 0.1)


def test_seeded_master_runs_are_bit_identical_and_seed_matters(make_ramp, make_echo):
    ramp_source, echo = make_ramp, make_echo

    def run(seed):
        m = Master(tick="1ms", seed=seed, trace=True)
        m.add(ramp_source("a", 0.001), echo("b", 0.001))
        m.connect("a.y", "b.u", LinkSettings(period="1ms", delay="2ms", jitter="3ms", loss=0.2))
        m.record("b.v")
        return m.run("0.3s")

    r1, r2, r3 = run(5), run(5), run(6)
    assert r1.trace == r2.trace
    np.testing.assert_array_equal(r1["b.v"][1], r2["b.v"][1])
    assert r1.trace != r3.trace


def test_link_settings_store_seconds_parsed_once():
    s = LinkSettings(period="10ms", delay="50ms", jitter="2ms", outages=(("1s", "1500ms"),))
    assert (s.period, s.delay, s.jitter) == (0.01, 0.05, 0.002)
    assert all(type(v) is float for v in (s.period, s.delay, s.jitter))
    assert s.outages == ((1.0, 1.5),)
    assert LinkSettings(delay=0.05) == s.__class__(delay="50ms")  # the same settings
    with pytest.raises(LinkSettingsError, match="end >= start"):
        LinkSettings(outages=(("2s", "1s"),))


@given(
    value=st.floats(min_value=0, max_value=1e4, allow_nan=False, allow_subnormal=False),
    unit=st.sampled_from(["us", "ms", "s", "min", "h"]),
)
def test_a_duration_string_is_its_number_times_the_unit(value, unit):
    from cosim import parse_duration

    factor = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "min": 60.0, "h": 3600.0}[unit]
    text = f"{value!r}{unit}"
    assert parse_duration(text) == pytest.approx(value * factor, rel=1e-12, abs=0)
