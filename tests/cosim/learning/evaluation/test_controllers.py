"""Every controller family on every configuration (and the CPG spaces) in a short real run."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.learning.evaluation import (
    Candidate,
    EvaluationError,
    GaitSpec,
    GaitTask,
    SerialEngine,
    candidates_of,
    controller_kinds,
    make_space,
)
from multibody import load_morphology

CONFIGURATIONS = ("minibot", "tripod", "quadropod", "ybot", "lizard")
PAIRS = [(c, m, "full") for c in controller_kinds() for m in CONFIGURATIONS]
PAIRS += [
    ("cpg", "yamor_snake", "paper_snake"),
    ("cpg", "yamor_tripod", "paper_tripod"),
    ("cpg", "yamor_quadruped", "paper_quadruped"),
]


def test_the_thesis_families_and_the_cpg_are_registered():
    assert set(controller_kinds()) == {"sinusoidal", "ffc", "tfc", "invsin", "neural", "cpg"}


@pytest.mark.parametrize(("kind", "morphology", "space"), PAIRS)
def test_pair_builds_a_valid_vector_and_evaluates(kind, morphology, space):
    spec = GaitSpec(morphology=morphology, controller=kind, space=space, duration=0.2)
    task = GaitTask.build(spec)
    n = len(load_morphology(morphology).module_names)
    lo, hi = task.bounds()
    assert task.size == len(task.names) == lo.size and np.all(lo <= hi)
    z = lo + np.random.default_rng(1).uniform(size=task.size) * (hi - lo)
    controller = spec.make_controller(task.modules, task.edges)
    full = task.full_vector(z)
    controller.layout.validate(full)  # within the controller's bounds
    assert task.full_names == controller.layout.names
    assert controller.n_modules == n
    recs = SerialEngine().evaluate(task, candidates_of([z, (lo + hi) / 2], run_seed=2))
    for r in recs:
        # a short real run: no error, no divergence (a fall scores 0 and is allowed)
        assert r.failure_kind in (None, "fell"), r.failure
        assert math.isfinite(r.fitness) and r.fitness >= 0
        assert r.metrics["solver_steps"] > 0


def test_cpg_sizes_follow_the_connection_graph():
    task = GaitTask.build(GaitSpec(controller="cpg", duration=0.2))  # Y-bot, full space
    # a_r, a_x, (w, varphi) per coupling (4 couplings), (omega, R, X) per module (4)
    assert task.size == 2 + 2 * 4 + 3 * 4
    assert task.edges == (
        ("head_1", "head_2"),
        ("head_1", "spine"),
        ("head_2", "spine"),
        ("spine", "tail"),
    )
    homo = GaitTask.build(GaitSpec(controller="cpg", duration=0.2, homogeneous=True))
    assert homo.size == 2 + 2 * 4 + 3


def test_cpg_initial_phases_are_the_candidates_own(dask_engine):
    spec = GaitSpec(morphology="yamor_tripod", controller="cpg", space="paper_tripod", duration=0.3)
    task = GaitTask.build(spec)
    z = (0.5, 1.0, 0.6, 2.0, 2.5, 3.0)
    cands = [Candidate(z, run_seed=4, trial=k) for k in range(3)]
    serial = SerialEngine().evaluate(task, cands)
    assert all(r.ok for r in serial), [r.failure for r in serial]
    assert len({r.fitness for r in serial}) == 3  # the phases differ by trial
    again = SerialEngine().evaluate(task, cands[::-1])[::-1]
    remote = dask_engine.evaluate(task, cands)
    assert [r.outcome() for r in again] == [r.outcome() for r in serial]
    assert [r.outcome() for r in remote] == [r.outcome() for r in serial]


def test_space_errors_before_any_work():
    with pytest.raises(EvaluationError, match="GaitSpec.space must be one of"):
        GaitSpec(controller="cpg", space="nope")
    with pytest.raises(EvaluationError, match="loop of 3 inner modules"):
        GaitTask.build(GaitSpec(morphology="yamor_snake", controller="cpg", space="paper_tripod"))
    with pytest.raises(EvaluationError, match="for the CPG controller"):
        GaitTask.build(GaitSpec(morphology="yamor_snake", space="paper_snake"))


def test_out_of_space_candidate_is_an_error_record():
    task = GaitTask.build(
        GaitSpec(morphology="yamor_snake", controller="cpg", space="paper_snake", duration=0.1)
    )
    rec = SerialEngine().evaluate(task, [Candidate((0.9, 0.5))])[0]
    assert rec.failure_kind == "error" and "R = [0.9] outside [0, 0.6]" in rec.failure


def test_cpg_snake_locks_on_the_space_lag():
    """Space -> CPG -> robot -> phase metrics: the joints follow the CPG's 0.8 rad lag."""
    spec = GaitSpec(
        morphology="yamor_snake",
        controller="cpg",
        duration=4.0,
        phase_metrics=True,
        phase_settle=1.5,
    )
    task = GaitTask.build(spec)
    controller = spec.make_controller(task.modules, task.edges)
    full = make_space("paper_snake", controller).expand([0.5, 0.8])
    omega = [k for k, n in enumerate(task.full_names) if n.startswith("omega")]
    full[omega] = 2 * math.pi  # 1 Hz: 2.5 periods in the window (the paper's 0.3 Hz needs 7 s)
    rec = SerialEngine().evaluate(task, [Candidate(tuple(full))])[0]
    assert rec.ok, rec.failure
    phase = rec.metrics["phase"]
    assert phase["frequency_hz"] == pytest.approx(1.0, abs=0.03)
    for k in range(1, 5):
        pair = phase["pairs"][f"m{k}-m{k + 1}"]
        # the servos under contact load lag each joint a little differently (<= 0.35 rad)
        assert pair["mean_rad"] == pytest.approx(0.8, abs=0.35), pair
        assert pair["sd_rad"] < 0.2
