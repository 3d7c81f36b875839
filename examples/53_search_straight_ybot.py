"""The built-in Y-bot gait of ``python -m cosim.run``: a search for a fast, straight crawl.

The run command's default experiment (Y-bot, distributed CPG, 50 ms link delay, seeded random
initial phases, the default contact) is evaluated for candidate gaits over 20 s. The gaits are
mirror-symmetric: both Head modules get the same amplitude, offset and phase (their hinges are
images of each other under the hub's 120 deg rotation, so equal angles are symmetric about the
spine), which removes the steering that made the earlier built-in gait run a semicircle. Nine
genes remain: the frequency, (R, X) of the heads, the spine and the tail, and the spine's and
tail's phases relative to the heads.

Score: the net speed (cm/s) of an upright crawl, scaled down when the lateral drift exceeds
8 % of the net displacement or the heading drifts by more than 0.35 rad (see
:mod:`cosim.trajectory`). Search: Latin-hypercube random sampling, then a (1+lambda) local
search around the best with a shrinking step, then the best three re-run with other seeds
(other random initial phases) and the most robust kept.

Writes ``search.csv`` (every evaluation), ``search.png`` (score per evaluation, and the best
track), ``search.json`` (the best gait as a ``[gait]`` table and its metrics).

Run: python examples/53_search_straight_ybot.py [--short] [--out DIR] [--workers N]
"""

from __future__ import annotations

import math
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from _common import save_csv, save_figure, save_json

from cosim.experiment import Outputs, RunConfig, build_master
from cosim.gait import Gait
from cosim.links import LinkSettings
from cosim.trajectory import path_metrics

GENES = ("f", "R_head", "X_head", "R_spine", "X_spine", "R_tail", "X_tail", "psi_spine",
         "psi_tail")
LOW = np.array([0.6, 0.0, -0.5, 0.0, -0.5, 0.0, -0.5, -math.pi, -math.pi])
HIGH = np.array([2.0, 0.9, 0.5, 0.9, 0.5, 0.9, 0.5, math.pi, math.pi])
MAX_LATERAL = 0.08
MAX_HEADING = 0.35


def genome_to_gait(g) -> Gait:
    """Module order of the Y-bot: head_1, head_2, spine, tail."""
    f, rh, xh, rs, xs, rt, xt, ps, pt = (float(v) for v in g)
    return Gait(
        frequency=f,
        amplitude=(rh, rh, rs, rt),
        offset=(xh, xh, xs, xt),
        phase=(0.0, 0.0, ps, pt),
    )


