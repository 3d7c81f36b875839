"""The Y-bot evaluation task: the compiled sinusoidal controller on the Exudyn robot."""

import dataclasses
import json
import math

import numpy as np
import pytest

from cosim.learning.evaluation import (
    Candidate,
    EvaluationError,
    GaitSpec,
    GaitTask,
    ProcessEngine,
    SerialEngine,
    candidates_of,
    controller_kinds,
)
from multibody import SineGait, build_robot, load_morphology, run_gait

SHORT = GaitSpec(duration=0.6)


@pytest.fixture(scope="module")
def task():
    return GaitTask.build(SHORT)


def _params(task, rows):
    lo, hi = task.bounds()
    u = np.random.default_rng(4).uniform(size=(rows, task.size))
    return lo + u * (hi - lo)


def test_layout_is_the_thesis_13_parameters(task):
    assert task.size == 13
    assert task.names[0] == "f" and task.names[1:4] == ("A[head_1]", "O[head_1]", "phi[head_1]")
    assert len(task.step.sha256) == 64 and "casadi" in task.step.source


def test_compiled_controller_matches_the_numpy_sine_gait(task):
    """Independent reference: multibody's SineGait (no ramp) through run_gait."""
    f, amp, off, ph = 0.8, [0.6, 0.5, 0.4, 0.7], [0.1, -0.2, 0.0, 0.3], [0.0, 1.0, 2.0, 3.0]
    params = [f] + [v for k in range(4) for v in (amp[k], off[k], ph[k])]
    rec = SerialEngine().evaluate(task, [Candidate(tuple(params))])[0]
    assert rec.ok, rec.failure
    inst = SHORT.make_controller(task.modules).make_instance(params)
    gait = SineGait(tuple(amp), tuple(ph), f, tuple(off))
    for k in range(SHORT.steps):  # the compiled set-points are the sine's to rounding
        np.testing.assert_allclose(inst.step(0.01), gait.targets(k * 0.01, ramp=0.0), atol=1e-12)
    # one set-point per solver call, as the task steps
    sim = build_robot(load_morphology("ybot"), SHORT.sim_settings().with_(setpoint_block=1))
    ref = run_gait(sim, gait, SHORT.duration, ramp=0.0)
    # contact makes the crawl sensitive: a 1e-13 rad change of a phase moves the end by ~20 um
    np.testing.assert_allclose(rec.metrics["displacement_m"], ref.displacement, atol=2e-4)
    assert rec.fitness == pytest.approx(ref.distance, abs=2e-4)
    assert rec.fitness == rec.metrics["distance_m"] > 0


def test_engines_identical_on_the_robot(task, process_engine):
    cands = candidates_of(_params(task, 4), run_seed=9)
    serial = SerialEngine().evaluate(task, cands)
    assert all(r.ok for r in serial), [r.failure for r in serial]
    got = process_engine.evaluate(task, cands[::-1])[::-1]  # other order, other processes
    assert [r.outcome() for r in got] == [r.outcome() for r in serial]


def test_worker_with_an_empty_cache_rebuilds_from_the_carried_source(task, tmp_path):
    cache = tmp_path / "empty-cache"
    cands = candidates_of(_params(task, 1))
    expected = SerialEngine().evaluate(task, cands)[0]
    with ProcessEngine(workers=1, env={"LOCO_COSIM_CACHE": str(cache)}) as engine:
        rec = engine.evaluate(task, cands)[0]
        assert rec.outcome() == expected.outcome()
        built = sorted(p.name for p in cache.glob("*.so"))
        assert any(n.startswith(f"{task.step.name}_") for n in built), built
        assert any(n.startswith(f"{task.prepare.name}_") for n in built), built
        # a task whose source does not match its hash is refused (a failure record)
        bad_step = dataclasses.replace(task.step, source=task.step.source + "\n/* x */\n")
        bad = dataclasses.replace(task, step=bad_step)
        rec = engine.evaluate(bad, cands)[0]
    assert rec.failure_kind == "error" and "does not match its hash" in rec.failure
    assert rec.fitness == 0.0


