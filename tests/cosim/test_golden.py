"""The golden run: ``cosim/scenarios/ybot_delay_50ms.toml`` for 3 s, frozen.

A refactor of the engine, the drivers or the plant that changes what the run does fails here.
The run is deterministic (two runs agree to the last bit), so the tolerances only absorb the
Exudyn contact's sensitivity to rounding in the plant, measured on this scenario at 3 s:

* link counters (sent, delivered, lost, stale; per edge): **exact**;
* phase-lag errors (rad): abs 1e-9 -- they come from the CPG, which the body does not feed back;
  a 10 ms change of the delay moves the mean error by 0.044 rad;
* distance and final marker position (m): abs 1e-3 -- changing the friction coefficient by
  1e-12 moves them by up to 3.3e-4 m (chaotic contact), a 10 ms change of the delay by 5-9 mm;
* upright at the end: exact.

Regenerate deliberately (after a change meant to alter the behaviour, said so in the commit)::

    LOCO_COSIM_REGEN_GOLDEN=1 python -m pytest -q tests/cosim/test_golden.py
"""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "cosim" / "scenarios" / "ybot_delay_50ms.toml"
GOLDEN = Path(__file__).resolve().parent / "golden" / "ybot_delay_50ms_3s.json"
DURATION_S = 3.0
REGEN = "LOCO_COSIM_REGEN_GOLDEN"
TOL_PHASE_RAD = 1e-9
TOL_DISTANCE_M = 1e-3


def golden_summary() -> dict:
    """The frozen part of the run's summary (no wall times, no files)."""
    from cosim.experiment import Outputs, run_experiment
    from cosim.scenario import load_scenario

    cfg = load_scenario(SCENARIO)
    cfg = replace(cfg, duration=DURATION_S, outputs=Outputs(plot=False, write=False))
    r = run_experiment(cfg, progress=False)["results"]
    keep = ("distance_m", "speed_cm_s", "final_position_m", "upright_at_end", "links")
    out = {k: r[k] for k in keep}
    out["links_per_edge"] = {
        e: {k: v[k] for k in ("sent", "delivered", "lost", "stale")}
        for e, v in sorted(r["links_per_edge"].items())
    }
    pl = r["phase_lag"]
    out["phase_lag"] = {
        k: pl[k]
        for k in ("pairs", "window_s", "mean_abs_error_rad", "max_abs_error_rad")
        + ("per_pair_mean_error_rad", "per_pair_sd_rad")
    }
    out["plant_solver"] = r["plant_solver"]  # recorded for the reader, not compared
    return out


def _write(summary: dict) -> None:
    from cosim.result import dump_json

    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        "about": f"golden run: {SCENARIO.relative_to(ROOT)} for {DURATION_S:g} s; regenerate "
        f"with {REGEN}=1 python -m pytest tests/cosim/test_golden.py (see its docstring)",
        "tolerances": {
            "links": "exact",
            "phase_lag_rad": TOL_PHASE_RAD,
            "distance_and_position_m": TOL_DISTANCE_M,
        },
        "summary": summary,
    }
    dump_json(GOLDEN, doc)


@pytest.fixture(scope="module")
def run() -> dict:
    return golden_summary()


def test_golden_run_matches_the_frozen_summary(run):
    if os.environ.get(REGEN) == "1":
        _write(run)
        pytest.skip(f"{REGEN}=1: wrote {GOLDEN.relative_to(ROOT)}")
    assert GOLDEN.exists(), f"no golden file; create it with {REGEN}=1"
    want = json.loads(GOLDEN.read_text())["summary"]
    assert run["links"] == want["links"]
    assert run["links_per_edge"] == want["links_per_edge"]
    assert run["upright_at_end"] == want["upright_at_end"]
    pl, wpl = run["phase_lag"], want["phase_lag"]
    assert pl["pairs"] == wpl["pairs"] and pl["window_s"] == pytest.approx(wpl["window_s"])
    for k in ("mean_abs_error_rad", "max_abs_error_rad"):
        assert pl[k] == pytest.approx(wpl[k], abs=TOL_PHASE_RAD, rel=0), k
    for k in ("per_pair_mean_error_rad", "per_pair_sd_rad"):
        assert pl[k] == pytest.approx(wpl[k], abs=TOL_PHASE_RAD, rel=0), k
    assert run["distance_m"] == pytest.approx(want["distance_m"], abs=TOL_DISTANCE_M, rel=0)
    assert run["final_position_m"] == pytest.approx(
        want["final_position_m"], abs=TOL_DISTANCE_M, rel=0
    )
    speed_tol = 100 * TOL_DISTANCE_M / DURATION_S
    assert run["speed_cm_s"] == pytest.approx(want["speed_cm_s"], abs=speed_tol, rel=0)


def test_golden_run_is_deterministic(run):
    """Run-to-run spread is zero: a second run equals the first to the last bit."""
    again = golden_summary()
    assert again == run
