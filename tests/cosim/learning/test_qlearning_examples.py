import json

import pytest


def _check(s, tmp_path, name, counts):
    assert s["short"] is True and s["complete"] is True
    c = s["counts"]
    assert (c["states"], c["actions"], c["state_action_pairs"]) == counts
    assert tuple(s["thesis"]["counts"]) == counts
    run = s["runs"][0]
    assert run["learn_time_s"] >= 20.0 - 1e-9 and run["steps"] > 10
    fe = run["final_eval"]
    assert fe["duration_s"] > 0 and set(fe["oscillation"]) == set(run["oscillation_names"])
    sine = s["evolved_sine_here"]
    assert sine["evaluations"] == 3 and sine["failures"] < 3  # the sine gait ran on this plant
    assert sine["contact_corners"] == "bottom"  # the learning task's "default" contact preset
    assert s["thesis_evolved_sine_cm_s"] > 3.0
    for f in ("qlearning_curves.png", "qlearning_eval.png", "qlearning_episodes.csv"):
        assert (tmp_path / "seed0" / f).stat().st_size > 100
    saved = json.loads((tmp_path / f"qlearning_{name}.json").read_text())
    assert saved["counts"] == c
    assert run["settings"]["task"]["velocity_scale"] == s["velocity_scale"]
    assert run["settings"]["q"]["q0"] == s["q0"]


def test_minibot_short(tmp_path, load_example, capsys):
    s = load_example("70_qlearning_minibot.py").run(tmp_path, short=True, seeds=(0,), workers=0)
    _check(s, tmp_path, "minibot", (49, 9, 361))
    assert "minibot: 49 states, 9 actions, 361 state-action pairs" in capsys.readouterr().out


def test_reward_scale_and_q0_reach_the_learner(tmp_path, load_example):
    ex = load_example("70_qlearning_minibot.py")
    s = ex.run(tmp_path, short=True, seeds=(0,), workers=0, velocity_scale=100.0, q0=10.0)
    _check(s, tmp_path, "minibot", (49, 9, 361))
    assert s["velocity_scale"] == 100.0 and s["q0"] == 10.0
    with pytest.raises(SystemExit) as e:  # a non-positive scale is refused before any work
        ex.reproduce_cli(ex.run, "x", ["--out", str(tmp_path / "bad"), "--velocity-scale", "0"])
    assert e.value.code == 2 and not (tmp_path / "bad").exists()
    for bad in (["--q0", "-1"], ["--q0", "inf"], ["--velocity-scale", "nan"]):
        with pytest.raises(SystemExit) as e:
            ex.reproduce_cli(ex.run, "x", ["--out", str(tmp_path / "bad"), *bad])
        assert e.value.code == 2 and not (tmp_path / "bad").exists()


@pytest.mark.slow
def test_tripod_short(tmp_path, load_example):
    s = load_example("71_qlearning_tripod.py").run(tmp_path, short=True, seeds=(0,), workers=0)
    _check(s, tmp_path, "tripod", (343, 27, 6859))
