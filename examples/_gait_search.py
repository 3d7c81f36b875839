"""Gait search on the run command's setting: evaluation, score, search loop, files.

Shared by ``53_search_straight_ybot.py`` (the Y-bot's mirror-symmetric gait) and
``54_search_default_gaits.py`` (a travelling wave for every robot without a built-in gait).

A candidate is evaluated as ``python -m cosim.run NAME --delay 50ms`` would run it (the
distributed CPG over links, seeded random initial phases, the default contact); its score is
the net speed (cm/s) of an upright crawl, scaled down when the lateral drift exceeds 8 % of
the net displacement or the heading drifts by more than 0.35 rad (:mod:`cosim.trajectory`).
The search: Latin-hypercube sampling, then a (1 + lambda) local search around the best with a
shrinking step, then the best three re-run with two other seeds (other initial phases) and
the one with the best worst score kept.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from _common import save_csv, save_figure, save_json

from cosim.experiment import Outputs, RunConfig, build_master
from cosim.gait import Gait
from cosim.links import LinkSettings

MAX_LATERAL = 0.08
MAX_HEADING = 0.35


@dataclass(frozen=True)
class SearchSpace:
    """Genes, their bounds and the map to a gait (a picklable top-level function)."""

    morphology: str
    genes: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]
    to_gait: Callable[[np.ndarray, int], Gait]

    def gait(self, genome, n_modules: int) -> Gait:
        """The gait of a genome."""
        return self.to_gait(np.asarray(genome, dtype=float), n_modules)


# gait families (top-level functions, so that worker processes can unpickle them)
def symmetric_ybot_gait(g, n_modules: int) -> Gait:
    """Module order of the Y-bot: head_1, head_2, spine, tail; both heads alike."""
    f, rh, xh, rs, xs, rt, xt, ps, pt = (float(v) for v in g)
    return Gait(
        frequency=f, amplitude=(rh, rh, rs, rt), offset=(xh, xh, xs, xt), phase=(0.0, 0.0, ps, pt)
    )


def travelling_wave(g, n_modules: int) -> Gait:
    """Every module (R, X); module k at phase ``k * lag``."""
    f, r, x, lag = (float(v) for v in g)
    return Gait(
        frequency=f,
        amplitude=(r,) * n_modules,
        offset=(x,) * n_modules,
        phase=tuple(k * lag for k in range(n_modules)),
    )


def evaluate(space: SearchSpace, genome, n_modules: int, duration: float, seed: int) -> dict:
    """Run the main job's setting with this gait; metrics and score."""
    cfg = RunConfig(
        morphology=space.morphology,
        duration=duration,
        link=LinkSettings(period=0.01, delay=0.05),
        gait=space.gait(genome, n_modules),
        seed=seed,
        outputs=Outputs(write=False),
    )
    m, _ = build_master(cfg)
    try:
        res = m.run(duration)
    except Exception as exc:  # a diverged simulation scores 0, like a fall
        m.close()
        return {"score": 0.0, "failure": f"{type(exc).__name__}: {exc}"}
    pos = res["plant.position"][1]
    pm = m.metric("path").value()  # the master's Track metric (cosim.trajectory)
    upright = m.metric("falls").upright
    m.close()
    speed = pm["mean_speed_cm_s"] if upright else 0.0
    penalty = max(0.0, 1.0 - 5.0 * max(0.0, pm["lateral_drift_ratio"] - MAX_LATERAL))
    penalty *= max(0.0, 1.0 - 2.0 * max(0.0, abs(pm["heading_drift_rad"]) - MAX_HEADING))
    return {
        "score": speed * penalty,
        "upright": upright,
        "failure": None,
        **pm,
        "track": pos[:: max(1, len(pos) // 400), :2].tolist(),
    }


def search(
    space: SearchSpace,
    out: Path,
    duration: float,
    n_random: int,
    n_rounds: int,
    lam: int,
    workers: int = 2,
    seed: int = 2026,
) -> dict:
    """Search ``space``; write ``search.csv``, ``search.png``, ``search.json`` into ``out``."""
    from multibody import load_morphology

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n_mod = len(load_morphology(space.morphology).module_names)
    rng = np.random.default_rng(seed)
    low, high = np.asarray(space.low), np.asarray(space.high)
    span = high - low
    k = len(space.genes)
    u = (rng.permuted(np.tile(np.arange(n_random), (k, 1)), axis=1).T
         + rng.random((n_random, k))) / n_random  # Latin hypercube in the unit cube
    rows: list[tuple[np.ndarray, dict]] = []
    with ProcessPoolExecutor(max_workers=workers) as pool:

        def batch(genomes, run_seed=0):
            futs = [pool.submit(evaluate, space, g, n_mod, duration, run_seed) for g in genomes]
            return list(zip(genomes, [f.result() for f in futs], strict=True))

        rows += batch([low + span * x for x in u])
        best_g, best = max(rows, key=lambda r: r[1]["score"])
        step = 0.15
        for _ in range(n_rounds):
            cands = [np.clip(best_g + step * span * rng.standard_normal(k), low, high)
                     for _ in range(lam)]
            new = batch(cands)
            rows += new
            g, r = max(new, key=lambda r: r[1]["score"])
            if r["score"] > best["score"]:
                best_g, best = g, r
            else:
                step *= 0.7
        robust = []
        for g, r in sorted(rows, key=lambda r: -r[1]["score"])[:3]:
            others = [batch([g], s)[0][1] for s in (1, 2)]
            robust.append((min([r["score"]] + [o["score"] for o in others]), g, r, others))
    worst, best_g, best, others = max(robust, key=lambda x: x[0])
    _write(out, space, rows, best, n_random)
    summary = {
        "morphology": space.morphology,
        "duration_s": duration,
        "evaluations": len(rows) + 6,
        "best_gait": space.gait(best_g, n_mod).as_dict(),
        "best_genome": dict(zip(space.genes, best_g.tolist(), strict=True)),
        "best_metrics_seed0": {k: v for k, v in best.items() if k != "track"},
        "best_worst_score_over_seeds_0_2": worst,
        "other_seeds": [{k: v for k, v in o.items() if k != "track"} for o in others],
    }
    save_json(out / "search.json", summary)
    return summary


def _write(out: Path, space: SearchSpace, rows, best: dict, n_random: int) -> None:
    import matplotlib.pyplot as plt

    save_csv(
        out / "search.csv",
        ["evaluation", *space.genes, "score_cm_s", "net_m", "lateral_ratio", "heading_drift_rad"],
        [
            (k, *g.tolist(), r["score"], r.get("net_displacement_m", 0.0),
             r.get("lateral_drift_ratio", math.inf), r.get("heading_drift_rad", 0.0))
            for k, (g, r) in enumerate(rows)
        ],
    )
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot([r["score"] for _, r in rows], ".", label="evaluation")
    a1.axvline(n_random - 0.5, color="grey", lw=0.8, label="random | local")
    a1.set(xlabel="evaluation", ylabel="score (cm/s)", title=f"{space.morphology}: score")
    a1.legend(loc="upper left", bbox_to_anchor=(0, -0.15), ncol=2, frameon=False)
    if "track" in best:
        tr = np.array(best["track"])
        a2.plot(100 * (tr[:, 0] - tr[0, 0]), 100 * (tr[:, 1] - tr[0, 1]), label="best, seed 0")
        a2.legend(loc="upper left", bbox_to_anchor=(0, -0.15), frameon=False)
    a2.set(xlabel="x (cm)", ylabel="y (cm)", title="Track of the best gait (marker)")
    a2.set_aspect("equal", adjustable="datalim")
    fig.tight_layout()
    save_figure(fig, out / "search.png")
