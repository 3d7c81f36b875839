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
    SimSettings,
    SimulationDiverged,
    SineGait,
    build_robot,
    load_morphology,
    run_gait,
)


class _FailingSolver:
    """Delegates to Exudyn's solver; ``SolveSteps`` fails after a real partial solve.

    ``fail_at`` lists the (0-based) SolveSteps calls that fail: such a call first solves half
    of its interval (leaving the system mid-interval, as a real failure does) and then reports
    failure.
    """

    def __init__(self, solver, fail_at):
        self._solver = solver
        self.fail_at = set(fail_at)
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
        self.work.append((it.newtonStepsCount - n0, it.newtonJacobiCount - j0))
        return ok


GAIT = SineGait((0.7, 0.7), (0.0, 2.0), 1.0)


def _crawl(fail_at=()):
    sim = build_robot(load_morphology("minibot"), SimSettings())
    solver = _FailingSolver(sim._solver, fail_at)
    sim._solver = solver
    res = run_gait(sim, GAIT, 2.0)
    return sim, solver, res


def test_failed_interval_is_solved_again_and_the_run_continues():
    ref_sim, _, ref = _crawl()
    sim, solver, res = _crawl(fail_at={120})
    st = sim.solver_statistics()
    assert st["recoveries"] == 1
    assert ref_sim.solver_statistics()["recoveries"] == 0
    # 200 intervals, one of them failed and solved once more
    assert solver.calls == 201
    assert sim.time == pytest.approx(2.0, abs=1e-12)
    # statistics keep counting across the re-initialisation
    assert st["steps"] >= 1000 and st["newton_iterations"] >= st["steps"]
    # the same physics: the crawl agrees with the run that never failed within the 10 % the
    # defaults are validated to (measured 3.2 % of 2.2 cm; re-initialising the solver only
    # recomputes the accelerations at the interval start, which a contact-rich gait amplifies)
    d, d_ref = res.displacement[:2], ref.displacement[:2]
    assert np.linalg.norm(d_ref) > 0.01
    assert np.linalg.norm(d - d_ref) < 0.10 * np.linalg.norm(d_ref)


def test_second_retry_uses_full_newton_then_gives_up_with_a_clear_error():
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
    sim._solver = _FailingSolver(sim._solver, {10, 11, 12})
    with pytest.raises(SimulationDiverged, match="solved again with a fresh solver") as err:
        run_gait(sim, GAIT, 1.0)
    assert err.value.body == "solver"
    assert 0.1 <= err.value.time <= 0.11
    assert sim.solver_statistics()["recoveries"] == 2
