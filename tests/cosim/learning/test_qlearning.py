import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cosim.learning.qlearning import (
    CheckpointError,
    DiscreteSpaces,
    LocomotionTask,
    QLearningError,
    QLearningRun,
    QSettings,
    TaskSettings,
    default_forward_angle,
    epsilon_greedy,
    forward_velocity,
    new_table,
    q_update,
    step_reward,
    thesis_settings,
)
from cosim.learning.qlearning._cli import main
from multibody import load_morphology


@pytest.mark.parametrize(
    "name, counts",
    [("minibot", (49, 9, 361)), ("tripod", (343, 27, 6859)), ("quadropod", (2401, 81, 130321))],
)
def test_counts_match_the_thesis(name, counts, capsys):
    lo, hi = LocomotionTask.joint_bounds(load_morphology(name))
    sp = DiscreteSpaces(tuple(lo), tuple(hi), 7)
    assert (sp.n_states, sp.n_actions, sp.n_pairs) == counts
    assert int(sp.valid_table().sum()) == counts[2]  # the enumerated masks agree
    assert main(["counts", name]) == 0
    out = capsys.readouterr().out
    assert f"{counts[0]} states, {counts[1]} actions, {counts[2]} state-action pairs" in out


def test_lizard_table_is_refused_but_its_counts_are_known():
    lo, hi = LocomotionTask.joint_bounds(load_morphology("lizard"))
    sp = DiscreteSpaces(tuple(lo), tuple(hi))
    # thesis 6.5.4: 117649 states, 729 actions; its 85,766,121 is |S| x |A| (valid: 19^6)
    assert (sp.n_states, sp.n_actions, sp.n_states * sp.n_actions) == (117649, 729, 85_766_121)
    assert sp.n_pairs == 19**6
    assert sp.valid_mask(0).sum() == 2**6  # per-state masks still work without the table
    with pytest.raises(QLearningError, match="too large"):
        sp.valid_table()


@settings(max_examples=100, deadline=None)
@given(
    n=st.integers(1, 4),
    levels=st.integers(2, 9),
    data=st.data(),
)
def test_valid_actions_never_leave_the_range(n, levels, data):
    lo = np.array(data.draw(st.lists(st.floats(-3, 0), min_size=n, max_size=n)))
    hi = lo + np.array(data.draw(st.lists(st.floats(0.1, 3), min_size=n, max_size=n)))
    sp = DiscreteSpaces(tuple(lo), tuple(hi), levels)
    lv = np.array(data.draw(st.lists(st.integers(0, levels - 1), min_size=n, max_size=n)))
    s = sp.encode(lv)
    assert np.array_equal(sp.decode(s), lv)
    mask = sp.valid_mask(s)
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32)))
    table = new_table(sp.valid_table(), 5.0)
    for a in np.flatnonzero(mask):
        nxt = lv + sp.action_vector(a)
        assert np.all((nxt >= 0) & (nxt <= levels - 1))
        q = sp.positions(nxt)
        assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
        assert np.array_equal(sp.discretise(q), nxt)
    for a in np.flatnonzero(~mask):
        nxt = lv + sp.action_vector(a)
        assert np.any((nxt < 0) | (nxt > levels - 1))
    # per-module masks (Gymnasium) multiply out to the joint mask
    mm = sp.module_masks(lv)
    joint = np.array([all(mm[i, d + 1] for i, d in enumerate(sp.action_vector(a)))
                      for a in range(sp.n_actions)])
    assert np.array_equal(joint, mask)
    for eps in (0.0, 1.0, 0.3):
        a = epsilon_greedy(table, s, mask, eps, rng)
        assert mask[a]


def test_discretise_takes_the_nearest_level_and_the_corners_beyond():
    sp = DiscreteSpaces((-math.pi / 2,), (math.pi / 2,), 7)  # 30 deg steps
    deg = np.radians
    assert sp.discretise(np.array([deg(-14.9)]))[0] == 3
    assert sp.discretise(np.array([deg(15.1)]))[0] == 4
    assert sp.discretise(np.array([deg(-120.0)]))[0] == 0
    assert sp.discretise(np.array([deg(95.0)]))[0] == 6


def test_update_rule_against_a_hand_computed_two_step_example():
    # states A=0, B=1; in A only action 0 is valid, in B actions 0 and 1
    valid = np.array([[True, False], [True, True]])
    table = new_table(valid, 20.0)
    alpha, gamma = 0.1, 0.9
    # step 1: A --0--> B, r = 1.5: 20 + 0.1 (1.5 + 0.9 * 20 - 20) = 19.95
    assert q_update(table, 0, 0, 1.5, 1, False, alpha, gamma) == pytest.approx(19.95, abs=1e-12)
    # step 2: B --1--> A, r = 0.5, max Q(A) = 19.95 (the invalid -inf never wins):
    # 20 + 0.1 (0.5 + 0.9 * 19.95 - 20) = 19.8455
    assert q_update(table, 1, 1, 0.5, 0, False, alpha, gamma) == pytest.approx(19.8455, abs=1e-12)
    # a flip: terminal, reward only: 20 + 0.1 (-1 - 20) = 17.9
    assert q_update(table, 1, 0, -1.0, 0, True, alpha, gamma) == pytest.approx(17.9, abs=1e-12)
    assert table[0, 1] == -np.inf
    with pytest.raises(QLearningError, match="not valid"):
        q_update(table, 0, 1, 1.0, 1, False, alpha, gamma)


