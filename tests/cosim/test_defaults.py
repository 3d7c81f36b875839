"""The run command's defaults: every shipped robot moves, the main job's Y-bot crawls straight."""

import json

import numpy as np
import pytest

from cosim.experiment import Outputs, RunConfig, run_experiment
from cosim.links import LinkSettings
from cosim.run import main
from multibody import builtin_morphologies

ROBOTS = sorted(builtin_morphologies())


@pytest.mark.parametrize("name", ROBOTS)
def test_every_shipped_robot_moves_under_the_defaults(name):
    s = run_experiment(RunConfig(morphology=name, duration=4.0, outputs=Outputs(write=False)),
                       progress=False)
    r = s["results"]
    assert r["upright_at_end"]
    # all-zero phases left symmetric bodies synchronised: 0.0-0.3 cm before 0.3
    assert r["distance_m"] > 0.004, f"{name} moved only {100 * r['distance_m']:.2f} cm"


def test_the_main_job_crawls_straight_and_faster_than_0_2():
    # python -m cosim.run ybot --delay 50ms: 20 s, seeded random initial phases
    s = run_experiment(
        RunConfig(morphology="ybot", duration=20.0, link=LinkSettings(period=0.01, delay=0.05),
                  outputs=Outputs(write=False)),
        progress=False,
    )
    p = s["results"]["path"]
    assert p["lateral_drift_ratio"] <= 0.10
    assert abs(p["heading_drift_rad"]) < 0.2
    assert p["net_displacement_m"] >= 0.357  # 0.2.0: 35.7 cm net, along a semicircle


def test_initial_phases_are_seeded_and_zero_is_available():
    from cosim.experiment import initial_phases

    a = initial_phases("random", 3, 4)
    np.testing.assert_array_equal(a, initial_phases("random", 3, 4))
    assert not np.array_equal(a, initial_phases("random", 4, 4))
    assert np.all((a >= 0) & (a < 2 * np.pi))
    np.testing.assert_array_equal(initial_phases("zero", 3, 4), np.zeros(4))


def test_multi_rate_run_writes_one_table(tmp_path):
    out = tmp_path / "run"
    assert main(["ybot", "--duration", "1s", "--plant-step", "5ms", "--control-step", "20ms",
                 "--comm-period", "40ms", "--out", str(out), "--quiet"]) in (0, None)
    head = (out / "timeseries.csv").read_text().splitlines()
    assert len(head) == 1 + 201  # plant step 5 ms over 1 s, plus t = 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["settings"]["timing"]["plant_step"] == 0.005
    assert summary["settings"]["timing"]["control_step"] == 0.02
    assert summary["settings"]["link"]["period"] == 0.04
    assert {"plot_joints", "plot_phases", "plot_trajectory"} <= set(summary["files"])