def evaluate(genome, duration: float = 20.0, seed: int = 0) -> dict:
    """Run the main job's setting with this gait; metrics and score."""
    cfg = RunConfig(
        morphology="ybot",
        duration=duration,
        link=LinkSettings(period=0.01, delay=0.05),
        gait=genome_to_gait(genome),
        seed=seed,
        outputs=Outputs(write=False),
    )
    m, _ = build_master(cfg)
    try:
        res = m.run(duration)
    except Exception as exc:  # a diverged simulation scores 0, like a fall
        m.close()
        return {"score": 0.0, "failure": f"{type(exc).__name__}: {exc}"}
    t, pos = res["plant.position"]
    _, head = res["plant.heading"]
    upright = bool(res["plant.upright"][1][-1, 0] > 0.5)
    m.close()
    pm = path_metrics(t, pos, head[:, 0])
    speed = pm.mean_speed_cm_s if upright else 0.0
    penalty = max(0.0, 1.0 - 5.0 * max(0.0, pm.lateral_drift_ratio - MAX_LATERAL))
    penalty *= max(0.0, 1.0 - 2.0 * max(0.0, abs(pm.heading_drift_rad) - MAX_HEADING))
    return {
        "score": speed * penalty,
        "upright": upright,
        "failure": None,
        **pm.as_dict(),
        "track": pos[:: max(1, len(pos) // 400), :2].tolist(),
    }


def _batch(pool, genomes, duration, seed=0) -> list[dict]:
    futs = [pool.submit(evaluate, g, duration, seed) for g in genomes]
    return [f.result() for f in futs]


def run(out_dir: str | Path, short: bool = False, workers: int = 2) -> dict:
    """Search, write CSV/PNG/JSON into ``out_dir``; return the JSON summary."""
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    duration = 2.0 if short else 20.0
    n_random, n_rounds, lam = (4, 1, 2) if short else (48, 8, 6)
    rng = np.random.default_rng(2026)
    span = HIGH - LOW
    # Latin hypercube in the unit cube
    u = (rng.permuted(np.tile(np.arange(n_random), (len(GENES), 1)), axis=1).T
         + rng.random((n_random, len(GENES)))) / n_random
    genomes = [LOW + span * x for x in u]
    rows: list[tuple[np.ndarray, dict]] = []
    with ProcessPoolExecutor(max_workers=workers) as pool:
        rows += list(zip(genomes, _batch(pool, genomes, duration), strict=True))
        best_g, best = max(rows, key=lambda r: r[1]["score"])
        step = 0.15
        for _ in range(n_rounds):
            cands = [np.clip(best_g + step * span * rng.standard_normal(len(GENES)), LOW, HIGH)
                     for _ in range(lam)]
            batch = list(zip(cands, _batch(pool, cands, duration), strict=True))
            rows += batch
            g, r = max(batch, key=lambda r: r[1]["score"])
            if r["score"] > best["score"]:
                best_g, best = g, r
            else:
                step *= 0.7
        # robustness: the best three under two other seeds (other initial phases)
        top = sorted(rows, key=lambda r: -r[1]["score"])[:3]
        robust = []
        for g, r in top:
            others = [_batch(pool, [g], duration, seed)[0] for seed in (1, 2)]
            worst = min([r["score"]] + [o["score"] for o in others])
            robust.append((worst, g, r, others))
    worst, best_g, best, others = max(robust, key=lambda x: x[0])

    save_csv(
        out / "search.csv",
        ["evaluation", *GENES, "score_cm_s", "net_m", "lateral_ratio", "heading_drift_rad"],
        [
            (k, *g.tolist(), r["score"], r.get("net_displacement_m", 0.0),
             r.get("lateral_drift_ratio", math.inf), r.get("heading_drift_rad", 0.0))
            for k, (g, r) in enumerate(rows)
        ],
    )
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot([r["score"] for _, r in rows], ".", label="evaluation")
    a1.axvline(n_random - 0.5, color="grey", lw=0.8, label="random | local")
    a1.set(xlabel="evaluation", ylabel="score (cm/s)", title="Score per evaluation")
    a1.legend(loc="upper left", bbox_to_anchor=(0, -0.15), ncol=2, frameon=False)
    tr = np.array(best["track"])
    a2.plot(100 * (tr[:, 0] - tr[0, 0]), 100 * (tr[:, 1] - tr[0, 1]), label="best gait, seed 0")
    a2.set(xlabel="x (cm)", ylabel="y (cm)", title="Track of the best gait (marker)")
    a2.set_aspect("equal", adjustable="datalim")
    a2.legend(loc="upper left", bbox_to_anchor=(0, -0.15), frameon=False)
    fig.tight_layout()
    save_figure(fig, out / "search.png")
    gait = genome_to_gait(best_g)
    summary = {
        "short": short,
        "duration_s": duration,
        "evaluations": len(rows) + 6,
        "best_gait": gait.as_dict(),
        "best_genome": dict(zip(GENES, best_g.tolist(), strict=True)),
        "best_metrics_seed0": {k: v for k, v in best.items() if k != "track"},
        "best_worst_score_over_seeds_0_2": worst,
        "other_seeds": [{k: v for k, v in o.items() if k != "track"} for o in others],
    }
    save_json(out / "search.json", summary)
    return summary


if __name__ == "__main__":
    import argparse
    import json

    import matplotlib

    matplotlib.use("Agg")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out") / "53_search_straight_ybot")
    ap.add_argument("--short", action="store_true", help="short run (used by the tests)")
    ap.add_argument("--workers", type=int, default=2, help="local processes (default 2)")
    args = ap.parse_args()
    if args.workers < 1:
        print(f"error: --workers must be >= 1, got {args.workers}", file=sys.stderr)
        sys.exit(2)
    s = run(args.out, short=args.short, workers=args.workers)
    print(json.dumps({k: v for k, v in s.items() if k != "other_seeds"}, indent=2))
