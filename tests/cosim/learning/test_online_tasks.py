"""The paper's online searches on the evaluation engine: any CPG robot, repeats, grid, frequency."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cosim.errors import EvolutionError
from cosim.learning.evaluation import Candidate, DaskEngine, SerialEngine
from cosim.learning.online import LayoutSpace, OnlineRobot
from cosim.learning.online_tasks import (
    PAPER,
    OnlineSpec,
    PowellRun,
    RestEvaluation,
    evaluate_checkpointed,
    frequency_candidates,
    grid_candidates,
    grid_points,
    linear_fit,
    repeat_candidates,
    table_rows,
    table_summary,
)
from oscillators.errors import LoopConsistencyError
from oscillators.graph import resolve_biases

SHORT = {"upload_s": 0.5, "settle_s": 1.0, "window_s": 1.0}


@pytest.mark.parametrize(
    ("morphology", "space", "size", "loop"),
    [("yamor_tripod", "paper_tripod", 6, 3), ("yamor_quadruped", "paper_quadruped", 5, 4)],
)
def test_legged_online_robots_close_their_loop_and_move(morphology, space, size, loop):
    s = LayoutSpace(morphology, space)
    assert s.size == size and len(s.bounds) == size
    robot = OnlineRobot(morphology, s, **SHORT, rng=np.random.default_rng(1))
    assert robot.net.n == 2 * loop and len(robot.graph.couplings) == 2 * loop
    x = s.bounds.mean(axis=1)  # mid-box: R_i = pi/8, R_o = X_o = pi/4, lags = pi
    speed = robot.evaluate(x)
    assert robot.time == pytest.approx(2.5)
    assert 0.0 < speed < 0.5 and math.isfinite(speed)
    # the uploaded biases close the inner loop (a multiple of 2 pi around it, else raises)
    uploaded = robot.graph.with_biases(robot.net.desired_phase_differences(robot.p).tolist())
    resolve_biases(uploaded, fill=False)
    with pytest.raises(LoopConsistencyError):  # and the loop is real: a changed lag breaks it
        b = robot.net.desired_phase_differences(robot.p)
        degree = {n: sum(n in (c.i, c.j) for c in robot.graph.couplings) for n in robot.graph.nodes}
        k = next(k for k, c in enumerate(robot.graph.couplings) if degree[c.i] == degree[c.j] == 3)
        b[k] += 0.3
        resolve_biases(robot.graph.with_biases(b.tolist()), fill=False)
    x_o = robot.p[2 * robot.n_joints : 3 * robot.n_joints]  # offsets: X_o on the outer only
    assert sorted(np.round(x_o, 12)) == sorted([0.0] * loop + [round(x[2], 12)] * loop)


def test_the_snake_space_of_the_registry_is_the_snake_parameters():
    legacy = OnlineRobot(**SHORT)
    layout = OnlineRobot("yamor_snake", LayoutSpace("yamor_snake", "paper_snake"), **SHORT)
    assert legacy.graph == layout.graph
    for x in ([0.0, 0.0], [0.59, 0.81], [0.6, math.pi]):
        np.testing.assert_array_equal(legacy.parameters(np.array(x)), layout.parameters(x))


def test_loops_are_refused_by_the_snake_space():
    with pytest.raises(EvolutionError, match="loop"):
        OnlineRobot("yamor_tripod", **SHORT)


def test_a_powell_run_is_one_seeded_engine_task():
    task = PowellRun(OnlineSpec(**SHORT), max_evaluations=3)
    recs = SerialEngine().evaluate(task, repeat_candidates(2, run_seed=4))
    assert all(r.ok for r in recs)
    a, b = (r.metrics for r in recs)
    assert a["start"] != b["start"]  # the repeat index seeds the random start
    for m in (a, b):
        assert m["evaluations"] == len(m["log"]) >= 3
        assert m["t_final_min"] == pytest.approx(m["evaluations"] * 2.5 / 60)
        assert m["v_max_cm_s"] == pytest.approx(100 * max(e["speed"] for e in m["log"]))
        assert 0 < m["t_max_min"] <= m["t_final_min"]
        assert m["v_final_cm_s"] <= m["v_max_cm_s"] + 1e-12
        assert all(0 <= v <= 0.6 for v in (m["best"][0], m["final"][0]))
    rows = table_rows(recs, "snake")
    assert rows[0]["paper_v_max_cm_s"] == PAPER["snake"]["rows"][0][0]
    summary = table_summary(rows, "snake")
    assert summary["v_max_cm_s"]["n"] == 2 and summary["paper_t_final_min"]["n"] == 6
    assert summary["paper_v_final_cm_s"]["mean"] == pytest.approx(12.3 / 6)  # Table 1


def test_repeats_identical_serial_and_on_a_two_worker_cluster():
    task = PowellRun(OnlineSpec(**SHORT), max_evaluations=3)
    cands = repeat_candidates(2, run_seed=7)
    serial = SerialEngine().evaluate(task, cands)
    with DaskEngine(workers=2) as engine:  # no timeout: a whole run is one task
        dask = engine.evaluate(task, cands)
        assert len(set(engine.worker_pids())) == 2
    assert [r.outcome() for r in serial] == [r.outcome() for r in dask]


def test_a_stopped_powell_run_resumes_from_its_log(tmp_path):
    whole = PowellRun(OnlineSpec(**SHORT), max_evaluations=4)(Candidate((), 3, 0, 1))
    part = PowellRun(OnlineSpec(**SHORT), max_evaluations=2, log_dir=str(tmp_path))
    first = part(Candidate((), 3, 0, 1))  # "killed" after two evaluations, its log kept
    assert first.metrics["replayed"] == 0 and first.metrics["evaluations"] == 2
    (log,) = tmp_path.glob("powell_seed3_run1_trial0.json")
    resumed = PowellRun(OnlineSpec(**SHORT), max_evaluations=4, log_dir=str(tmp_path))
    res = resumed(Candidate((), 3, 0, 1)).metrics
    w = whole.metrics
    assert res["replayed"] == 2 and res["start"] == w["start"]
    assert res["log"][:2] == w["log"][:2]  # replayed exactly, not simulated again
    # Powell's next point depends only on the logged speeds; robot time goes on from the log
    assert res["log"][2]["x"] == w["log"][2]["x"]
    assert res["log"][2]["time_s"] == pytest.approx(w["log"][2]["time_s"])
    with pytest.raises(EvolutionError, match="not by this 'powell' run"):
        PowellRun(OnlineSpec(**SHORT), start="space", log_dir=str(tmp_path))(
            Candidate((), 3, 0, 1)
        )


def test_an_exact_resume_equals_the_uninterrupted_run(tmp_path):
    cand = Candidate((), 5, 0, 0)
    whole = PowellRun(OnlineSpec(**SHORT), max_evaluations=4)(cand).metrics
    PowellRun(OnlineSpec(**SHORT), max_evaluations=2, log_dir=str(tmp_path))(cand)
    exact = PowellRun(OnlineSpec(**SHORT), max_evaluations=4, log_dir=str(tmp_path),
                      resume="exact")(cand).metrics
    assert exact["replayed"] == 2 and whole["replayed"] == 0
    assert {k: v for k, v in exact.items() if k != "replayed"} == {
        k: v for k, v in whole.items() if k != "replayed"}  # every speed and time, exactly
    # a log the robot does not reproduce is refused, naming the evaluation
    (log,) = tmp_path.glob("*.json")
    data = json.loads(log.read_text())
    data["evaluations"][1]["speed"] += 1e-3
    log.write_text(json.dumps(data))
    with pytest.raises(EvolutionError, match="re-simulating logged evaluation 2"):
        PowellRun(OnlineSpec(**SHORT), max_evaluations=5, log_dir=str(tmp_path),
                  resume="exact")(cand)
    with pytest.raises(EvolutionError, match="resume must be one of"):
        PowellRun(resume="later")


KILLED_RUN = """
import sys
from cosim.learning.evaluation import Candidate
from cosim.learning.online_tasks import OnlineSpec, PowellRun
spec = OnlineSpec(upload_s=0.5, settle_s=1.0, window_s=1.0)
PowellRun(spec, max_evaluations=5, log_dir=sys.argv[1])(Candidate((), 9, 0, 0))
"""


@pytest.mark.slow  # ~30 s quiet, 80 s loaded: a process killed by SIGKILL, then two runs
def test_a_killed_run_resumed_exactly_equals_the_uninterrupted_one(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    proc = subprocess.Popen([sys.executable, "-c", KILLED_RUN, str(tmp_path)], env=env)
    log = tmp_path / "powell_seed9_run0_trial0.json"
    deadline = time.monotonic() + 240
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if log.exists() and len(json.loads(log.read_text())["evaluations"]) >= 2:
                break
            time.sleep(0.05)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    logged = len(json.loads(log.read_text())["evaluations"])
    assert 2 <= logged < 5  # killed in the middle of the run
    cand = Candidate((), 9, 0, 0)
    resumed = PowellRun(OnlineSpec(**SHORT), max_evaluations=5, log_dir=str(tmp_path),
                        resume="exact")(cand).metrics
    whole = PowellRun(OnlineSpec(**SHORT), max_evaluations=5)(cand).metrics
    assert resumed["replayed"] == logged
    assert {k: v for k, v in resumed.items() if k != "replayed"} == {
        k: v for k, v in whole.items() if k != "replayed"}


def test_grid_batch_from_rest_checkpointed(tmp_path):
    spec = OnlineSpec(upload_s=8.0, settle_s=1.0, window_s=1.0)
    space = spec.make_space()
    pts = grid_points(space, 9)
    assert pts.shape == (81, 2) and pts[1].tolist() == pytest.approx([0.0, math.pi / 8])
    cands = grid_candidates(space, 2)
    path = tmp_path / "grid.json"
    recs = evaluate_checkpointed(None, RestEvaluation(spec), cands, path)
    speeds = [r.metrics["speed_cm_s"] for r in recs]
    assert [r.metrics["x"] for r in recs] == [[0, 0], [0, math.pi], [0.6, 0], [0.6, math.pi]]
    assert speeds[0] < 0.05 and speeds[1] < 0.05  # R = 0: the snake lies still
    assert max(speeds[2:]) > 0.1

    def never(c):
        raise AssertionError("evaluated again")

    again = evaluate_checkpointed(None, never, cands, path)
    assert [r.outcome() for r in again] == [r.outcome() for r in recs]
    with pytest.raises(EvolutionError, match="2-parameter"):
        grid_points(OnlineSpec.paper("tripod").make_space())


def test_frequency_candidates_set_every_oscillators_frequency():
    spec = OnlineSpec.paper("quadruped", settle_s=0.5, window_s=0.5)
    gait = spec.make_space().bounds.mean(axis=1)
    cands = frequency_candidates([gait], [0.1, 0.5], trials=2)
    assert [c.key for c in cands] == [(0, 0, 0), (0, 0, 1), (0, 1, 0), (0, 1, 1)]
    recs = SerialEngine().evaluate(RestEvaluation(spec, frequency=True), cands[:2])
    assert [r.metrics["nu_hz"] for r in recs] == pytest.approx([0.1, 0.1])
    assert recs[0].metrics["speed_cm_s"] != recs[1].metrics["speed_cm_s"]  # seeded starts
    robot = spec.robot(omega=2 * math.pi * 0.5, from_rest=True)
    assert robot.parameters(gait)[: robot.n_joints] == pytest.approx([math.pi] * 8)
    with pytest.raises(EvolutionError, match="> 0 Hz"):
        frequency_candidates([gait], [0.0])


def test_linear_fit_of_an_exact_line():
    fit = linear_fit([0.1, 0.2, 0.3], [1.0, 2.0, 3.0])
    assert fit["slope"] == pytest.approx(10.0) and fit["r2"] == pytest.approx(1.0)
    assert abs(fit["intercept"]) < 1e-12
