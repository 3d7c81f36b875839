"""The GA/ES hybrid (thesis 5.3.1): breeding rules, checkpoint/resume, operator hooks."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cosim.errors import EvolutionError
from cosim.learning.evolution import (
    EvolutionSettings,
    GeneSpace,
    GeneticEvolution,
    evolve,
    genome_to_sine_gait,
    sine_gait_space,
)

SPACE = GeneSpace(tuple(f"x{i}" for i in range(5)), (-1.0,) * 5, (1.0,) * 5)
TARGET = np.array([0.5, -0.3, 0.8, 0.0, -0.6])


def bump(g: np.ndarray) -> float:
    """Smooth fitness >= 0 with its maximum 1 at TARGET."""
    return float(np.exp(-np.sum((np.asarray(g) - TARGET) ** 2) / 0.5))


def test_evolution_finds_the_optimum_and_beats_random_search_on_the_same_budget():
    s = EvolutionSettings(population=20, elites=2, generations=30, seed=1)
    res = evolve(bump, SPACE, s)
    assert res.evaluations == 20 + 29 * 18  # elites keep their fitness: not re-evaluated
    assert res.best_fitness > 0.95  # 0.967 measured (seeds 2, 3: 0.968, 0.979)
    assert np.linalg.norm(res.best_genome - TARGET) < 0.15
    best = [h["best_fitness"] for h in res.history]
    assert all(b2 >= b1 for b1, b2 in zip(best, best[1:], strict=False))  # elitism: monotone
    rng = np.random.default_rng(1)
    random_best = max(bump(SPACE.random(rng)) for _ in range(res.evaluations))
    assert res.best_fitness > random_best + 0.05  # random search: 0.861


def test_breeding_carries_elites_adds_their_mutants_and_fills_with_children():
    s = EvolutionSettings(population=10, elites=2, generations=3, seed=3)
    evo = GeneticEvolution(SPACE, s)
    first = [g.copy() for g in evo.population]
    fit = [bump(g) for g in first]
    for f in fit:
        evo.tell(f)
    order = np.argsort(fit)[::-1]
    assert evo.generation == 1 and len(evo.population) == 10
    for k in range(2):  # elites unchanged, their fitness carried
        np.testing.assert_array_equal(evo.population[k], first[order[k]])
        assert evo.fitness[k] == fit[order[k]]
    assert evo.fitness[2:] == [None] * 8
    assert evo.candidate()[1] == 2  # evaluation resumes after the carried elites
    for g in evo.population:
        assert np.all(g >= -1.0) and np.all(g <= 1.0)
    assert evo.history[0]["best_fitness"] == max(fit)


def test_without_mutation_and_alpha_zero_children_stay_between_their_parents():
    s = EvolutionSettings(population=12, elites=1, generations=2, alpha=0.0, mutation_rate=0.0)
    evo = GeneticEvolution(SPACE, s)
    parents = np.array(evo.population)
    for g in evo.population:
        evo.tell(bump(g))
    elite_index = int(np.argmax([bump(g) for g in parents]))
    non_elite = np.delete(parents, elite_index, axis=0)
    lo, hi = non_elite.min(axis=0), non_elite.max(axis=0)
    children = np.array(evo.population[2:])
    assert np.all(children >= lo - 1e-12) and np.all(children <= hi + 1e-12)
    np.testing.assert_array_equal(evo.population[1], evo.population[0])  # rate 0: same copy


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(-5, 5), min_size=1, max_size=6),
    st.floats(0.01, 3.0),
    st.integers(0, 2**31 - 1),
)
def test_bred_genomes_always_stay_within_the_bounds(low, width, seed):
    space = GeneSpace(
        tuple(f"g{i}" for i in range(len(low))), tuple(low), tuple(x + width for x in low)
    )
    evo = GeneticEvolution(
        space, EvolutionSettings(population=6, elites=1, generations=3, seed=seed)
    )
    rng = np.random.default_rng(seed)
    while evo.candidate() is not None:
        evo.tell(float(rng.uniform(0.0, 2.0)))
        for g in evo.population:
            assert np.all(g >= space.low) and np.all(g <= space.high)


def test_a_crashed_run_resumes_from_its_checkpoint_and_ends_as_an_uninterrupted_one(tmp_path):
    s = EvolutionSettings(population=8, elites=1, generations=4, seed=5)
    whole = evolve(bump, SPACE, s)
    path = tmp_path / "evo.json"
    calls = {"n": 0}

    def crashing(g):
        calls["n"] += 1
        if calls["n"] == 13:
            raise RuntimeError("power cut")
        return bump(g)

    with pytest.raises(RuntimeError, match="power cut"):
        evolve(crashing, SPACE, s, checkpoint=path)
    saved = json.loads(path.read_text())
    assert saved["evaluations"] == 12  # written after every evaluation
    resumed = evolve(bump, SPACE, s, checkpoint=path)
    assert len(resumed.log) == whole.evaluations - 12  # only the rest was evaluated
    np.testing.assert_array_equal(resumed.best_genome, whole.best_genome)
    assert resumed.history == whole.history
    with pytest.raises(EvolutionError, match="settings"):
        evolve(bump, SPACE, EvolutionSettings(population=8, elites=1, generations=4, seed=6), path)


def test_operator_can_skip_a_candidate_or_have_it_evaluated_again():
    s = EvolutionSettings(population=4, elites=1, generations=1)
    seen = []

    def evaluate(g):
        seen.append(g.copy())
        return 0.5 if len(seen) != 2 else 0.1  # the second measurement is a bad one

    res = evolve(
        evaluate,
        SPACE,
        s,
        before=lambda gen, i, g: "skip" if i == 3 else "run",
        after=lambda gen, i, g, f: "repeat" if f == 0.1 else "accept",
    )
    assert [e["action"] for e in res.log] == ["run", "run", "run", "run", "skip"]
    np.testing.assert_array_equal(seen[1], seen[2])  # candidate 1 was measured twice
    assert [e["fitness"] for e in res.log] == [0.5, 0.1, 0.5, 0.5, 0.0]
    assert res.evaluations == 4
    with pytest.raises(EvolutionError, match="'run' or 'skip'"):
        evolve(bump, SPACE, s, before=lambda *a: "pause")


def test_first_generation_is_seeded_only_above_the_threshold():
    s = EvolutionSettings(population=6, elites=1, generations=1, seed_threshold=0.3, seed=2)
    evo = GeneticEvolution(SPACE, s)
    while evo.generation == 0:
        _, _, g = evo.candidate()
        evo.tell(bump(g))
    assert evo.history[0]["mean_fitness"] > 0.3 and evo.seed_tries > 0
    assert evo.evaluations == 6 + evo.seed_tries
    hard = EvolutionSettings(
        population=2, generations=1, elites=0, seed_threshold=2.0, max_seed_tries=5
    )
    with pytest.raises(EvolutionError, match="none above seed_threshold=2.0"):
        evolve(bump, SPACE, hard)


def test_bad_settings_spaces_and_fitness_are_rejected_with_the_value():
    with pytest.raises(EvolutionError, match="2 \\* elites < population"):
        EvolutionSettings(population=4, elites=2)
    with pytest.raises(EvolutionError, match="gene 'b' needs low < high, got 1.0, 1.0"):
        GeneSpace(("a", "b"), (0.0, 1.0), (1.0, 1.0))
    with pytest.raises(EvolutionError, match="2 names but 1 low"):
        GeneSpace(("a", "b"), (0.0,), (1.0, 2.0))
    evo = GeneticEvolution(SPACE, EvolutionSettings(population=4, elites=1, generations=1))
    with pytest.raises(EvolutionError, match="got -1"):
        evo.tell(-1.0)
    with pytest.raises(EvolutionError, match="not an evolution checkpoint"):
        GeneticEvolution.from_dict({"version": 1, "space": {}}, where="x.json")


def test_sine_gait_genome_of_the_ybot_has_the_thesis_13_parameters_and_crawls():
    from multibody import build_robot, load_morphology, run_gait

    sim = build_robot(load_morphology("minibot"))
    space = sine_gait_space(sim.joint_names)
    assert sine_gait_space(("a", "b", "c", "d")).size == 13
    genome = np.array([0.7, 0.0, 0.0, 0.7, 0.0, 2.0, 1.0])  # A, O, phi per joint; f
    gait = genome_to_sine_gait(genome, sim.n_joints)
    assert gait.amplitude == (0.7, 0.7) and gait.phase == (0.0, 2.0) and gait.frequency == 1.0
    assert space.size == 7 and math.isclose(space.high[2], 2 * math.pi)

    def fitness(g):
        r = run_gait(sim, genome_to_sine_gait(g, sim.n_joints), 2.0)
        return r.distance if r.upright else 0.0

    res = evolve(fitness, space, EvolutionSettings(population=4, elites=1, generations=2))
    assert res.best_fitness > 0.005 and res.evaluations == 7
    with pytest.raises(EvolutionError, match="has 7 genes, got 3"):
        genome_to_sine_gait(np.zeros(3), 2)


def test_gait_evaluator_through_the_master_equals_the_open_loop_gait():
    """The master's evaluation of a genome is the plain open-loop crawl, to the last bit
    (one set-point per solver call, as the master steps; run_gait's blocks differ in the
    solver's step pattern only)."""
    from cosim import LinkSettings
    from cosim.learning import GaitEvaluator
    from multibody import SimSettings, build_robot, load_morphology, run_gait

    g = np.array([0.6, 0, 0, 0.6, 0, 0, 0.6, 0, 1.2, 0.6, 0, 2.4, 1.0])
    ev = GaitEvaluator("ybot", 2.0)
    first, again = ev(g), ev(g)  # every evaluation starts from a fresh robot
    sim = build_robot(load_morphology("ybot"), SimSettings(setpoint_block=1))
    ref = run_gait(sim, genome_to_sine_gait(g, 4), 2.0)
    assert first == again == ref.distance and ref.upright
    assert ev.log[0] == {"distance_m": first, "falls": 0, "upright": True, "fitness": first}
    delayed = GaitEvaluator("ybot", 2.0, link=LinkSettings(delay="50ms"))(g)
    assert 0.005 < delayed and abs(delayed - first) > 1e-4  # the set-point link applies
