"""Offline evolution of gait parameters: the thesis's GA/ES hybrid (thesis 5.3.1, SPEC 4).

One generation of ``population`` candidates is evaluated one candidate at a time; after every
evaluation the whole state (population, fitnesses, random generator) is written atomically to a
JSON checkpoint, so a crashed or stopped run resumes from the file with the same sequence of
candidates. An operator hook may skip a candidate (fitness 0) or have it evaluated again, as on
the real robot.

Breeding (SPEC 4; (R) marks the reconstructed details):

1. Rank by fitness; fitness share ``r_i = f_i / sum f`` (uniform when every f is 0).
2. Carry the ``elites`` best unchanged (their fitness is kept, not re-measured).
3. Add one mutated copy of each elite, with twice the mutation rate and twice the range.
4. Select parents by roulette wheel on the shares, excluding the elites, and fill the rest of
   the population with children ``p1 + r (p2 - p1)``, ``r ~ U(-alpha, 1 + alpha)`` per gene
   (intermediate recombination, thesis alpha = 1): the first parent in selection order, the
   partner drawn at random from the selected parents (R).
5. Mutate each child's genes with probability ``mutation_rate`` (default 1 / genome length) by
   a normal step of SD ``mutation_scale`` times the gene's range (R); clip to the bounds.

The first generation is random within the bounds; with ``seed_threshold`` set, a random
candidate whose fitness is not above it is replaced by a new one (SPEC: "the first generation is
seeded only with candidates above a threshold"), up to ``max_seed_tries`` evaluations.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import loco_io

from ..errors import EvolutionError
from ..result import dump_json

__all__ = [
    "EvolutionResult",
    "EvolutionSettings",
    "GeneSpace",
    "GeneticEvolution",
    "evolve",
    "genome_to_sine_gait",
    "sine_gait_space",
]

CHECKPOINT_VERSION = 1


@dataclass(frozen=True)
class GeneSpace:
    """Names and bounds of the genes (any units; the bounds define the mutation range).

    Parameters
    ----------
    names : tuple of str
        One name per gene (e.g. ``"A_head"``).
    low, high : tuple of float
        Bounds, ``low < high`` for every gene.
    """

    names: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]

    def __post_init__(self) -> None:
        n = len(self.names)
        if n == 0 or len(set(self.names)) != n:
            raise EvolutionError(f"GeneSpace.names must be unique and non-empty: {self.names}")
        if len(self.low) != n or len(self.high) != n:
            raise EvolutionError(
                f"GeneSpace has {n} names but {len(self.low)} low and {len(self.high)} high bounds"
            )
        for name, lo, hi in zip(self.names, self.low, self.high, strict=True):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise EvolutionError(f"GeneSpace: gene {name!r} needs low < high, got {lo}, {hi}")

    @property
    def size(self) -> int:
        """Genome length."""
        return len(self.names)

    def clip(self, genome: np.ndarray) -> np.ndarray:
        """``genome`` clipped to the bounds."""
        return np.clip(genome, self.low, self.high)

    def random(self, rng: np.random.Generator) -> np.ndarray:
        """A genome drawn uniformly within the bounds."""
        return rng.uniform(self.low, self.high)


@dataclass(frozen=True)
class EvolutionSettings:
    """Settings of :class:`GeneticEvolution` (defaults: the thesis's simulation runs).

    Parameters
    ----------
    population : int
        Candidates per generation (thesis: 50 in simulation, 20 on the robot, 200 HOAP-3).
    elites : int
        Best candidates carried unchanged (and mutated once each) into the next generation.
    generations : int
        Generations to evaluate.
    alpha : float
        Intermediate-recombination range: ``r ~ U(-alpha, 1 + alpha)``.
    mutation_rate : float, optional
        Probability that a gene mutates; default 1 / genome length.
    mutation_scale : float
        SD of a mutation step as a fraction of the gene's range (R).
    seed_threshold : float, optional
        First generation: keep only random candidates whose fitness exceeds this.
    max_seed_tries : int
        Evaluations allowed for seeding the first generation before giving up.
    seed : int
        Random seed.
    """

    population: int = 50
    elites: int = 2
    generations: int = 20
    alpha: float = 1.0
    mutation_rate: float | None = None
    mutation_scale: float = 0.1
    seed_threshold: float | None = None
    max_seed_tries: int = 1000
    seed: int = 0

    def __post_init__(self) -> None:
        if not (self.population >= 2 and 0 <= 2 * self.elites < self.population):
            raise EvolutionError(
                f"EvolutionSettings needs population >= 2 and 2 * elites < population (elites "
                f"and their mutated copies leave room for children), got population="
                f"{self.population}, elites={self.elites}"
            )
        if self.generations < 1:
            raise EvolutionError(f"EvolutionSettings.generations must be >= 1: {self.generations}")
        if not self.alpha >= 0:
            raise EvolutionError(f"EvolutionSettings.alpha must be >= 0: {self.alpha}")
        if self.mutation_rate is not None and not 0 <= self.mutation_rate <= 1:
            raise EvolutionError(
                f"EvolutionSettings.mutation_rate must be in [0, 1]: {self.mutation_rate}"
            )
        if not self.mutation_scale >= 0:
            raise EvolutionError(
                f"EvolutionSettings.mutation_scale must be >= 0: {self.mutation_scale}"
            )
        if self.max_seed_tries < self.population:
            raise EvolutionError(
                f"EvolutionSettings.max_seed_tries ({self.max_seed_tries}) must be at least the "
                f"population ({self.population})"
            )


class GeneticEvolution:
    """The GA/ES hybrid as an ask/tell state machine whose whole state is JSON.

    ``candidate()`` gives the next (generation, index, genome) to evaluate, ``tell(fitness)``
    records its fitness (>= 0, e.g. a distance in m; a fall gives 0); a generation is bred when
    its last candidate is told. ``to_dict()`` / ``from_dict()`` round-trip the state exactly,
    including the random generator, so a resumed run continues as if it had not stopped.
    """

    def __init__(self, space: GeneSpace, settings: EvolutionSettings | None = None) -> None:
        self.space = space
        self.settings = settings or EvolutionSettings()
        self.rng = np.random.default_rng(self.settings.seed)
        self.generation = 0
        self.population = [self.space.random(self.rng) for _ in range(self.settings.population)]
        self.fitness: list[float | None] = [None] * self.settings.population
        self.evaluations = 0
        self.seed_tries = 0
        self.history: list[dict] = []  # per finished generation: best, mean, best genome

    @property
    def rate(self) -> float:
        """Mutation probability per gene."""
        s = self.settings
        return 1.0 / self.space.size if s.mutation_rate is None else s.mutation_rate

    @property
    def finished(self) -> bool:
        """All generations evaluated."""
        return self.generation >= self.settings.generations

    def candidate(self) -> tuple[int, int, np.ndarray] | None:
        """The next candidate to evaluate as (generation, index, genome), or None when done."""
        if self.finished:
            return None
        i = next(k for k, f in enumerate(self.fitness) if f is None)
        return self.generation, i, self.population[i].copy()

    def pending(self) -> list[tuple[int, int, np.ndarray]]:
        """Every candidate of this generation still to rate, as (generation, index, genome).

        The batch of an evaluation engine (see :func:`evolve` with ``engine``).
        """
        if self.finished:
            return []
        g = self.generation
        return [(g, i, self.population[i].copy()) for i, f in enumerate(self.fitness) if f is None]

    def tell(self, fitness: float, index: int | None = None) -> None:
        """Record the fitness of the candidate :meth:`candidate` returned (or of ``index``).

        ``index`` rates a given pending slot of the generation (batch evaluation); slots may be
        told in any order, a run tells them in index order to stay reproducible.
        """
        if self.finished:
            raise EvolutionError("the evolution is finished; there is no candidate to rate")
        if not (math.isfinite(fitness) and fitness >= 0):
            raise EvolutionError(f"fitness must be finite and >= 0 (a fall is 0), got {fitness}")
        if index is None:
            _, i, _ = self.candidate()
        elif 0 <= index < len(self.fitness) and self.fitness[index] is None:
            i = int(index)
        else:
            raise EvolutionError(
                f"tell(index={index!r}): not a pending slot of generation {self.generation}"
            )
        self.evaluations += 1
        threshold = self.settings.seed_threshold
        if self.generation == 0 and threshold is not None and fitness <= threshold:
            self.seed_tries += 1
            if self.seed_tries >= self.settings.max_seed_tries:
                raise EvolutionError(
                    f"seeding the first generation: {self.seed_tries} random candidates, none "
                    f"above seed_threshold={threshold} for slot {i}; lower the threshold or "
                    "widen the bounds"
                )
            self.population[i] = self.space.random(self.rng)  # try another random candidate
            return
        self.fitness[i] = float(fitness)
        if all(f is not None for f in self.fitness):
            self._breed()

    def _breed(self) -> None:
        s, space = self.settings, self.space
        f = np.array(self.fitness, dtype=float)
        order = np.argsort(-f, kind="stable")
        best = int(order[0])
        self.history.append(
            {
                "generation": self.generation,
                "best_fitness": float(f[best]),
                "mean_fitness": float(f.mean()),
                "best_genome": self.population[best].tolist(),
            }
        )
        self.generation += 1
        if self.finished:
            return
        span = np.asarray(space.high) - np.asarray(space.low)
        elites = [self.population[k].copy() for k in order[: s.elites]]
        elite_f = [float(f[k]) for k in order[: s.elites]]
        mutants = [self._mutate(e, 2 * self.rate, 2 * s.mutation_scale, span) for e in elites]
        rest = order[s.elites :]
        share = f[rest]
        share = share / share.sum() if share.sum() > 0 else np.full(len(rest), 1.0 / len(rest))
        n_children = s.population - 2 * s.elites
        parents = rest[self.rng.choice(len(rest), size=len(rest), p=share)]
        children = []
        for k in range(n_children):
            p1 = self.population[parents[k % len(parents)]]
            p2 = self.population[parents[self.rng.integers(len(parents))]]
            r = self.rng.uniform(-s.alpha, 1.0 + s.alpha, space.size)
            child = p1 + r * (p2 - p1)
            children.append(self._mutate(child, self.rate, s.mutation_scale, span))
        self.population = elites + mutants + children
        self.fitness = elite_f + [None] * (len(mutants) + len(children))

    def _mutate(self, genome: np.ndarray, rate: float, scale: float, span: np.ndarray):
        mask = self.rng.random(genome.size) < rate
        step = self.rng.normal(0.0, 1.0, genome.size) * scale * span
        return self.space.clip(genome + np.where(mask, step, 0.0))

    def best(self) -> tuple[np.ndarray, float]:
        """Best genome and fitness over the finished generations."""
        if not self.history:
            raise EvolutionError("no generation has been evaluated yet")
        h = max(self.history, key=lambda g: g["best_fitness"])
        return np.array(h["best_genome"]), h["best_fitness"]

    # ------------------------------------------------------------------ checkpoint
    def to_dict(self) -> dict:
        """The whole state, JSON-ready."""
        return {
            "version": CHECKPOINT_VERSION,
            "space": asdict(self.space),
            "settings": asdict(self.settings),
            "generation": self.generation,
            "population": [g.tolist() for g in self.population],
            "fitness": self.fitness,
            "evaluations": self.evaluations,
            "seed_tries": self.seed_tries,
            "history": self.history,
            "rng": self.rng.bit_generator.state,
        }

    @classmethod
    def from_dict(cls, data: dict, where: str = "checkpoint") -> GeneticEvolution:
        """Rebuild a state written by :meth:`to_dict` (``where`` names it in errors)."""
        try:
            if data.get("version") != CHECKPOINT_VERSION:
                raise EvolutionError(
                    f"{where}: checkpoint version {data.get('version')!r}, this code reads "
                    f"version {CHECKPOINT_VERSION}"
                )
            space = GeneSpace(**{k: tuple(v) for k, v in data["space"].items()})
            evo = cls(space, EvolutionSettings(**data["settings"]))
            evo.generation = int(data["generation"])
            evo.population = [np.array(g, dtype=float) for g in data["population"]]
            evo.fitness = [None if f is None else float(f) for f in data["fitness"]]
            evo.evaluations = int(data["evaluations"])
            evo.seed_tries = int(data["seed_tries"])
            evo.history = list(data["history"])
            evo.rng.bit_generator.state = data["rng"]
        except EvolutionError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise EvolutionError(f"{where}: not an evolution checkpoint ({exc!r})") from None
        if len(evo.population) != evo.settings.population or len(evo.fitness) != len(
            evo.population
        ):
            raise EvolutionError(f"{where}: population size does not match its settings")
        return evo


@dataclass
class EvolutionResult:
    """Outcome of :func:`evolve`.

    Attributes
    ----------
    best_genome : ndarray
        Best candidate found.
    best_fitness : float
        Its fitness.
    history : list of dict
        Per generation: ``generation``, ``best_fitness``, ``mean_fitness``, ``best_genome``.
    evaluations : int
        Evaluations in the whole run (a resumed run counts those before the resume).
    log : list of dict
        Every evaluation of this process: generation, index, fitness, action.
    """

    best_genome: np.ndarray
    best_fitness: float
    history: list[dict]
    evaluations: int
    log: list[dict] = field(default_factory=list)


#: An operator hook: called before each evaluation with (generation, index, genome); returns
#: ``"run"`` or ``"skip"`` (fitness 0). ``after`` is called with the fitness and returns
#: ``"accept"`` or ``"repeat"`` (evaluate the same candidate again).
Before = Callable[[int, int, np.ndarray], str]
After = Callable[[int, int, np.ndarray, float], str]


def evolve(
    evaluate: Callable[[np.ndarray], float],
    space: GeneSpace,
    settings: EvolutionSettings | None = None,
    checkpoint: str | Path | None = None,
    before: Before | None = None,
    after: After | None = None,
    progress: bool = False,
    engine=None,
) -> EvolutionResult:
    """Run (or resume) the evolution, checkpointing after every evaluation.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(genome) -> fitness`` (>= 0), e.g. a crawl distance in m. With ``engine``:
        a task of :mod:`cosim.learning.evaluation`, ``evaluate(candidate)`` (picklable for
        process and Dask engines), e.g. a :class:`~cosim.learning.evaluation.GaitTask`.
    space, settings
        Genes and settings; with an existing ``checkpoint`` they must equal the stored ones.
    checkpoint : path, optional
        JSON state written atomically after every evaluation; resumed from when it exists.
    before, after : callable, optional
        Operator hooks (skip a candidate, evaluate it again); see :data:`Before`, :data:`After`.
    progress : bool
        Show a tqdm bar over the evaluations.
    engine : cosim.learning.evaluation.Engine, optional
        Evaluate each generation's pending candidates as one batch on this engine (serial,
        local processes, Dask); a failure record counts as fitness 0. The checkpoint is
        written after every finished record (with the records of the unfinished batch) and
        after every batch; the run is the same on any engine and number of workers, and a
        resumed run (on any engine) ends as the uninterrupted one. See
        :func:`cosim.learning.evaluation.evolve_batches`.

    Raises
    ------
    EvolutionError
        Settings or space different from the checkpoint's, a bad fitness or hook answer.
    """
    settings = settings or EvolutionSettings()
    path = None if checkpoint is None else Path(checkpoint)
    saved: dict = {}
    if path is not None:
        loco_io.clean_stale_temporaries(path.parent)
    if path is not None and path.exists():
        saved = json.loads(path.read_text())
        evo = GeneticEvolution.from_dict(saved, where=str(path))
        for what, mine, theirs in (
            ("space", space, evo.space),
            ("settings", settings, evo.settings),
        ):
            if mine != theirs:
                raise EvolutionError(
                    f"{path}: the checkpoint was written with {what} {theirs}, this run asks for "
                    f"{mine}; use another checkpoint file or the same {what}"
                )
    else:
        evo = GeneticEvolution(space, settings)
    log: list[dict] = []
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=settings.population * settings.generations, desc="evolution")
        bar.update(min(bar.total, evo.evaluations))
    try:
        if engine is not None:  # seam to the evaluation engine: every generation as a batch
            from .evaluation.batch import evolve_batches

            evolve_batches(evo, evaluate, engine, path, before, after, bar, log, saved)
        while (cand := evo.candidate()) is not None:
            gen, i, genome = cand
            action = "run" if before is None else before(gen, i, genome)
            if action not in ("run", "skip"):
                raise EvolutionError(f"before() must return 'run' or 'skip', got {action!r}")
            fitness = 0.0 if action == "skip" else float(evaluate(genome))
            verdict = "accept" if after is None else after(gen, i, genome, fitness)
            if verdict not in ("accept", "repeat"):
                raise EvolutionError(f"after() must return 'accept' or 'repeat', got {verdict!r}")
            log.append({"generation": gen, "index": i, "fitness": fitness, "action": action})
            if verdict == "repeat":
                continue
            evo.tell(fitness)
            if path is not None:
                dump_json(path, evo.to_dict())
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    genome, fitness = evo.best()
    return EvolutionResult(genome, fitness, evo.history, evo.evaluations, log)


def sine_gait_space(
    joint_names: Sequence[str],
    amplitude_max: float = math.radians(60.0),
    offset_max: float = math.radians(30.0),
    frequency: tuple[float, float] = (0.3, 1.5),
) -> GeneSpace:
    """Genes of the sinusoidal controller (thesis eq. 3.1): per joint A, O, phi; and f.

    For the Y-bot's 4 joints that is the thesis's 13 parameters (R: the split 4 A + 4 O + 4 phi
    + f is reconstructed). Units: rad, rad, rad, Hz.
    """
    names, low, high = [], [], []
    for j in joint_names:
        names += [f"A_{j}", f"O_{j}", f"phi_{j}"]
        low += [0.0, -offset_max, 0.0]
        high += [amplitude_max, offset_max, 2 * math.pi]
    names.append("f")
    low.append(frequency[0])
    high.append(frequency[1])
    return GeneSpace(tuple(names), tuple(low), tuple(high))


def genome_to_sine_gait(genome: np.ndarray, n_joints: int):
    """The :class:`multibody.SineGait` of a :func:`sine_gait_space` genome."""
    from multibody import SineGait

    g = np.asarray(genome, dtype=float)
    if g.size != 3 * n_joints + 1:
        raise EvolutionError(
            f"a sine-gait genome of {n_joints} joints has {3 * n_joints + 1} genes, got {g.size}"
        )
    per = g[:-1].reshape(n_joints, 3)
    return SineGait(tuple(per[:, 0]), tuple(per[:, 2]), float(g[-1]), tuple(per[:, 1]))
