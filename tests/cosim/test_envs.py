import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import cosim.learning.envs
from cosim.learning.envs import ENV_IDS, LocomotionEnv, env_id
from cosim.learning.qlearning import QLearningError, TaskSettings
from cosim.links import LinkSettings
from multibody import MORPHOLOGIES

ROOT = Path(__file__).resolve().parents[2]
FAST = TaskSettings(step_time_limit=0.02)  # 2 control periods per step: API, not physics


def test_one_id_per_shipped_configuration():
    assert set(ENV_IDS) == {env_id(n) for n in MORPHOLOGIES.names()}
    assert "loco_cosim/Minibot-v0" in ENV_IDS and "loco_cosim/YamorSnake-v0" in ENV_IDS
    assert cosim.learning.envs.register_envs() == ENV_IDS  # idempotent


@pytest.mark.parametrize("eid", ENV_IDS)
def test_check_env_and_a_random_agent(eid):
    env = gym.make(eid, task=FAST)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()
    env = gym.make(eid, task=FAST)
    obs, info = env.reset(seed=11)
    n = env.unwrapped.n_modules
    assert obs.shape == (2 * n + 3,) and len(info["action_mask"]) == n
    for _ in range(100):
        a = env.action_space.sample(mask=info["action_mask"])
        obs, r, term, trunc, info = env.step(a)
        assert env.observation_space.contains(obs) and np.isfinite(r)
        assert r == -1.0 if term else r > 0.0
        if term or trunc:
            obs, info = env.reset()


def test_continuous_with_delayed_lossy_neighbours_passes_check_env():
    link = LinkSettings(delay=0.05, loss=0.2)
    env = gym.make(
        "loco_cosim/Ybot-v0", action_type="continuous", neighbours=True, link=link, task=FAST
    )
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (4 + 4 + 3 + 2 * 2 * 4,)  # Y-bot graph: hub ring of 3 + spine-tail


def test_reset_seed_reproduces_the_episode():
    def roll(seed):
        env = LocomotionEnv("minibot", task=FAST)
        obs, info = env.reset(seed=seed)
        env.action_space.seed(seed)
        out = [obs]
        for _ in range(8):
            obs, r, term, trunc, info = env.step(env.action_space.sample(mask=info["action_mask"]))
            out.append(np.append(obs, r))
            if term or trunc:
                break
        return out

    a, b, c = roll(5), roll(5), roll(6)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0]) or not np.array_equal(a[-1], c[-1])


def test_masks_hold_modules_at_the_bounds():
    env = LocomotionEnv("minibot", task=TaskSettings(), random_start=False)
    _, info = env.reset(seed=0)
    for _ in range(5):  # push module 0 down to level 0
        _, _, term, _, info = env.step(np.array([0, 1]))
        if term:
            pytest.skip("flipped while bending")
    assert info["levels"][0] == 0 and list(info["action_mask"][0]) == [0, 1, 1]
    _, _, _, _, info = env.step(np.array([0, 1]))  # an invalid move holds the module
    assert info["levels"][0] == 0
    lo = env.task.lower[0]
    assert env.task.targets[0] == pytest.approx(lo, abs=1e-12)


def test_link_delay_and_loss_reach_the_observation():
    def neighbour_obs(link):
        task = TaskSettings(step_time_limit=0.1)
        env = LocomotionEnv("minibot", task=task, neighbours=True, link=link, random_start=False)
        env.reset(seed=1)
        rows = []
        for _ in range(3):
            obs, *_ = env.step(np.array([2, 0]))
            # own q; then per directed edge (source -> receiver) the source's (q, qd):
            # [q0, qd0] as module 1 receives it, [q1, qd1] as module 0 receives it
            rows.append((obs[0:2].copy(), obs[7:11].copy()))
        return rows

    direct = neighbour_obs(LinkSettings())
    # direct link: each module sees the other's current angle
    assert direct[-1][1][0] == pytest.approx(direct[-1][0][0], abs=1e-6)
    assert direct[-1][1][2] == pytest.approx(direct[-1][0][1], abs=1e-6)
    delayed = neighbour_obs(LinkSettings(delay=0.05))
    assert abs(delayed[0][1][0] - delayed[0][0][0]) > 1e-3  # 50 ms old while moving
    lost = neighbour_obs(LinkSettings(loss=1.0))
    assert all(np.all(r[1] == 0.0) for r in lost)  # nothing arrives


def test_bad_arguments_are_refused():
    with pytest.raises(QLearningError, match="action_type"):
        LocomotionEnv("minibot", action_type="joystick")
    env = LocomotionEnv("minibot")
    env.reset(seed=0)
    with pytest.raises(QLearningError, match="discrete action"):
        env.step(np.array([3, 0]))


def test_make_with_module_prefix_from_a_fresh_interpreter():
    code = (
        "import gymnasium as gym; e = gym.make('cosim.learning.envs:loco_cosim/Minibot-v0');"
        "o, i = e.reset(seed=0); print(o.shape)"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "(7,)" in out.stdout
