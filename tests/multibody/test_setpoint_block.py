"""Set-point blocks: several set-points held ahead by the feed and solved in one call."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from multibody import (
    FEED_KINDS,
    FeedSettings,
    SettingsError,
    SimSettings,
    SineGait,
    SolverSettings,
    build_robot,
    load_morphology,
    run_gait,
    validation_gaits,
)
from multibody._exudyn import exu
from multibody._feed import SetpointFeed

LO, HI = np.array([-1.5, -1.0]), np.array([1.5, 1.0])
T = 0.01


def _symbolic(feed: SetpointFeed, t: float) -> np.ndarray:
    """The servo functions' commanded angles, evaluated by Exudyn's symbolic engine."""
    tv = exu.symbolic.Real("t", t)
    return np.array([feed.expression(i, tv).Evaluate() for i in range(len(LO))])


_setpoints = st.lists(
    st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0)), min_size=1, max_size=40
)


@settings(max_examples=25, deadline=None)
@given(
    kind=st.sampled_from(FEED_KINDS), qs=_setpoints, sizes=st.lists(st.integers(1, 8), min_size=1)
)
def test_a_block_commands_what_one_set_point_per_call_commands(kind, qs, sizes):
    """Blocks of any sizes (and single set-points between them) against a one-at-a-time feed."""
    fs = FeedSettings(kind=kind)
    one, block = SetpointFeed(fs, LO, HI), SetpointFeed(fs, LO, HI, capacity=8)
    one.reset(np.zeros(2))
    block.reset(np.zeros(2))
    qs = np.clip(np.array(qs), LO, HI)
    k = 0
    for n in sizes * (len(qs) // len(sizes) + 1):
        if k >= len(qs):
            break
        chunk = qs[k : k + n]
        times = [(k + j) * T for j in range(len(chunk))]
        if len(chunk) == 1 and n % 2:
            block.set(chunk[0], times[0])  # single set-points between blocks
        else:
            block.set_block(chunk, times)
        for q, t in zip(chunk, times, strict=True):
            one.set(q, t)
            for s in (0.0, 0.3 * T, 0.999 * T):
                np.testing.assert_allclose(_symbolic(block, t + s), one.commanded(t + s),
                                           rtol=0, atol=1e-12)  # fmt: skip
        t_end = times[-1] + T
        np.testing.assert_allclose(block.commanded(t_end), one.commanded(t_end), atol=1e-12)
        k += len(chunk)


@pytest.mark.parametrize("kind", FEED_KINDS)
def test_a_block_never_commands_beyond_the_servo_range(kind):
    """Set-points into the end stop: extrapolating segments inside a block are clipped too."""
    f = SetpointFeed(FeedSettings(kind=kind), LO, HI, capacity=8)
    f.reset(np.zeros(2))
    qs = np.clip([[0.5 * k, -0.4 * k] for k in range(8)], LO, HI)
    f.set_block(qs, [k * T for k in range(8)])
    seen = np.array([_symbolic(f, t) for t in np.linspace(0.0, 0.2, 81)])
    assert np.all(seen <= HI + 1e-15) and np.all(seen >= LO - 1e-15)


def test_a_block_run_equals_the_loop_in_time_targets_and_commands():
    morph = load_morphology("minibot")
    loop = build_robot(morph, SimSettings(setpoint_block=1))
    block = build_robot(morph, SimSettings(setpoint_block=16))
    assert loop.setpoint_block == 1 and block.setpoint_block == 16
    g = validation_gaits("minibot")[0]
    qs = np.array([g.targets(k * T) for k in range(16)])
    for q in qs:
        loop.set_targets(q)
        loop.advance(T)
    block.advance_setpoints(qs, T)
    assert block.time == loop.time == pytest.approx(0.16)
    np.testing.assert_array_equal(block.read_sensors().q_target, loop.read_sensors().q_target)
    np.testing.assert_allclose(block.commanded_angles(), loop.commanded_angles(), atol=1e-12)
    # same physics, a different step pattern: the hinge angles agree closely after 0.16 s
    np.testing.assert_allclose(block.joint_positions(), loop.joint_positions(), atol=2e-3)


def test_run_gait_in_blocks_crawls_like_the_loop():
    """Four gaits, 3 s: blocks of 16 against one set-point per call (the same commands)."""
    morph = load_morphology("ybot")
    loop = build_robot(morph, SimSettings(setpoint_block=1))
    block = build_robot(morph, SimSettings())
    for g in validation_gaits("ybot"):
        a, b = run_gait(block, g, 3.0), run_gait(loop, g, 3.0)
        err = np.linalg.norm(a.displacement[:2] - b.displacement[:2]) / b.distance
        assert err < 0.05, f"{g.name}: blocks {100 * err:.1f} % off the loop"


def test_bad_blocks_are_refused_before_any_work():
    sim = build_robot(load_morphology("minibot"), SimSettings(setpoint_block=4))
    t0 = sim.time
    with pytest.raises(SettingsError, match=r"expected shape \(n, 2\) with 1 <= n <= 4"):
        sim.advance_setpoints(np.zeros((5, 2)), T)
    with pytest.raises(SettingsError, match=r"expected shape \(n, 2\)"):
        sim.advance_setpoints(np.zeros((3, 3)), T)
    with pytest.raises(SettingsError, match=r"expected shape \(n, 2\)"):
        sim.advance_setpoints(np.zeros(2), T)
    with pytest.raises(SettingsError, match="period"):
        sim.advance_setpoints(np.zeros((2, 2)), 0.0)
    with pytest.raises(SettingsError, match="must be finite"):
        sim.advance_setpoints([[0.0, 0.0], [np.nan, 0.0]], T)
    assert sim.time == t0
    for bad in (0, 257, 2.5, True):
        with pytest.raises(SettingsError, match="SimSettings.setpoint_block"):
            SimSettings(setpoint_block=bad)
    for name in ("recovery_steps", "block_recovery_steps"):
        with pytest.raises(SettingsError, match=f"SolverSettings.{name} must be an integer"):
            SimSettings(solver=SolverSettings(**{name: 0}))
    for bad in (0.0, 1.0, -1e-2, float("nan"), "1e-2"):
        with pytest.raises(SettingsError, match="SolverSettings.block_relative_tolerance"):
            SimSettings(solver=SolverSettings(block_relative_tolerance=bad))


def test_blocks_solve_at_their_own_newton_tolerance():
    """Newton's tolerance is the block one in a block, the plain one in a call of one."""
    sv = SolverSettings(relative_tolerance=1e-2, block_relative_tolerance=3e-2)
    sim = build_robot(load_morphology("minibot"), SimSettings(solver=sv))
    newton = sim._integ.solver.newton
    g = validation_gaits("minibot")[0]
    sim.advance_setpoints(np.array([g.targets(k * T) for k in range(8)]), T)
    assert newton.relativeTolerance == pytest.approx(3e-2)
    sim.advance_setpoints(np.array([g.targets(0.08)]), T)  # a block of one: a plain call
    assert newton.relativeTolerance == pytest.approx(1e-2)
    sim.set_targets(g.targets(0.09))
    sim.advance(T)
    assert newton.relativeTolerance == pytest.approx(1e-2)
    ref = SimSettings.reference().solver
    assert ref.block_relative_tolerance == ref.relative_tolerance


