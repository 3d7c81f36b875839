"""Gymnasium environment of modular-robot locomotion (the Q-learning task of thesis ch. 6).

Observation (``float32``): joint angles (rad) and velocities (rad/s) of the ``n`` modules, the
marker part's roll, pitch and heading (rad, relative to the start) and, with
``neighbours=True``, for every directed edge ``j -> i`` of the module graph the angle and
velocity of module ``j`` as module ``i`` receives them over a :class:`cosim.links.Link`
(delay, jitter, loss, policy configurable; sampled and read every control period).

Actions: ``"discrete"`` is ``MultiDiscrete([3] * n)``, component ``k`` moving module ``k`` by
``k - 1`` levels of the Q-learning grid (7 levels between the bounds by default); a move past
a bound holds the module there, and ``info["action_mask"]`` (a tuple of ``int8`` arrays of
length 3, one per module; ``action_space.sample(mask=...)`` accepts it) marks the valid moves.
``"continuous"`` is a ``Box`` of set-points (rad) between the servo bounds. Either way a step
ends when every module has reached its set-point or at the time limit, the reward is
``exp(v_f)`` (``-1`` and ``terminated`` on a flip) and ``truncated`` comes after the episode
duration, as in :class:`cosim.learning.qlearning.LocomotionTask`.
"""

from __future__ import annotations

import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from cosim.learning.qlearning import LocomotionTask, QLearningError, TaskSettings
from cosim.links import Link, LinkSettings

__all__ = ["ACTION_TYPES", "LocomotionEnv"]

ACTION_TYPES = ("discrete", "continuous")
_QD_MAX = 50.0  # rad/s, observation bound (servos reach about 5-7 rad/s)


