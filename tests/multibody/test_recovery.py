"""Recovery from an Exudyn solver failure inside an ``advance`` interval.

The failures seen in practice (step size shrinking to the minimum without Newton converging,
once in a 20 s Y-bot run) come from the solver's internal history: the same interval solved
again from its start state with a freshly initialised solver succeeds. These tests inject the
failure at the Exudyn call (the recovery itself runs the real solver) and pin a run that failed
before the recovery existed.
"""

from __future__ import annotations

import numpy as np
import pytest

from multibody import (
    ContactSettings,
    SimSettings,
    SimulationDiverged,
    SineGait,
    build_robot,
    load_morphology,
    validation_gaits,
)


class _FailingSolver:
    """Delegates to Exudyn's solver; ``SolveSteps`` fails after a real partial solve.

    ``fail_at`` lists the (0-based) SolveSteps calls that fail: such a call first solves half
    of its interval (leaving the system mid-interval, as a real failure does) and then reports
    failure.
    """

    def __init__(self, solver, fail_at, blow_up_at=(), mbs=None):
        self._solver = solver
        self.fail_at = set(fail_at)
        self.blow_up_at = set(blow_up_at)  # calls that end with a body at 100 m/s
        self.mbs = mbs
        self.calls = 0
        self.work = []  # (Newton iterations, Jacobian requests) of each call

    def __getattr__(self, name):
        return getattr(self._solver, name)

    def SolveSteps(self, mbs, settings):  # noqa: N802 (Exudyn's name)
        k = self.calls
        self.calls += 1
        it = self._solver.it
        n0, j0 = it.newtonStepsCount, it.newtonJacobiCount
        if k in self.fail_at:
            t_end = it.endTime
            it.endTime = 0.5 * (it.currentTime + t_end)
            self._solver.SolveSteps(mbs, settings)
            it.endTime = t_end
            ok = False
        else:
            ok = self._solver.SolveSteps(mbs, settings)
            if k in self.blow_up_at:  # a numerical blow-up: the state is left exploding
                v = np.array(mbs.systemData.GetODE2Coordinates_t())
                v[0] = 100.0
                mbs.systemData.SetODE2Coordinates_t(v)
        self.work.append((it.newtonStepsCount - n0, it.newtonJacobiCount - j0))
        return ok


GAIT = SineGait((0.7, 0.7), (0.0, 2.0), 1.0)


def _drive(sim, n=200, reinit_around=None):
    """Drive ``n`` 10 ms set-point intervals; return the marker's xy displacement (m).

    ``reinit_around=k`` re-initialises the solver from the current state before and after
    interval ``k``: what a recovery does, without a failure.
    """
    p0 = sim.marker_pose()[1]
    for i in range(n):
        sim.set_targets(GAIT.targets(sim.time))
        if i == reinit_around:
            sim._integ.init(sim._integ.state(), sim.time, True, 1.0)
        sim.advance(0.01)
        if i == reinit_around:
            sim._integ.init(sim._integ.state(), sim.time, True, 1.0)
    return (sim.marker_pose()[1] - p0)[:2]


def _crawl(fail_at=(), blow_up_at=(), n=200):
    sim = build_robot(load_morphology("minibot"), SimSettings())
    solver = _FailingSolver(sim._integ.solver, fail_at, blow_up_at)
    sim._integ.solver = solver
    return sim, solver, _drive(sim, n)


def _mirror(k, n=200):
    return _drive(build_robot(load_morphology("minibot"), SimSettings()), n, reinit_around=k)


def test_failed_interval_is_solved_again_and_the_run_continues():
    sim, solver, d = _crawl(fail_at={80})
    st = sim.solver_statistics()
    assert st["recoveries"] == 1
    # 200 intervals, one of them failed and solved once more
    assert solver.calls == 201
    assert sim.time == pytest.approx(2.0, abs=1e-12)
    # statistics keep counting across the re-initialisation
    assert st["steps"] >= 1000 and st["newton_iterations"] >= st["steps"]
    # the failed attempt leaves no trace: the run equals one that re-initialised the solver
    # around that interval without failing. (A re-initialisation perturbs the trajectory like
    # any tiny perturbation; this crawl is sensitive: a 1e-9 m/s kick at 0.8 s changes its
    # 3 cm by 7 %.)
    np.testing.assert_allclose(d, _mirror(80), rtol=0, atol=1e-12)
    assert np.linalg.norm(d) > 0.01


def test_later_retries_use_full_newton_then_give_up_with_a_clear_error():
    sim, solver, _ = _crawl(fail_at={50, 51})  # the first retry fails too
    assert sim.solver_statistics()["recoveries"] == 2
    assert sim.time == pytest.approx(2.0, abs=1e-12)
    # call 52 is the second retry: full Newton, a Jacobian at every iteration; the interval
    # after it is back on modified Newton
    iterations, jacobians = solver.work[52]
    assert iterations >= 4 and jacobians >= iterations
    iterations, jacobians = solver.work[53]
    assert jacobians < iterations
    sim = build_robot(load_morphology("minibot"), SimSettings())
    sim._integ.solver = _FailingSolver(sim._integ.solver, {10, 11, 12, 13})
    with pytest.raises(SimulationDiverged, match="solved again with a fresh solver") as err:
        _drive(sim, 100)
    assert err.value.body == "solver"
    assert 0.1 <= err.value.time <= 0.11
    assert sim.solver_statistics()["recoveries"] == 3
    # the third retry (full Newton at a twentieth of the step) rescues what the second cannot
    sim, solver, _ = _crawl(fail_at={50, 51, 52})
    assert sim.solver_statistics()["recoveries"] == 3
    assert sim.time == pytest.approx(2.0, abs=1e-12)


