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
    assert s["evaluations"] >= 12 and s["best_fitness_m"] > 0.0
    for f in ("evolution.png", "evolution_history.csv", "evolution.json", "best.gif"):
        assert (tmp_path / f).stat().st_size > 100
