"""Engines on the toy task: identical records, failures as records, lost workers, the CLI."""

import argparse
import math
import os
import signal
import sys
import time

import numpy as np
import pytest

from cosim.learning.evaluation import (
    Candidate,
    DaskEngine,
    EngineError,
    EvaluationError,
    EvaluationRecord,
    ProcessEngine,
    SerialEngine,
    ToyTask,
    add_engine_arguments,
    candidates_of,
    engine_from_args,
    evaluate_batch,
)

NOISY = ToyTask(noise=0.1, work=20)


def _cands(n=8, seed=3, dim=3):
    return candidates_of(np.random.default_rng(0).uniform(0, 1, (n, dim)), run_seed=seed)


def _outcomes(records):
    return [r.outcome() for r in records]


def test_candidate_randomness_follows_identity_only():
    c = Candidate((0.1, 0.2), run_seed=7, generation=2, index=5)
    assert c.rng().normal() == Candidate((0.9,), 7, 2, 5).rng().normal()
    assert c.seed != Candidate((0.1, 0.2), 7, 2, 6).seed
    assert c.seed != Candidate((0.1, 0.2), 7, 2, 5, trial=1).seed
    assert c.seed != Candidate((0.1, 0.2), 8, 2, 5).seed
    ref = np.random.default_rng(np.random.SeedSequence(7, spawn_key=(2, 5, 0))).normal()
    assert c.rng().normal() == ref
    with pytest.raises(EvaluationError, match="index"):
        Candidate((0.1,), index=-1)


def test_serial_process_and_dask_give_identical_records(process_engine, dask_engine):
    cands = _cands()
    serial = SerialEngine().evaluate(NOISY, cands)
    # the noise is drawn from each candidate's stream: the records differ from the noiseless
    noiseless = SerialEngine().evaluate(ToyTask(work=20), cands)
    assert all(a.fitness != b.fitness for a, b in zip(serial, noiseless, strict=True))
    # order of evaluation does not matter
    backwards = SerialEngine().evaluate(NOISY, cands[::-1])[::-1]
    assert _outcomes(backwards) == _outcomes(serial)
    for engine in (SerialEngine(timeout=20.0), process_engine, dask_engine):
        got = evaluate_batch(engine, NOISY, cands)
        assert [r.key for r in got] == [c.key for c in cands]
        assert _outcomes(got) == _outcomes(serial), engine.describe()
    assert dask_engine.workers == 2


FAILING = ToyTask(fall_above=2.0, raise_above=3.0, hang_above=4.0, crash_above=5.0)
FAILURE_PARAMS = [0.5, 2.5, 3.5, 4.5, math.nan, 5.5, 0.4]
EXPECTED = [None, "fell", "error", "timeout", "nan", "crashed", None]


@pytest.mark.parametrize("which", ["serial", "process", "dask"])
def test_failing_nan_hung_and_crashing_candidates_become_records(which, request):
    if which == "serial":
        engine = SerialEngine(timeout=2.0)
    else:
        engine = request.getfixturevalue(f"{which}_engine")
    old, engine.timeout = engine.timeout, 2.0
    cands = candidates_of([[p] for p in FAILURE_PARAMS], run_seed=1)
    t0 = time.perf_counter()
    try:
        recs = engine.evaluate(FAILING, cands)
    finally:
        engine.timeout = old
    assert time.perf_counter() - t0 < 40.0  # the hour-long hang was stopped
    assert [r.failure_kind for r in recs] == EXPECTED
    for r in recs:
        if r.failure is not None:
            assert r.fitness == 0.0
        else:
            assert r.fitness > 0.5
    hung = recs[3]
    assert 2.0 <= hung.wall_time < 10.0
    assert "RuntimeError" in recs[2].failure and "3.5" in recs[2].failure
    assert recs[1].metrics == {"lead": 2.5}


def test_progress_bar_and_live_best_log(caplog, capsys):
    cands = candidates_of([[0.0], [0.3], [0.1], [0.5], [9.0]])
    with caplog.at_level("INFO", logger="cosim.learning.evaluation"):
        SerialEngine(progress=True).evaluate(ToyTask(fall_above=5.0), cands, desc="gen 0")
    best = [r.getMessage() for r in caplog.records if r.getMessage().startswith("best")]
    assert len(best) == 3 and "index 3" in best[-1]  # 0.0 -> 0.3 -> 0.5 improve the best
    assert any("failed: fell" in r.getMessage() for r in caplog.records)
    err = capsys.readouterr().err
    assert "gen 0" in err and "5/5" in err and "best=1, failed=1" in err


def test_without_timeout_failures_are_records_inline():
    task = ToyTask(fall_above=2.0, raise_above=3.0)
    recs = SerialEngine().evaluate(task, candidates_of([[0.5], [2.5], [3.5], [math.nan]]))
    assert [r.failure_kind for r in recs] == [None, "fell", "error", "nan"]


