"""Online optimisation while moving (paper 4.2/5.2): the robot, Powell's search, the log."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cosim.errors import EvolutionError
from cosim.learning.online import OnlineRobot, SnakeParameters, grid_search, powell_online

PEAK = np.array([0.45, 1.2])


class Bowl:
    """A stand-in with the robot's interface and an analytic speed: peak 0.03 m/s at PEAK."""

    def __init__(self):
        self.space = SnakeParameters()
        self.upload_s, self.settle_s, self.window_s = 8.0, 7.0, 8.0
        self.time = 0.0
        self.calls = 0

    def evaluate(self, x):
        self.calls += 1
        self.time += 23.0
        d = (np.asarray(x) - PEAK) / np.array([0.3, 1.0])
        return float(0.03 * np.exp(-d @ d))


def test_powell_finds_the_peak_within_the_paper_tolerances():
    res = powell_online(Bowl(), start=(0.3, math.pi / 2))
    assert res.converged
    # tol_Brent 0.05 on the [0, 1]-scaled parameters: 0.03 rad in R, 0.16 rad in varphi
    assert abs(res.best[0] - PEAK[0]) < 0.03 and abs(res.best[1] - PEAK[1]) < 0.16
    assert res.best_speed > 0.98 * 0.03
    assert 5 <= len(res.evaluations) < 80
    assert all(0.0 <= e["amplitude"] <= 0.6 and 0.0 <= e["lag"] <= math.pi for e in res.evaluations)


def test_grid_search_visits_the_nine_by_nine_grid_in_order():
    bowl = Bowl()
    res = grid_search(bowl, n=9)
    assert len(res.evaluations) == 81 and bowl.calls == 81
    first = res.evaluations[:2]
    assert (first[0]["amplitude"], first[0]["lag"]) == (0.0, 0.0)
    assert first[1]["lag"] == pytest.approx(math.pi / 8)
    assert res.best == pytest.approx([0.45, 1.1781], abs=1e-3)  # the grid point nearest PEAK
    with pytest.raises(EvolutionError, match="n >= 2"):
        grid_search(bowl, n=1)


def test_a_stopped_search_replays_its_log_and_goes_on(tmp_path):
    log = tmp_path / "powell.json"
    whole = powell_online(Bowl(), log=None)
    seen = []

    def stop_after_5(entry):
        seen.append(entry)
        if len(seen) == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        powell_online(Bowl(), log=log, progress=stop_after_5)
    assert len(json.loads(log.read_text())["evaluations"]) == 5  # written after each one
    bowl = Bowl()
    res = powell_online(bowl, log=log)
    assert [e["replayed"] for e in res.evaluations[:6]] == [True] * 5 + [False]
    assert bowl.calls == len(res.evaluations) - 5  # the logged ones were not run again
    # the analytic stand-in is deterministic, so the resumed search ends where the whole one did
    np.testing.assert_allclose(res.best, whole.best)
    with pytest.raises(EvolutionError, match="not by this 'powell' run"):
        powell_online(Bowl(), start=(0.1, 0.1), log=log)


def test_the_snake_keeps_moving_across_parameter_changes():
    robot = OnlineRobot(upload_s=1.0, settle_s=2.0, window_s=2.0)
    assert robot.sim.n_joints == 5
    fast = robot.evaluate(np.array([0.59, 0.81]))
    t1, pos1 = robot.time, robot.marker_xy()
    still = robot.evaluate(np.array([0.0, 0.81]))
    assert robot.time == pytest.approx(t1 + 5.0)  # never reset: time runs on
    assert robot.sim.time == pytest.approx(robot.time)
    assert fast > 0.01  # the paper's optimum crawls (1.77 cm/s measured in this short run)
    assert still < 0.05 * fast  # R = 0: the body comes to rest (the CPG decays smoothly)
    # during the second upload the old gait still ran: the robot moved on before it stopped
    assert 0.005 < np.linalg.norm(robot.marker_xy() - pos1) < 0.05
    with pytest.raises(EvolutionError, match="window_s, dt > 0"):
        OnlineRobot(window_s=0.0)


def test_links_apply_while_the_snake_moves():
    """The online robot is stepped by the master: delay and loss act on the CPG's links."""
    from cosim import LinkSettings

    x = np.array([0.59, 0.81])
    direct = OnlineRobot(upload_s=0.5, settle_s=1.0, window_s=1.0)
    lossy = OnlineRobot(
        upload_s=0.5,
        settle_s=1.0,
        window_s=1.0,
        link=LinkSettings(period="10ms", delay="100ms", loss=0.3),
        seed=1,
    )
    v_direct, v_lossy = direct.evaluate(x), lossy.evaluate(x)
    totals = lossy.master.result().link_totals()
    pr = {k: v for k, v in lossy.master.result().links.items() if ".pr->" in k}
    assert len(pr) == 8  # a 5-module chain: 4 couplings, both ways
    sent = sum(v["sent"] for v in pr.values())
    assert sent == 8 * 250  # every 10 ms for 2.5 s
    assert 0.2 < sum(v["lost"] for v in pr.values()) / sent < 0.4
    assert totals["lost"] > 0 and v_direct > 0 and v_lossy > 0
    assert abs(v_lossy - v_direct) > 1e-4  # the links changed the gait


def test_a_simulation_failure_scores_zero_and_the_robot_restarts_at_rest(tmp_path):
    """A failure beyond the body's recovery does not end the search: the evaluation scores 0,
    the robot is put back at rest running the same parameters, and robot time goes on."""
    from multibody import SimulationDiverged

    robot = OnlineRobot(upload_s=1.0, settle_s=1.0, window_s=1.0)
    x = np.array([0.59, 0.81])
    first = robot.evaluate(x)
    t1, old_sim = robot.time, robot.sim
    advance, calls = old_sim.advance, [0]

    def failing(dt):
        calls[0] += 1
        if calls[0] == 50:
            msg = "robot 'yamor_snake': injected failure"
            raise SimulationDiverged(msg, old_sim.time, "solver")
        advance(dt)

    old_sim.advance = failing
    assert robot.evaluate(x) == 0.0
    assert robot.last_failure.startswith("diverged: robot 'yamor_snake': injected failure")
    assert robot.divergences[0]["time_s"] == pytest.approx(t1 + 0.5, abs=0.011)
    assert robot.sim is not old_sim and robot.time == pytest.approx(robot.divergences[0]["time_s"])
    again = robot.evaluate(x)  # a fresh body at rest with x running from the start: it crawls
    assert again > 0.5 * first > 0.01 and robot.last_failure is None
    assert robot.time == pytest.approx(t1 + 0.5 + 3.0, abs=0.011)
    # through the search's log: the failed evaluation is marked
    robot = OnlineRobot(upload_s=0.5, settle_s=0.5, window_s=0.5)
    sim, calls[0] = robot.sim, 0
    advance = sim.advance

    def failing_once(dt):
        calls[0] += 1
        if calls[0] == 20:
            raise SimulationDiverged("injected", sim.time, "solver")
        advance(dt)

    sim.advance = failing_once
    log = tmp_path / "log.json"
    powell_online(robot, start=(0.3, 1.0), max_evaluations=3, log=log)
    entries = json.loads(log.read_text())["evaluations"]
    assert entries[0]["speed"] == 0.0 and entries[0]["failure"].startswith("diverged: injected")
    assert all("failure" not in e for e in entries[1:]) and len(entries) == 3
