"""The CPG examples run in short mode and write what they promise."""

import json

import numpy as np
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


def test_locking_sweep_example(tmp_path, load_example):
    s = load_example("05_cpg_locking_sweep.py").run(tmp_path, short=True)
    for f in ("locking_sweep.png", "locking_sweep.csv", "locking_sweep.npz", "summary.json"):
        assert (tmp_path / f).stat().st_size > 0
    assert json.loads((tmp_path / "summary.json").read_text()) == json.loads(json.dumps(s))
    assert s["n_sets"] == 24 * 24
    # the sweep's convergence times are those of the scalar path + cycles_to_converge
    assert s["crosscheck_max_time_difference_s"] == 0.0
    # detuning 0.1 rad/s per oscillator: weak coupling leaves the lags off the pattern,
    # strong coupling locks every bias
    assert 1.0 < s["lowest_locking_weight"] <= s["lowest_weight_locking_at_every_bias"] < 10
    assert 0.2 < s["fraction_locked"] < 0.8
    grid = np.load(tmp_path / "locking_sweep.npz")
    assert grid["convergence_time"].shape == (24, 24)
    assert np.all(grid["locked"][-1]) and not np.any(grid["locked"][0])
