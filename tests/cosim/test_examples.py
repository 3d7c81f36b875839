import json

import numpy as np
import pytest


def test_fig8_short(tmp_path, load_example):
    s = load_example("40_cosim_fig8_convergence.py").run(tmp_path, short=True)
    zero, hold = s["chain_zero"], s["chain_hold"]
    assert zero["comm_steps"] == [1, 10]
    # one message every 10 steps with "zero" couples 10x less often: several times the cycles
    assert zero["mean_cycles"][1] > 5 * zero["mean_cycles"][0]
    assert hold["mean_cycles"][1] < 2 * hold["mean_cycles"][0]  # holding keeps it fast
    assert hold["mean_cycles"][0] == pytest.approx(zero["mean_cycles"][0])  # k = 1: identical
    snake = s["snake_zero"]["mean_cycles"][0]
    assert snake is not None and zero["mean_cycles"][0] <= snake < 10  # the body settles later
    for f in ("fig8_convergence.png", "fig8_convergence.csv", "fig8_convergence.json"):
        assert (tmp_path / f).stat().st_size > 100
    saved = json.loads((tmp_path / "fig8_convergence.json").read_text())
    assert saved["short"] is True and saved["chain_zero"] == zero


def test_fig9_short(tmp_path, load_example):
    s = load_example("41_cosim_fig9_delay.py").run(tmp_path, short=True)
    hold = s["chain_hold"]["mean_error_rad"]
    assert s["chain_hold"]["delay_s"] == [0.0, 0.1, 0.3]
    assert hold[0] < hold[1] < hold[2]  # error grows with delay (0, 100, 300 ms)
    mx = s["chain_hold"]["max_error_rad"]
    assert all(m >= a for m, a in zip(mx, hold, strict=True))
    snake = s["snake_hold"]["mean_error_rad"][0]
    assert hold[0] < snake < 3 * hold[1]  # the body shows the delay's lag error too
    # the servos under contact give the joints lags of their own, not the oscillators' 2 pi / 5
    lags = np.array(s["snake_reference_lags_rad"][0])
    assert np.all(np.abs(lags - 2 * np.pi / 5) < 0.6) and np.ptp(lags) > 0.05
    for f in ("fig9_delay.png", "fig9_delay.csv", "fig9_delay.json"):
        assert (tmp_path / f).stat().st_size > 100


def test_evolution_ybot_short_and_resume(tmp_path, load_example):
    ex = load_example("50_evolution_ybot_sine.py")
    s = ex.run(tmp_path, short=True)
    assert s["evaluations"] == 4 + 3  # the elite keeps its fitness
    assert len(s["best_genome"]) == 13 and s["best_distance_m"] > 0.005
    best = [h["best_fitness"] for h in s["history"]]
    assert best[1] >= best[0]
    for f in ("evolution.png", "evolution_history.csv", "evolution.json"):
        assert (tmp_path / f).stat().st_size > 100
    again = ex.run(tmp_path, short=True)  # the finished checkpoint: nothing is re-evaluated
    assert again["history"] == s["history"]


def test_embodied_evolution_over_the_serial_board_short(tmp_path, load_example):
    s = load_example("51_embodied_evolution_board.py").run(tmp_path, short=True)
    assert s["evaluations_this_run"] == 3 + 2 and s["board_errors"] == 0
    assert s["marker_lost"] == 0
    assert max(s["distances_m"]) > 0.005  # the camera saw the robot crawl
    assert s["best_fitness"] == pytest.approx(max(s["distances_m"]) / s["d_max_m"])
    for f in ("embodied.png", "embodied_history.csv", "embodied.json", "embodied_checkpoint.json"):
        assert (tmp_path / f).stat().st_size > 100


def test_gait_searches_short(tmp_path, load_example):
    s53 = load_example("53_search_straight_ybot.py").run(tmp_path / "53", short=True)
    g = s53["best_gait"]
    assert g["amplitude"][0] == g["amplitude"][1] and g["phase"][:2] == [0.0, 0.0]  # mirrored
    assert s53["evaluations"] == 4 + 2 + 6
    s54 = load_example("54_search_default_gaits.py").run(tmp_path / "54", short=True)
    best = s54["robots"]["minibot"]
    assert best["best_metrics_seed0"]["upright"] in (True, False)
    for f in ("search.csv", "search.png", "search.json"):
        assert (tmp_path / "53" / f).stat().st_size > 100
        assert (tmp_path / "54" / "minibot" / f).stat().st_size > 100