def test_an_interval_that_ends_diverged_is_solved_again():
    sim, solver, d = _crawl(blow_up_at={80})
    assert sim.solver_statistics()["recoveries"] == 1 and solver.calls == 201
    np.testing.assert_allclose(d, _mirror(80), rtol=0, atol=1e-12)
    sim = build_robot(load_morphology("minibot"), SimSettings())
    sim._integ.solver = _FailingSolver(sim._integ.solver, (), blow_up_at={30, 31, 32, 33})
    with pytest.raises(SimulationDiverged, match="has speed 100 m/s") as err:
        _drive(sim, 100)
    assert err.value.time == pytest.approx(0.31)  # the end of the interval that blew up


def test_reset_after_a_recovery_repeats_a_fresh_run():
    """A recovery writes its start state into Exudyn's Initial configuration; reset() must
    not inherit that contact and constraint state (it once did: 0.00715 m against 0.00711 m)."""
    fresh = _drive(build_robot(load_morphology("minibot"), SimSettings()), 100)
    sim, solver, _ = _crawl(fail_at={40}, n=100)
    assert sim.solver_statistics()["recoveries"] == 1
    sim.reset()
    np.testing.assert_allclose(_drive(sim, 100), fresh, rtol=0, atol=1e-12)


def _drive_blocks(sim, n_blocks=12, block=16, reinit_around=None, gait=GAIT):
    """Like ``_drive`` with set-point blocks of ``block`` 10 ms intervals per solver call."""
    p0 = sim.marker_pose()[1]
    for i in range(n_blocks):
        qs = [gait.targets(sim.time + 0.01 * k) for k in range(block)]
        if i == reinit_around:
            sim._integ.init(sim._integ.state(), sim.time, True, 1.0)
        sim.advance_setpoints(qs, 0.01)
        if i == reinit_around:
            sim._integ.init(sim._integ.state(), sim.time, True, 1.0)
    return (sim.marker_pose()[1] - p0)[:2]


class _RecordingSolver(_FailingSolver):
    """Also records the step-recovery setting each ``SolveSteps`` call was given."""

    def SolveSteps(self, mbs, settings):  # noqa: N802 (Exudyn's name)
        self.recovery_steps = [*getattr(self, "recovery_steps", []),
                               settings.timeIntegration.adaptiveStepRecoverySteps]  # fmt: skip
        return super().SolveSteps(mbs, settings)


def test_a_failed_set_point_block_is_solved_again_as_a_block():
    sim = build_robot(load_morphology("minibot"), SimSettings())
    solver = _RecordingSolver(sim._integ.solver, fail_at={5})
    sim._integ.solver = solver
    d = _drive_blocks(sim)
    assert sim.solver_statistics()["recoveries"] == 1 and solver.calls == 13
    assert sim.time == pytest.approx(1.92, abs=1e-12)
    mirror = _drive_blocks(build_robot(load_morphology("minibot"), SimSettings()), reinit_around=5)
    np.testing.assert_allclose(d, mirror, rtol=0, atol=1e-12)
    assert np.linalg.norm(d) > 0.005
    # every call of a block, the retry included, uses the block's step recovery; a single
    # set-point interval afterwards Exudyn's
    sv = sim.settings.solver
    assert solver.recovery_steps == [sv.block_recovery_steps] * 13
    sim.set_targets(GAIT.targets(sim.time))
    sim.advance(0.01)
    assert solver.recovery_steps[-1] == sv.recovery_steps == 10


def test_a_failed_block_is_solved_again_with_the_gate_running_inside_it(state):
    """Y-bot, every corner, the gate running inside blocks: a block that fails halfway is
    solved again from its start (the gate without motion history) to the same result, bit
    for bit, as the same failure with every sphere always active."""
    morph = load_morphology("ybot")
    gait = validation_gaits("ybot")[0]
    runs = []
    for margin in (0.01, None):
        cs = ContactSettings(corners="all", activation_margin=margin)
        sim = build_robot(morph, SimSettings(contact=cs))
        sim._integ.solver = _FailingSolver(sim._integ.solver, fail_at={4})
        runs.append((sim, _drive_blocks(sim, n_blocks=8, gait=gait)))
    (gated, d_gated), (plain, d_plain) = runs
    assert gated.solver_statistics()["recoveries"] == plain.solver_statistics()["recoveries"] == 1
    assert gated.solver_statistics()["contact_switches"] > 0
    np.testing.assert_array_equal(d_gated, d_plain)
    np.testing.assert_array_equal(state(gated), state(plain))
