"""The HOAP-3 walking task on the evaluation engine: records, falls, engines, evolution."""

import math
import pickle

import numpy as np
import pytest

from cosim.errors import EvolutionError
from cosim.learning.evaluation import (
    Candidate,
    DaskEngine,
    EvaluationError,
    SerialEngine,
    candidates_of,
)
from cosim.learning.evolution import EvolutionSettings, evolve
from cosim.learning.hoap3_task import Hoap3Spec, Hoap3Task
from cosim.studies.hoap3 import gene_space, run_waveform
from multibody import HUMANOID_FEED, build_humanoid, load_humanoid

SHORT = Hoap3Spec(ramp=1.0, walk=1.0)


@pytest.fixture(scope="module")
def task():
    return Hoap3Task.build(SHORT)


def _rows(task, n, seed=3):
    lo, hi = task.bounds()
    rng = np.random.default_rng(seed)
    return [lo + rng.uniform(size=task.size) * (hi - lo) for _ in range(n)]


def test_task_is_the_55_gene_space_and_pickles(task):
    space = gene_space()
    assert task.size == 55 and task.names == space.names and task.space() == space
    assert task.names[0] == "T"
    assert pickle.loads(pickle.dumps(task)) == task
    assert SHORT.duration == 2.0 and SHORT.sim_settings().feed == HUMANOID_FEED


def test_metrics_are_those_of_an_independent_run(task):
    """Reference: run_waveform on a freshly built robot with the same settings."""
    genome = _rows(task, 2)[1]
    rec = SerialEngine().evaluate(task, [Candidate(tuple(genome))])[0]
    assert rec.ok, rec.failure
    sim = build_humanoid(load_humanoid("hoap3"), SHORT.sim_settings())
    r = run_waveform(genome, SHORT.duration, SHORT.ramp, sim=sim)
    assert not r.fell
    assert rec.metrics["forward_m"] == pytest.approx(r.displacement[0], abs=1e-12)
    assert rec.metrics["distance_m"] == pytest.approx(math.hypot(*r.displacement[:2]), abs=1e-12)
    assert rec.fitness == max(0.0, rec.metrics["forward_m"])
    assert rec.metrics["speed_m_s"] == pytest.approx(rec.metrics["forward_m"] / SHORT.walk)
    any_way = Hoap3Task.build(Hoap3Spec(ramp=1.0, walk=1.0, fitness="distance"))
    rec2 = SerialEngine().evaluate(any_way, [Candidate(tuple(genome))])[0]
    assert rec2.fitness == pytest.approx(rec.metrics["distance_m"], abs=1e-12)


def test_a_falling_candidate_is_a_fell_record_with_fitness_zero(task):
    _, hi = task.bounds()  # every gene at its upper bound: longest period, largest swings
    rec = SerialEngine().evaluate(task, [Candidate(tuple(hi))])[0]
    assert rec.failure_kind == "fell", rec.failure
    assert rec.fitness == 0.0
    assert 0.0 < rec.metrics["fall_time_s"] < SHORT.duration


def test_serial_and_a_two_worker_local_cluster_give_identical_records(task):
    _, hi = task.bounds()
    cands = candidates_of(_rows(task, 3) + [hi], run_seed=5)
    serial = SerialEngine().evaluate(task, cands)
    kinds = [r.failure_kind for r in serial]
    assert kinds.count("fell") >= 1 and kinds.count(None) >= 2, kinds
    # no timeout (the session's engine stops evaluations after 20 s; a loaded machine takes
    # that long to import and build the robot in a fresh sandbox): evaluated inline
    with DaskEngine(workers=2) as dask:
        got = dask.evaluate(task, cands[::-1])[::-1]  # other order, two worker processes
        assert len(set(dask.worker_pids())) == 2
    assert [r.outcome() for r in got] == [r.outcome() for r in serial]


def test_bad_specs_and_candidates_are_named(task):
    for kw, word in (({"walk": 0.0}, "walk"), ({"ramp": -1.0}, "ramp"),
                     ({"fitness": "sideways"}, "fitness"), ({"feed": "pwm"}, "feed"),
                     ({"ramp": 1.005}, "whole number")):  # fmt: skip
        with pytest.raises(EvaluationError, match=word):
            Hoap3Spec(**kw)
    rec = SerialEngine().evaluate(task, [Candidate((1.0, 2.0))])[0]
    assert rec.failure_kind == "error" and "takes 55" in rec.failure and rec.fitness == 0.0
    nan = SerialEngine().evaluate(task, [Candidate((math.nan,) * 55)])[0]
    assert nan.failure_kind == "nan"


class _Stop(Exception):
    pass


def test_evolution_on_the_engine_seeds_above_the_threshold_and_resumes_exactly(task, tmp_path):
    settings = EvolutionSettings(population=3, elites=1, generations=2, seed_threshold=0.0,
                                 max_seed_tries=40, seed=2)  # fmt: skip
    space = task.space()
    whole = evolve(task, space, settings, checkpoint=tmp_path / "a.json", engine=SerialEngine())
    seeded = [e for e in whole.log if e["generation"] == 0]
    # every first-generation slot ends with a candidate above the threshold; the others were
    # replaced (falls, backwards walkers) and evaluated again in the next batch
    kept = [e for e in seeded if e["fitness"] > 0.0]
    assert len(kept) == 3 and whole.history[0]["mean_fitness"] > 0.0
    assert len(seeded) >= 3 and whole.evaluations > len(seeded)

    def stop(gen, i, genome):
        if gen == 1 and i == 2:
            raise _Stop
        return "run"

    path = tmp_path / "b.json"
    with pytest.raises(_Stop):
        evolve(task, space, settings, checkpoint=path, engine=SerialEngine(), before=stop)
    resumed = evolve(task, space, settings, checkpoint=path, engine=SerialEngine())
    assert np.array_equal(resumed.best_genome, whole.best_genome)
    assert resumed.best_fitness == whole.best_fitness
    assert resumed.history == whole.history and resumed.evaluations == whole.evaluations
    with pytest.raises(EvolutionError, match="settings"):
        other = EvolutionSettings(population=4, elites=1, generations=2, seed_threshold=0.0,
                                  max_seed_tries=40, seed=2)  # fmt: skip
        evolve(task, space, other, checkpoint=path, engine=SerialEngine())