def test_reward_and_robot_frame_velocity():
    assert step_reward(0.03, False, 1.0) == pytest.approx(math.exp(0.03), rel=1e-15)
    assert step_reward(5.0, True, 1.0) == -1.0
    # heading 90 deg: a world +y displacement is the robot's +x
    v, vf = forward_velocity(np.zeros(3), np.array([0.0, 0.02, 0.0]), math.pi / 2, 0.5, 0.0)
    assert v == pytest.approx([0.04, 0.0], abs=1e-15) and vf == pytest.approx(0.04, abs=1e-15)
    _, vf60 = forward_velocity(np.zeros(3), np.array([0.01, 0.0, 0.0]), 0.0, 1.0, math.pi / 3)
    assert vf60 == pytest.approx(0.005, abs=1e-15)
    # Y-bot: towards the heads along the spine, 60 deg in the first head's frame
    assert default_forward_angle(load_morphology("ybot")) == pytest.approx(math.pi / 3, abs=1e-9)
    assert default_forward_angle(load_morphology("minibot")) == 0.0


def _short(period=2.0, episode=1.0, **kw):
    return thesis_settings(
        "minibot", learning_period=period, eval_every=1, eval_duration=0.5,
        task={"episode_duration": episode}, **kw,
    )


def test_a_run_is_reproducible_from_its_seed():
    a = QLearningRun(_short(), seed=7).run()
    b = QLearningRun(_short(), seed=7).run()
    c = QLearningRun(_short(), seed=8).run()
    assert np.array_equal(a.table, b.table) and a.episode_rows == b.episode_rows
    assert a.eval_rows == b.eval_rows and a.steps == b.steps > 5
    assert not np.array_equal(a.table, c.table)
    # values moved off Q0 only where visited, invalid pairs stay -inf
    valid = a.task.spaces.valid_table()
    assert np.all(a.table[valid & (a.visits == 0)] == 20.0) and np.all(a.table[a.visits > 0] < 20.0)
    assert np.all(np.isneginf(a.table[~valid])) and not np.any(a.visits[~valid])
    assert a.learn_time >= 2.0 - 1e-9


def test_checkpoint_resume_in_process_and_refusals(tmp_path):
    full = QLearningRun(_short(), seed=2).run()
    part = QLearningRun(_short(), seed=2, out_dir=tmp_path)
    part.run(max_episodes=1)
    resumed = QLearningRun(_short(), seed=2, out_dir=tmp_path)
    assert resumed.resumed_from == 1
    resumed.run()
    assert np.array_equal(full.table, resumed.table)
    assert full.episode_rows == resumed.episode_rows and full.eval_rows == resumed.eval_rows
    with pytest.raises(CheckpointError, match="other settings"):
        QLearningRun(_short(period=3.0), seed=2, out_dir=tmp_path)
    with pytest.raises(CheckpointError, match="another seed"):
        QLearningRun(_short(), seed=3, out_dir=tmp_path)
    s = resumed.write_outputs(tmp_path)
    assert s["counts"]["state_action_pairs"] == 361
    for f in ("qlearning_episodes.csv", "qlearning_greedy.csv", "qlearning_curves.png"):
        assert (tmp_path / f).stat().st_size > 100
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: QSettings(alpha=0.0), "alpha"),
        (lambda: QSettings(epsilon=1.5), "epsilon"),
        (lambda: TaskSettings(step_time_limit=0.001), "control_period"),
        (lambda: TaskSettings(levels=1), "levels"),
        (lambda: LocomotionTask(TaskSettings(configuration="no_such_robot")), "no_such_robot"),
        (lambda: DiscreteSpaces((0.0,), (0.0,)), "upper bound"),
    ],
)
def test_bad_settings_name_the_value(make, match):
    with pytest.raises(QLearningError, match=match):
        make()


def test_cli_bad_arguments_exit_2(capsys, tmp_path):
    with pytest.raises(SystemExit) as e:
        main(["learn", "minibot", "--out", str(tmp_path), "--period", "-3"])
    assert e.value.code == 2
    assert main(["learn", "no_such_robot", "--out", str(tmp_path / "x")]) == 2
    assert "no_such_robot" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_learn_command_takes_the_reward_options(tmp_path):
    import json

    args = ["learn", "minibot", "--out", str(tmp_path), "--period", "2", "--episode", "1",
            "--eval-every", "5", "--eval-duration", "1", "--q0", "10",
            "--velocity-scale", "100"]  # fmt: skip
    assert main(args) == 0
    s = json.loads((tmp_path / "qlearning_summary.json").read_text())
    assert s["settings"]["q"]["q0"] == 10.0
    assert s["settings"]["task"]["velocity_scale"] == 100.0
