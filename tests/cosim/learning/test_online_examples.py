"""Short modes of the online-search examples 52, 55, 56, 57 and their command lines."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_online_powell_snake_short(tmp_path, load_example):
    s = load_example("52_online_powell_snake.py").run(tmp_path, short=True)
    p = s["powell"]
    assert p["evaluations"] == 4 and p["robot_time_s"] == pytest.approx(4 * 5.0)
    assert 0.0 <= p["best_amplitude_rad"] <= 0.6 and 0.0 <= p["best_lag_rad"] <= np.pi
    assert p["best_speed_cm_s"] > 0.3  # the snake crawls at the best point found
    assert len(s["table"]) == 2 and s["table"][0]["paper_v_final_cm_s"] == 1.9  # Table 1
    assert s["grid"]["n"] == 2 and s["grid"]["failures"] == 0
    assert s["grid"]["best_amplitude_rad"] == pytest.approx(0.6)  # R = 0 lies still
    for f in ("online_powell.png", "online_snake.csv", "online_snake.png", "online_grid.csv",
              "online_powell.json", "online_snake.json"):
        assert (tmp_path / f).stat().st_size > 100
    again = load_example("52_online_powell_snake.py").run(tmp_path, short=True)
    assert again["powell"] == p and again["grid"] == s["grid"]  # from the checkpoints


@pytest.mark.parametrize(("name", "robot", "size"),
                         [("55_online_powell_tripod.py", "tripod", 6),
                          ("56_online_powell_quadruped.py", "quadruped", 5)])
def test_online_powell_legged_short(tmp_path, load_example, name, robot, size):
    s = load_example(name).run(tmp_path, short=True, repeats=1, budget=2)
    assert s["robot"] == robot and len(s["parameters"]) == size and s["failures"] == 0
    (row,) = s["rows"]
    assert row["evaluations"] >= 2 and row["t_final_min"] == pytest.approx(
        row["evaluations"] * 5.0 / 60)
    assert 0 < row["v_final_cm_s"] <= row["v_max_cm_s"] + 1e-12
    assert len(s["paper_rows"]) == 6 and s["mean"]["paper_v_final_cm_s"]["n"] == 6
    table = (tmp_path / f"online_{robot}.csv").read_text().splitlines()
    assert table[0].startswith("exp,v_max_cm_s,t_max_min,v_final_cm_s,t_final_min")
    assert (tmp_path / f"online_{robot}.png").stat().st_size > 1000


def test_speed_vs_frequency_short(tmp_path, load_example):
    mod = load_example("57_speed_vs_frequency.py")
    s = mod.run(tmp_path, short=True)
    assert s["frequencies_hz"] == [0.2, 0.4] and s["trials"] == 2 and s["failures"] == 0
    assert set(s["fits"]) == {"A", "B"}
    for f in s["fits"].values():
        assert len(f["mean_cm_s"]) == 2 and all(v >= 0 for v in f["mean_cm_s"])
        assert f["slope"] == pytest.approx((f["mean_cm_s"][1] - f["mean_cm_s"][0]) / 0.2)
    rows = (tmp_path / "speed_vs_frequency.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2
    # gaits from an example 56 summary: its two best final gaits, checked against the space
    summary = {"rows": [{"v_final_cm_s": 1.0}, {"v_final_cm_s": 3.0}, {"v_final_cm_s": 2.0}],
               "finals": [[0.1, 0.2, 0.3, 0.4, 0.5], [0.2, 0.3, 0.4, 0.5, 0.6], [0.3] * 5]}
    path = tmp_path / "s56.json"
    path.write_text(json.dumps(summary))
    gaits = mod.load_gaits(path)
    assert gaits == {"A": (0.2, 0.3, 0.4, 0.5, 0.6), "B": (0.3,) * 5}


@pytest.mark.parametrize(("args", "message"), [
    (["--repeats", "0"], "--repeats"),
    (["--workers", "0"], "--workers must be >= 1"),
    (["--gaits", "missing.json"], "missing.json"),
])
def test_bad_arguments_are_one_line_errors(tmp_path, args, message):
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / "57_speed_vs_frequency.py"), "--out", str(tmp_path),
         *args], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in proc.stderr
    assert not any(tmp_path.iterdir())  # no half-written output
