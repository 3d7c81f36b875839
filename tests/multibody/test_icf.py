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


def test_tripod_icf_example_and_friction(tmp_path, load_example):
    """The Tripod tables are written, and more friction moves the held M3 more (thesis)."""
    s = load_example("21_multibody_icf_tripod.py").run(tmp_path, short=True)
    cof = s["cof_sweep"]
    assert cof["0.8"]["sd_deg"] > 1.2 * cof["0.2"]["sd_deg"]
    for f in (
        "icf_tripod_cases.csv",
        "icf_tripod_phase.csv",
        "icf_tripod_cof.csv",
        "icf_tripod_cases.png",
        "icf_tripod_phase.png",
        "icf_tripod_cof.png",
    ):
        assert (tmp_path / f).stat().st_size > 100


@pytest.mark.xfail(
    strict=True,
    reason="known (docs/notes/multibody-icf.md): with contact on the whole bottom face and bounded "
    "contact damping, M3 is loaded as much anti-phase as in phase (20 s: angle SD 0.19 vs "
    "0.19 deg, torque peaks 21 vs 24 mN m); the thesis' 'in phase > anti-phase' held only "
    "with the hinge-plane corners missing",
)
def test_tripod_icf_in_phase_exceeds_anti_phase():
    sim = build_robot(load_morphology("tripod"))
    a = math.pi / 4
    in_phase = icf_experiment(sim, {"m1": a, "m2": a}, duration=6.0)
    anti = icf_experiment(sim, {"m1": a, "m2": a}, {"m2": math.pi}, duration=6.0)
    assert in_phase.sd_deg[0] > 1.2 * anti.sd_deg[0]
    assert in_phase.torque_peak[0] > 1.2 * anti.torque_peak[0]


def test_icf_rejects_unknown_modules():
    sim = build_robot(load_morphology("minibot"))
    with pytest.raises(SettingsError, match="unknown modules"):
        icf_experiment(sim, {"middle": math.pi / 4})
