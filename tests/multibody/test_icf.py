"""ICF experiments (thesis 3.3.1) and their examples, in short mode."""

from __future__ import annotations

import json
import math

import pytest

from multibody import SettingsError, build_robot, icf_experiment, load_morphology


def test_minibot_icf_asymmetry(tmp_path, load_example):
    """Tail oscillating moves the held Head more than the other way round (thesis: ~2x)."""
    s = load_example("20_multibody_icf_minibot.py").run(tmp_path, short=True)
    assert s["tail_on_head_sd_deg"] > 1.2 * s["head_on_tail_sd_deg"]
    assert s["head_on_tail_sd_deg"] > 0.05  # the held module does move
    for f in ("icf_minibot.csv", "icf_minibot.png", "icf_minibot_summary.json"):
        assert (tmp_path / f).stat().st_size > 100
    assert json.loads((tmp_path / "icf_minibot_summary.json").read_text())["duration_s"] == 5.0


def test_tripod_icf_in_phase_exceeds_anti_phase(tmp_path, load_example):
    s = load_example("21_multibody_icf_tripod.py").run(tmp_path, short=True)
    assert s["m3_sd_in_phase_deg"] > 2.0 * s["m3_sd_anti_phase_deg"]
    sweep = s["phase_sweep"]
    assert sweep["0"]["sd_deg"] > sweep["90"]["sd_deg"] > sweep["180"]["sd_deg"]
    # more friction, more force on the held module
    assert s["cof_sweep"]["0.8"]["sd_deg"] > s["cof_sweep"]["0.2"]["sd_deg"]
    for f in (
        "icf_tripod_cases.csv",
        "icf_tripod_phase.csv",
        "icf_tripod_cof.csv",
        "icf_tripod_cases.png",
        "icf_tripod_phase.png",
        "icf_tripod_cof.png",
    ):
        assert (tmp_path / f).stat().st_size > 100


def test_icf_rejects_unknown_modules():
    sim = build_robot(load_morphology("minibot"))
    with pytest.raises(SettingsError, match="unknown modules"):
        icf_experiment(sim, {"middle": math.pi / 4})