def test_killed_pool_process_loses_no_candidate():
    task = ToyTask(noise=0.1, sleep=0.3)
    cands = _cands(8)
    expected = _outcomes(SerialEngine().evaluate(task, cands))
    killed = []
    with ProcessEngine(workers=2) as engine:
        engine.evaluate(task, cands[:2])  # pool up

        def kill_one(rec: EvaluationRecord) -> None:
            if not killed:
                pid = engine.worker_pids()[0]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)

        recs = engine.evaluate(task, cands, on_record=kill_one)
        assert engine.restarts >= 1
    assert killed
    assert _outcomes(recs) == expected


def test_killed_dask_worker_loses_no_candidate(dask_engine):
    task = ToyTask(noise=0.1, sleep=0.4)
    cands = _cands(8, seed=11)
    expected = _outcomes(SerialEngine().evaluate(task, cands))
    killed = []
    old = dask_engine.timeout
    dask_engine.timeout = None  # the task runs in the worker process itself

    def kill_one(rec: EvaluationRecord) -> None:
        if not killed:
            pid = dask_engine.worker_pids()[0]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    try:
        recs = dask_engine.evaluate(task, cands, on_record=kill_one)
    finally:
        dask_engine.timeout = old
    assert killed
    assert _outcomes(recs) == expected
    deadline = time.time() + 60
    while len(dask_engine.worker_pids()) < 2 and time.time() < deadline:  # nanny restarts it
        time.sleep(0.5)
    assert killed[0] not in dask_engine.worker_pids()


def test_bad_input_is_named():
    c = _cands(2)
    with pytest.raises(EvaluationError, match="share"):
        SerialEngine().evaluate(NOISY, [c[0], c[0]])
    with pytest.raises(EvaluationError, match="picklable"):
        ProcessEngine(1).evaluate(lambda cand: 1.0, c)
    with pytest.raises(EvaluationError, match="timeout"):
        SerialEngine(timeout=0)
    with pytest.raises(EvaluationError, match="workers"):
        ProcessEngine(0)
    with pytest.raises(EvaluationError, match="tcp://host:port"):
        DaskEngine(scheduler="localhost:8786")
    with pytest.raises(EvaluationError, match="does not exist"):
        DaskEngine(scheduler_file="/nonexistent/scheduler.json")
    assert SerialEngine().evaluate(NOISY, []) == []
    nobody = DaskEngine(scheduler="tcp://127.0.0.1:9")  # nothing listens on the discard port
    nobody.connect_timeout = "1s"
    with pytest.raises(EngineError, match="cannot reach the scheduler at tcp://127.0.0.1:9"):
        nobody.evaluate(NOISY, c)
    assert issubclass(EngineError, RuntimeError)


def _parse(argv):
    p = argparse.ArgumentParser(prog="drv")
    add_engine_arguments(p)
    return p, p.parse_args(argv)


def test_cli_flags(capsys, tmp_path):
    p, a = _parse([])
    assert isinstance(engine_from_args(p, a), SerialEngine)
    p, a = _parse(["--engine", "process", "--workers", "3", "--eval-timeout", "5"])
    e = engine_from_args(p, a)
    assert isinstance(e, ProcessEngine) and e.workers == 3 and e.timeout == 5.0
    p, a = _parse(["--engine", "dask", "--scheduler", "tcp://10.0.0.5:8786"])
    e = engine_from_args(p, a)
    assert isinstance(e, DaskEngine) and e.scheduler == "tcp://10.0.0.5:8786"
    f = tmp_path / "scheduler.json"
    f.write_text("{}")
    p, a = _parse(["--engine", "dask", "--scheduler", str(f)])
    assert engine_from_args(p, a).scheduler_file == str(f)
    for argv, msg in (
        (["--engine", "serial", "--scheduler", "tcp://h:1"], "needs the dask engine"),
        (["--engine", "process", "--workers", "0"], "--workers must be >= 1"),
        (["--engine", "dask", "--scheduler", "tcp://nohost"], "tcp://host:port"),
        (["--engine", "serial", "--eval-timeout", "-1"], "timeout must be > 0"),
    ):
        p, a = _parse(argv)
        with pytest.raises(SystemExit) as exc:
            engine_from_args(p, a)
        assert exc.value.code == 2
        assert msg in capsys.readouterr().err


@pytest.mark.parametrize("which", ["process", "dask"])
def test_failing_callback_stops_the_batch_and_leaves_the_engine_usable(which, request):
    engine = request.getfixturevalue(f"{which}_engine")
    task = ToyTask(noise=0.1, sleep=0.1)
    cands = _cands(6, seed=21)

    def stop(rec):
        raise KeyError("checkpoint disk full")

    with pytest.raises(KeyError, match="disk full"):
        engine.evaluate(task, cands, on_record=stop)
    assert _outcomes(engine.evaluate(task, cands)) == _outcomes(
        SerialEngine().evaluate(task, cands)
    )


def test_a_sandbox_that_cannot_start_is_an_engine_error(monkeypatch):
    from cosim.learning.evaluation import Sandbox

    monkeypatch.setattr(sys, "executable", "/bin/false")
    with pytest.raises(EngineError, match="did not start on this worker .exit code 1."):
        Sandbox().run(ToyTask(), Candidate((1.0,)), 5.0)
