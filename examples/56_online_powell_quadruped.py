"""Paper 5.5: online Powell on the YaMoR quadruped, six repeats (Table 4, Fig. 19).

The quadruped (8 active modules: inner 1, 3, 5, 7 around an empty shell form a closed loop of
oscillators, outer 2, 4, 6, 8) keeps moving while Powell's method (tol_Brent 0.05,
tol_Powell 0.02) searches the paper's five parameters (search space ``paper_quadruped``):
R_i in [0, pi/4], R_o in [0, pi/2], X_o in [0, pi/2], varphi_12 = varphi_34 = varphi_56 =
varphi_78 in [0, 2 pi] and varphi_35 in [0, 2 pi], with varphi_13 = varphi_57 = 0 and the
loop's varphi_71 filled (ranges as the tripod's: R); omega = 0.6 pi (R), X_i = 0. Every
evaluation: 8 s upload, 7 s settling, 8 s window. Each run is one engine task, its repeat
index seeding the random start and the initial CPG phases. The paper: good gaits about
3.5 cm/s (Table 4: v_maxval 2.7-4.5, v_final 2.0-3.7 cm/s, t_final 30-95 min).

Full mode (the paper's settings): 6 runs of up to 300 evaluations of 23 s (the paper's runs
converged after 30-95 min, 78-248 evaluations). One 23 s quadruped evaluation costs about
2.5 CPU s here (``SimSettings.online()``, loaded machine; 6.6 s with the former 2 ms step), so
the six runs take about 30-45 min on two workers (``--engine dask``).
The two best final gaits feed example 57 (``--gaits <out>/online_quadruped_summary.json``).
Run again with the same ``--out`` to resume.

Writes online_quadruped.{csv,json,png}, online_quadruped_summary.json and the checkpoints.

Run: python examples/56_online_powell_quadruped.py [--short] [--out DIR] [--repeats N]
     [--budget N] [--seed S] [--resume rest|exact] [--engine serial|process|dask]
     [--workers N] [--scheduler ADDR]
"""

from __future__ import annotations

from pathlib import Path

from _online import online_cli, powell_example


def run(out_dir: str | Path, short: bool = False, engine=None, repeats: int | None = None,
        budget: int | None = None, seed: int = 0, resume: str = "rest") -> dict:
    """Six (``repeats``) online Powell runs of the quadruped on ``engine``; the summary."""
    return powell_example("quadruped", out_dir, short, engine, repeats, budget, seed,
                          resume=resume)


if __name__ == "__main__":
    online_cli(run, __doc__)
