"""Short modes of the HOAP-3 examples 60-63 (62 and 63 are slow-marked: ~1 and ~3 min)."""

from __future__ import annotations

import pytest


def test_model_example_short(tmp_path, load_example):
    s = load_example("60_hoap3_model.py").run(tmp_path, short=True)
    assert s["mass_kg"] == pytest.approx(8.8024, abs=1e-9) and s["dof"] == 28
    assert s["stand_drift_mm"] < 5 and s["stand_max_tilt_deg"] < 3
    assert s["fell"] and s["fall_time_s"] < 3.0
    for f in ("bodies.csv", "standing.png", "summary.json"):
        assert (tmp_path / f).stat().st_size > 100


def test_reference_walk_example_short(tmp_path, load_example):
    s = load_example("61_hoap3_reference_walk.py").run(tmp_path, short=True)
    assert s["zmp_samples_outside_support"] == 0
    assert s["success_rate"] == 1.0
    assert 0.03 < s["mean_speed_m_s"] < 0.07
    for f in ("plan.png", "joints.png", "runs.csv", "summary.json"):
        assert (tmp_path / f).stat().st_size > 100


@pytest.mark.slow
def test_waveform_fit_example_short(tmp_path, load_example):
    s = load_example("62_hoap3_waveform_fit.py").run(tmp_path, short=True)
    assert max(s["fit_rms_deg"].values()) < 2.5
    levels = list(s["hip_pitch_rms_by_level_deg"].values())
    assert levels[-1] <= levels[0]  # every feature on fits at least as well as the triangle
    assert s["success_rate"] == 1.0 and s["mean_speed_m_s"] > 0.02


@pytest.mark.slow
def test_evolution_example_short(tmp_path, load_example):
    s = load_example("63_hoap3_evolution.py").run(tmp_path, short=True)
    assert s["engine"] == "serial"
    assert s["evaluations"] >= 12 and s["best_fitness_m"] > 0.0
    # the best genome re-evaluated on the same task gives its fitness back (forward distance)
    assert s["best_forward_speed_m_s"] * 4.0 == pytest.approx(s["best_fitness_m"], abs=1e-12)
    for f in ("evolution.png", "evolution_history.csv", "evolution.json", "best.gif",
              "comparison.csv", "robustness.csv", "gait_character.csv",
              "friction_check.csv"):  # fmt: skip
        assert (tmp_path / f).stat().st_size > 100
    for gait in ("evolved", "fitted"):  # both walked from 2 perturbed starts
        r = s["perturbed_starts"][gait]
        assert r["runs"] == 2 and 0.0 <= r["success_rate"] <= 1.0
    assert s["perturbed_starts"]["fitted"]["success_rate"] == 1.0  # the fit walks (example 62)
    fit = s["gait_character"]["fitted"]
    assert not fit["fell"] and fit["r_steps"] >= 1 and fit["l_steps"] >= 1
    # both gaits at the model's friction regularisation (3e-2 m/s) and at 1e-2 and 3e-3 m/s
    rows = s["friction_check"]
    assert [(r["gait"], r["friction_regularization_m_s"]) for r in rows] == [
        (g, v) for v in (3e-2, 1e-2, 3e-3) for g in ("evolved", "fitted")]
    assert rows[1]["forward_m"] == pytest.approx(fit["forward_m"], abs=1e-12)  # same walk
    again = load_example("63_hoap3_evolution.py").run(tmp_path, short=True)  # from the checkpoint
    assert again["best_fitness_m"] == s["best_fitness_m"]
    assert again["evaluations"] == s["evaluations"]


def test_evolution_example_rejects_bad_engine_flags(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "examples" / "63_hoap3_evolution.py"
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, str(script), "--out", str(out), "--engine", "serial",
                        "--workers", "0"], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert p.returncode == 2
    assert "--workers must be >= 1, got 0" in p.stderr and "Traceback" not in p.stderr
    assert not out.exists()