def test_one_set_point_per_call_ignores_the_block_tolerance():
    """Calls of one set-point run bit for bit the same whatever the block tolerance."""
    morph = load_morphology("ybot")
    g = validation_gaits("ybot")[1]
    out = []
    for tol in (3e-2, 1e-3):
        sv = SolverSettings(block_relative_tolerance=tol)
        sim = build_robot(morph, SimSettings(solver=sv, setpoint_block=1))
        out.append(run_gait(sim, g, 0.5).displacement)
    np.testing.assert_array_equal(out[0], out[1])


def test_presets_that_keep_one_set_point_per_call():
    """0.2.0 as it was; the YaMoR settings keep their contact gate (a block switches it off)."""
    assert SimSettings.v0_2().setpoint_block == 1
    assert SimSettings.online().setpoint_block == 1
    assert SimSettings.reference().setpoint_block == 16


@settings(max_examples=50, deadline=None)
@given(
    amp=st.lists(st.floats(-1.5, 1.5), min_size=1, max_size=6),
    freq=st.floats(0.01, 5.0),
    ramp=st.sampled_from([0.0, 0.3, 1.0, 2.5]),
    t0=st.floats(0.0, 50.0),
)
def test_a_gaits_block_of_targets_equals_its_targets_one_by_one(amp, freq, ramp, t0):
    """``targets_at`` (run_gait's blocks) row for row bit for bit ``targets`` (the loop's)."""
    n = len(amp)
    g = SineGait(tuple(amp), tuple(0.7 * k for k in range(n)), freq, tuple([0.1] * n))
    times = t0 + T * np.arange(16)
    block = g.targets_at(times, ramp)
    assert block.shape == (16, n)
    for k, t in enumerate(times):
        np.testing.assert_array_equal(block[k], g.targets(float(t), ramp))
        scale = min(1.0, t / ramp) if ramp > 0 else 1.0  # the formula, written out
        want = [
            0.1 + a * scale * math.sin(2 * math.pi * freq * t + 0.7 * i) for i, a in enumerate(amp)
        ]
        np.testing.assert_allclose(block[k], want, rtol=0, atol=1e-12)