class LocomotionEnv(gym.Env):
    """Locomotion of a shipped (or file) configuration, stepped like Q-learning.

    Parameters
    ----------
    configuration : str
        A ``multibody.MORPHOLOGIES`` name or a morphology file.
    action_type : {"discrete", "continuous"}
        ``MultiDiscrete([3] * n)`` level moves or ``Box`` set-points.
    task : TaskSettings, optional
        Step rule, reward, discretisation; its ``configuration`` is replaced by the argument.
    neighbours : bool
        Append the neighbour states the links deliver to the observation.
    link : LinkSettings, optional
        Settings of every neighbour link (default: a direct link).
    random_start : bool
        Start each episode at a random state of the grid (thesis Algorithm 5); robots with
        closed kinematic loops always start at zero angles.
    render_mode : None
        No rendering (``multibody.render`` draws clips offline).
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        configuration: str = "minibot",
        action_type: str = "discrete",
        task: TaskSettings | None = None,
        neighbours: bool = False,
        link: LinkSettings | None = None,
        random_start: bool = True,
        render_mode: str | None = None,
    ) -> None:
        if action_type not in ACTION_TYPES:
            raise QLearningError(
                f"LocomotionEnv: action_type must be one of {ACTION_TYPES}, got {action_type!r}"
            )
        if render_mode is not None:
            raise QLearningError(f"LocomotionEnv: no render modes, got {render_mode!r}")
        settings = replace(task or TaskSettings(), configuration=configuration)
        self.task = LocomotionTask(settings)
        self.render_mode = None
        self.action_type = action_type
        self.neighbours = bool(neighbours)
        self.link_settings = link or LinkSettings()
        self.random_start = bool(random_start) and not self.task.morphology.has_loops
        morph = self.task.morphology
        names = morph.module_names
        index = {m: i for i, m in enumerate(names)}
        _, edges = morph.connection_graph()
        self.edges = tuple(
            (index[a], index[b]) for u, v in edges for a, b in ((u, v), (v, u))
        )  # (source j, receiver i)
        n = self.task.sim.n_joints
        self.n_modules = n
        lo, hi = self.task.lower, self.task.upper
        obs_lo = [np.full(n, -math.pi), np.full(n, -_QD_MAX), np.full(3, -math.pi)]
        obs_hi = [np.full(n, math.pi), np.full(n, _QD_MAX), np.full(3, math.pi)]
        if self.neighbours:
            k = len(self.edges)
            obs_lo.append(np.tile([-math.pi, -_QD_MAX], k))
            obs_hi.append(np.tile([math.pi, _QD_MAX], k))
        self._obs_lo = np.concatenate(obs_lo).astype(np.float32)
        self._obs_hi = np.concatenate(obs_hi).astype(np.float32)
        self.observation_space = spaces.Box(self._obs_lo, self._obs_hi, dtype=np.float32)
        if action_type == "discrete":
            self.action_space = spaces.MultiDiscrete(np.full(n, 3, dtype=np.int64))
        else:
            self.action_space = spaces.Box(lo.astype(np.float32), hi.astype(np.float32))
        self._levels = np.zeros(n, dtype=np.int64)
        self._links: list[Link] = []
        self._received = np.zeros((len(self.edges), 2))
        self._tick = 0

    # ------------------------------------------------------------------ links
    def _new_links(self) -> None:
        self._links = []
        for j, i in self.edges:
            seed = int(self.np_random.integers(2**63))
            self._links.append(
                Link(f"m{j}", f"m{i}", self.link_settings, self.task.settings.control_period, 2,
                     np.random.default_rng(seed))
            )
        self._received[:] = 0.0
        self._tick = 0

    def _feed_links(self, sim, advance: bool = True) -> None:
        """Sample every link at the current tick and read what it delivers (each period)."""
        self._tick += int(advance)
        if not self._links:
            return
        q, qd = sim.joint_positions(), sim.read_sensors().qd
        for k, ((j, _), link) in enumerate(zip(self.edges, self._links, strict=True)):
            link.sample(self._tick, np.array([q[j], qd[j]]))
            link.read(self._tick, self._received[k])

    # ------------------------------------------------------------------ gymnasium API
    def _observation(self) -> np.ndarray:
        s = self.task.sim.read_sensors()
        parts = [s.q, s.qd, np.array([s.roll, s.pitch, s.heading])]
        if self.neighbours:
            parts.append(self._received.reshape(-1))
        obs = np.concatenate(parts).astype(np.float32)
        return np.clip(obs, self._obs_lo, self._obs_hi)

    def _info(self, **extra) -> dict:
        masks = self.task.spaces.module_masks(self._levels).astype(np.int8)
        info = {
            "action_mask": tuple(masks),
            "levels": self._levels.copy(),
            "time": self.task.time,
            "position": self.task.sim.marker_state()[0],
        }
        info.update(extra)
        return info

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode (reproducible from ``seed``); returns ``(observation, info)``."""
        super().reset(seed=seed)
        sp = self.task.spaces
        if self.random_start:
            lv = self.np_random.integers(0, sp.levels, sp.n_modules)
            self._levels = self.task.reset(lv)
        else:
            self._levels = self.task.reset(None)
        self._new_links()
        self._feed_links(self.task.sim, advance=False)  # tick 0: the start state is sent
        return self._observation(), self._info()

    def step(self, action):
        """Apply an action until the targets are reached or the time limit; Gymnasium 5-tuple."""
        sp = self.task.spaces
        if self.action_type == "discrete":
            a = np.asarray(action, dtype=np.int64).reshape(-1)
            if a.shape != (self.n_modules,) or np.any((a < 0) | (a > 2)):
                raise QLearningError(
                    f"LocomotionEnv.step: a discrete action is {self.n_modules} values in "
                    f"{{0, 1, 2}}, got {action!r}"
                )
            goal = np.clip(self._levels + a - 1, 0, sp.levels - 1)
            targets = sp.positions(goal)
        else:
            targets = np.asarray(action, dtype=float).reshape(-1)
            if targets.shape != (self.n_modules,) or not np.all(np.isfinite(targets)):
                raise QLearningError(
                    f"LocomotionEnv.step: a continuous action is {self.n_modules} finite "
                    f"set-points (rad), got {action!r}"
                )
        out = self.task.step(targets, on_tick=self._feed_links)
        self._levels = sp.discretise(self.task.sim.joint_positions())
        terminated = bool(out.flipped)
        end = self.task.settings.episode_duration - 1e-9
        truncated = (not terminated) and self.task.time >= end
        info = self._info(
            forward_velocity=out.forward_velocity,
            step_duration=out.duration,
            reached=out.reached,
            diverged=out.diverged,
        )
        return self._observation(), float(out.reward), terminated, bool(truncated), info
