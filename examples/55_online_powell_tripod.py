"""Paper 5.4: online Powell on the YaMoR tripod, six repeats (Table 3, Fig. 16).

The tripod (6 active modules: inner 1, 3, 5 around a passive hub form a closed loop of
oscillators, outer 2, 4, 6; a passive extension on leg 6) keeps moving while Powell's method
(tol_Brent 0.05, tol_Powell 0.02) searches the paper's six parameters (search space
``paper_tripod``, Table 2): R_i in [0, pi/4], R_o in [0, pi/2], X_o in [0, pi/2],
varphi_12 = varphi_34 = varphi_56 in [0, 2 pi], varphi_13 and varphi_35 in [0, 2 pi], the
loop's varphi_51 filled so that the loop sums to a multiple of 2 pi; omega = 0.6 pi (R),
X_i = 0. Every evaluation: 8 s upload (the old gait runs on), 7 s settling, 8 s window. Each
run is one task of the evaluation engine; its repeat index seeds the random start and the
random initial CPG phases. The paper: fastest gaits about 5.5 cm/s, final ones about 5.1 cm/s
(Table 3: v_maxval 4.1-6.0, v_final 2.8-5.6 cm/s, t_final 41-93 min).

Full mode (the paper's settings): 6 runs of up to 300 evaluations of 23 s (the paper's runs
converged after 41-93 min of robot time, 107-243 evaluations). One 23 s tripod evaluation
costs about 2.3 CPU s here (``SimSettings.online()``, loaded machine; 4.2 s with the former
2 ms step), so a run of ~200 evaluations is ~8 CPU min and the six runs about 25-40 min on two
workers (``--engine dask`` or ``--engine process --workers 2``).
Run again with the same ``--out`` to resume (finished runs from
``online_tripod_records.json``, a run's evaluations from ``logs/``).

Writes online_tripod.{csv,json,png} (the table with the paper's Table 3 beside ours, and the
runs against robot time), online_tripod_summary.json and the checkpoints.

Run: python examples/55_online_powell_tripod.py [--short] [--out DIR] [--repeats N]
     [--budget N] [--seed S] [--resume rest|exact] [--engine serial|process|dask]
     [--workers N] [--scheduler ADDR]
"""

from __future__ import annotations

from pathlib import Path

from _online import online_cli, powell_example


def run(out_dir: str | Path, short: bool = False, engine=None, repeats: int | None = None,
        budget: int | None = None, seed: int = 0, resume: str = "rest") -> dict:
    """Six (``repeats``) online Powell runs of the tripod on ``engine``; returns the summary."""
    return powell_example("tripod", out_dir, short, engine, repeats, budget, seed,
                          resume=resume)


if __name__ == "__main__":
    online_cli(run, __doc__)