def test_divergence_and_nan_are_failure_records():
    fast = GaitTask.build(dataclasses.replace(SHORT, max_speed=0.02))
    p = [3.0] + [math.pi / 2, 0.0, 0.0] * 4
    rec = SerialEngine().evaluate(fast, [Candidate(tuple(p))])[0]
    assert rec.failure_kind == "diverged" and rec.fitness == 0.0
    assert 0 < rec.metrics["time_s"] <= SHORT.duration
    rec = SerialEngine().evaluate(fast, [Candidate((math.nan,) * 13)])[0]
    assert rec.failure_kind == "nan" and rec.fitness == 0.0
    rec = SerialEngine().evaluate(fast, [Candidate((0.5,) * 3)])[0]
    assert rec.failure_kind == "error" and "takes 13" in rec.failure


def test_spec_checks():
    with pytest.raises(EvaluationError, match="controller must be one of"):
        GaitSpec(controller="qlearning")
    with pytest.raises(EvaluationError, match="duration"):
        GaitSpec(duration=-1.0)
    with pytest.raises(EvaluationError, match="whole number of control"):
        GaitSpec(duration=0.555)


def test_evolve_cli_runs_resumes_and_rejects_bad_input(tmp_path, capsys):
    from cosim.learning.evaluation.__main__ import main

    args = ["evolve", "--population", "4", "--elites", "1", "--generations", "1"]
    args += ["--duration", "0.3s", "--checkpoint", str(tmp_path / "ck.json")]
    assert main([*args, "--out", str(tmp_path / "s.json")]) == 0
    summary = json.loads((tmp_path / "s.json").read_text())
    assert summary["evaluations"] == 4 and len(summary["best_params"]) == 13
    assert summary["best_distance_m"] == max(h["best_fitness"] for h in summary["history"])
    capsys.readouterr()
    assert main(args) == 0  # resumed from the finished checkpoint: nothing evaluated again
    assert "4 evaluations" in capsys.readouterr().out
    for bad, msg in (
        (["--duration", "-1s"], "cannot be negative"),
        (["--duration", "1"], "accepted forms"),
        (["--population", "0"], "expected an integer >= 2"),
        (["--morphology", "nosuch"], "unknown morphology"),
        (["--engine", "dask", "--workers", "0"], "--workers must be >= 1"),
    ):
        with pytest.raises(SystemExit) as exc:
            main(["evolve", *bad])
        assert exc.value.code == 2 and msg in capsys.readouterr().err


@pytest.mark.parametrize("kind", controller_kinds())
def test_every_controller_kind_plugs_in(kind):
    task = GaitTask.build(GaitSpec(controller=kind, duration=0.2))
    sizes = {"sinusoidal": 13, "ffc": 17, "tfc": 25, "invsin": 4, "neural": 5, "cpg": 22}  # SPEC 2
    assert task.size == sizes[kind]
    lo, hi = task.bounds()
    rec = SerialEngine().evaluate(task, candidates_of([(lo + hi) / 2]))[0]
    assert rec.ok, rec.failure
    assert rec.fitness == rec.metrics["distance_m"] >= 0.0


def test_a_flipped_robot_is_a_fall_with_fitness_zero():
    task = GaitTask.build(GaitSpec(morphology="minibot", duration=0.5))
    assert task.size == 7
    flips = Candidate((2.507, 0.854, 1.367, 5.126, 0.004, 1.123, 0.211))  # rolls over in 0.5 s
    walks = Candidate((0.8, 0.6, 0.0, 0.0, 0.6, 0.0, 2.0), index=1)
    fell, ok = SerialEngine().evaluate(task, [flips, walks])
    assert fell.failure_kind == "fell" and fell.fitness == 0.0
    assert fell.metrics["upright"] is False and fell.metrics["distance_m"] > 0
    assert ok.ok and ok.metrics["upright"] is True
