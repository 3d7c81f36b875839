"""The CPG examples run in short mode and write what they promise."""

import json

import pytest


def test_fig4_limit_cycle(tmp_path, load_example):
    s = load_example("01_cpg_limit_cycle.py").run(tmp_path, short=True)
    assert (tmp_path / "fig4_limit_cycle.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "fig4_summary.json").read_text())["period_s"] == pytest.approx(4)
    assert 0 < s["cycles_to_converge_from_random_start"] < 3
    assert 0 < s["cycles_to_recover_after_perturbation"] < 3
    assert s["floquet_trivial_error"] < 1e-8


def test_fig6_fig7_abrupt_changes(tmp_path, load_example):
    s = load_example("02_cpg_abrupt_changes.py").run(tmp_path, short=True)
    for f in ("fig6_fast.png", "fig7_slow.png", "fig6_fig7_summary.json"):
        assert (tmp_path / f).exists()
    fast, slow = s["fig6_fast"], s["fig7_slow"]
    # the slow gains settle more slowly after every change (paper: Fig. 7 vs Fig. 6)
    for key in ("settle_amplitude_change_s", "settle_offset_change_s"):
        assert fast[key] < slow[key]
    # no jumps: theta moves less than 0.05 rad per 10 ms step throughout
    assert fast["max_theta_step_rad"] < 0.05 and slow["max_theta_step_rad"] < 0.05
