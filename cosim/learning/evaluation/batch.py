"""Generations of the GA/ES hybrid evaluated as batches on an engine, checkpointed exactly.

:func:`evolve_batches` is what ``cosim.learning.evolution.evolve(..., engine=...)`` runs. Per
generation it takes every pending candidate (:meth:`GeneticEvolution.pending`), asks the
operator hook ``before`` (skip = fitness 0), evaluates the rest as one batch and then tells
the fitnesses in index order (so the random generator of breeding and of seeding replacements
is drawn in the same order whatever order the records arrived in). A candidate's identity is
``(run seed = settings.seed, generation, index, trial)``; ``trial`` counts earlier evaluations
of the same slot in the generation (an operator's repeat, a seed candidate below the
threshold replaced by a new random one), so a repeated evaluation gets its own random stream.

Checkpoint: the evolution's state plus a ``"batch"`` section (the generation, the trial
counts and every record finished in the unfinished batch, with its parameters), written
atomically after every record and after every batch. A run killed in the middle of a batch
resumes with the records it had and evaluates only the missing candidates, on any engine and
number of workers, and ends with the same result as the uninterrupted run.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ...errors import EvolutionError
from ...result import dump_json
from .engines import Engine
from .records import Candidate, EvaluationRecord

__all__ = ["evolve_batches"]

BATCH_VERSION = 1


def _check(answer: str, allowed: tuple[str, str], hook: str) -> str:
    if answer not in allowed:
        raise EvolutionError(
            f"{hook}() must return {allowed[0]!r} or {allowed[1]!r}, got {answer!r}"
        )
    return answer


def evolve_batches(
    evo,
    task: Any,
    engine: Engine,
    path: Path | None,
    before=None,
    after=None,
    bar=None,
    log: list[dict] | None = None,
    saved: dict | None = None,
) -> None:
    """Run ``evo`` (a :class:`~cosim.learning.evolution.GeneticEvolution`) to the end, by batches.

    Parameters
    ----------
    evo : GeneticEvolution
        The state (fresh or restored from ``saved``).
    task : callable
        ``task(candidate)`` for the engine.
    engine : Engine
        Where the batches run.
    path : Path, optional
        Checkpoint file.
    before, after : callable, optional
        Operator hooks of :func:`cosim.learning.evolution.evolve`.
    bar : tqdm, optional
        Bar over all evaluations (updated per told candidate).
    log : list, optional
        Appended with one dict per told (or repeated) evaluation: generation, index,
        fitness, action, trial, failure, from_checkpoint (a record of the interrupted batch).
    saved : dict, optional
        The checkpoint the state was restored from (its ``"batch"`` section is resumed).
    """
    log = [] if log is None else log
    seed = int(evo.settings.seed)
    trials: dict[int, int] = {}
    done: dict[tuple[int, int, int], tuple[EvaluationRecord, tuple[float, ...]]] = {}
    section = (saved or {}).get("batch")
    if section and section.get("version") == BATCH_VERSION:
        if int(section["generation"]) == evo.generation:
            trials = {int(k): int(v) for k, v in section["trials"].items()}
            for item in section["records"]:
                rec = EvaluationRecord.from_dict(item["record"])
                done[rec.key] = (rec, tuple(float(v) for v in item["params"]))

    def save() -> None:
        if path is None:
            return
        state = evo.to_dict()
        state["batch"] = {
            "version": BATCH_VERSION,
            "generation": evo.generation,
            "trials": {str(k): v for k, v in trials.items()},
            "records": [{"record": r.to_dict(), "params": list(p)} for r, p in done.values()],
        }
        dump_json(path, state)

    while not evo.finished:
        gen = evo.generation
        pending = evo.pending()
        actions = {}
        cands: list[Candidate] = []
        for _, i, genome in pending:
            act = (
                "run"
                if before is None
                else _check(before(gen, i, genome), ("run", "skip"), "before")
            )
            actions[i] = act
            if act == "run":
                cands.append(Candidate(tuple(genome), seed, gen, i, trials.get(i, 0)))
        # records of this batch finished before a stop (same identity and parameters)
        keep = {c.key: done[c.key] for c in cands if c.key in done and done[c.key][1] == c.params}
        done.clear()
        done.update(keep)
        todo = [c for c in cands if c.key not in done]
        resumed = set(done)
        by_key = {c.key: c for c in cands}

        def on_record(rec: EvaluationRecord, by_key=by_key) -> None:
            done[rec.key] = (rec, by_key[rec.key].params)
            save()

        engine.evaluate(task, todo, on_record, desc=f"generation {gen}")
        records = {c.index: done[c.key][0] for c in cands}
        for _, i, genome in pending:
            rec = records.get(i)
            fitness = 0.0 if rec is None else rec.fitness
            verdict = "accept" if after is None else after(gen, i, genome, fitness)
            _check(verdict, ("accept", "repeat"), "after")
            log.append(
                {
                    "generation": gen,
                    "index": i,
                    "fitness": fitness,
                    "action": actions[i],
                    "trial": trials.get(i, 0),
                    "failure": None if rec is None else rec.failure,
                    "from_checkpoint": rec is not None and rec.key in resumed,
                }
            )
            if verdict == "repeat":
                trials[i] = trials.get(i, 0) + 1
                continue
            evo.tell(fitness, index=i)
            if evo.generation == gen and evo.fitness[i] is None:  # a seed candidate replaced
                trials[i] = trials.get(i, 0) + 1
            if bar is not None:
                bar.update(1)
                best = max((h["best_fitness"] for h in evo.history), default=None)
                if best is not None:
                    bar.set_postfix(best=f"{best:.4g}", refresh=False)
        if evo.generation != gen:
            trials = {}
        done.clear()
        save()
