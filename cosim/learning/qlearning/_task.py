"""The locomotion task of thesis 6.4 on a simulated robot: steps, reward, flips.

One learning step sends new set-points, then advances the robot in control periods until every
module is within ``reach_tolerance`` of its set-point or ``step_time_limit`` has passed
(Algorithm 5, line 7). The reward is ``exp(v_f)`` (eq. 6.23), ``v_f`` the marker's velocity over
the step along the robot's forward direction, expressed in the robot frame at the start of the
step (eq. 6.22); a flipped robot ends the episode with reward -1 (flipped: its bodies' start
"up" axes point below horizontal on average, :meth:`LocomotionTask.uprightness`). Both
Q-learning and the Gymnasium environment use this module.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from cosim.learning.qlearning._spaces import DiscreteSpaces
from cosim.learning.qlearning.errors import QLearningError
from multibody import (
    Morphology,
    RobotSim,
    SimSettings,
    SimulationDiverged,
    build_robot,
    load_morphology,
)

__all__ = [
    "FLIP_REWARD",
    "LocomotionTask",
    "StepOutcome",
    "TaskSettings",
    "default_forward_angle",
    "forward_velocity",
    "step_reward",
]

FLIP_REWARD = -1.0
"""Reward of the step that flips the robot over (thesis 6.4.4)."""


@dataclass(frozen=True)
class TaskSettings:
    """Settings of the locomotion task (R: reconstructed, the thesis's Table 6.1 is lost).

    Parameters
    ----------
    configuration : str
        A ``multibody.MORPHOLOGIES`` name or a morphology file.
    levels : int
        Discrete positions per module between its bounds (thesis: 7).
    control_period : float
        How often the step's end condition is checked, s (R: 10 ms, the controller period).
    step_time_limit : float
        Longest learning step, s (R: 0.25 s; a 60 deg level change takes the S3003 0.23 s).
    reach_tolerance : float
        A module has reached its set-point within this angle, rad (R: 3 deg).
    episode_duration : float
        An episode that has not flipped is cut (truncated) after this simulated time, s (R: 15 s,
        the thesis's speed-sampling interval).
    velocity_scale : float
        Reward ``exp(velocity_scale * v_f)`` with ``v_f`` in m/s (R: 1 s/m, i.e. v in m/s,
        "in the range [-1, 1]").
    forward_angle : float or None
        Forward direction in the robot frame, rad from its x axis (the first part's axis at the
        start); ``None``: :func:`default_forward_angle` (Y-bot: towards the heads, eq. 6.26).
    cof : float
        Ground friction coefficient.
    contact : str
        A ``multibody.CONTACT_MODELS`` name.
    """

    configuration: str = "minibot"
    levels: int = 7
    control_period: float = 0.01
    step_time_limit: float = 0.25
    reach_tolerance: float = math.radians(3.0)
    episode_duration: float = 15.0
    velocity_scale: float = 1.0
    forward_angle: float | None = None
    cof: float = 0.8
    contact: str = "default"

    def __post_init__(self) -> None:
        positive = ("control_period", "step_time_limit", "reach_tolerance", "episode_duration")
        for k in positive:
            v = getattr(self, k)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise QLearningError(f"TaskSettings.{k} must be a finite number > 0, got {v!r}")
        if self.step_time_limit < self.control_period:
            raise QLearningError(
                f"TaskSettings.step_time_limit ({self.step_time_limit} s) must be at least the "
                f"control_period ({self.control_period} s)"
            )
        if int(self.levels) != self.levels or self.levels < 2:
            raise QLearningError(f"TaskSettings.levels must be an integer >= 2, got {self.levels}")
        if not math.isfinite(self.velocity_scale):
            raise QLearningError(
                f"TaskSettings.velocity_scale must be finite, got {self.velocity_scale!r}"
            )

    def as_dict(self) -> dict:
        """JSON-ready copy."""
        return asdict(self)


@dataclass(frozen=True)
class StepOutcome:
    """What one learning step did.

    Parameters
    ----------
    reward : float
        ``exp(velocity_scale * v_f)``, or -1 on a flip.
    velocity : ndarray, shape (2,)
        Marker velocity over the step in the robot frame at its start, m/s.
    forward_velocity : float
        Its component along the forward direction, m/s.
    duration : float
        Simulated duration of the step, s.
    reached : bool
        Every module reached its set-point (otherwise the time limit ended the step).
    flipped : bool
        The robot flipped over (or the simulation diverged: ``diverged``).
    diverged : bool
        The simulation raised ``SimulationDiverged`` (treated as a flip).
    """

    reward: float
    velocity: np.ndarray
    forward_velocity: float
    duration: float
    reached: bool
    flipped: bool
    diverged: bool = False


def default_forward_angle(morph: Morphology) -> float:
    """Forward direction of a configuration in its robot frame, rad.

    The robot frame is the first part's frame at the start (its x axis along the first module).
    Robots with a ``spine`` and a ``tail`` module (Y-bot) crawl from the tail towards the spine's
    hub end, the thesis's "combination of v_x and v_y" (eq. 6.26, R): for the shipped Y-bot 60
    deg, ``v_f = 0.5 v_x + 0.87 v_y``. Every other robot: 0 (v_x, thesis 6.4.4).
    """
    names = set(morph.module_names)
    if {"spine", "tail"} <= names:
        poses = morph.segment_poses()
        d = poses[("spine", "a")][:3, 3] - poses[("tail", "a")][:3, 3]
        return float(math.atan2(d[1], d[0]))
    return 0.0


def forward_velocity(
    p0: np.ndarray, p1: np.ndarray, heading0: float, dt: float, forward_angle: float
) -> tuple[np.ndarray, float]:
    """Velocity over a step in the robot frame at its start, and its forward component.

    ``v = R(heading0)^T (p1 - p0) / dt`` in the horizontal plane (eq. 6.22, R: the extraction
    lost the equation's rotation; this is the rotation into the frame before the action).

    Parameters
    ----------
    p0, p1 : ndarray
        Marker positions before and after the step, m (x, y used).
    heading0 : float
        Heading before the step, rad.
    dt : float
        Step duration, s.
    forward_angle : float
        Forward direction in the robot frame, rad.

    Returns
    -------
    v : ndarray, shape (2,)
        m/s in the robot frame.
    v_f : float
        m/s along the forward direction.
    """
    d = (np.asarray(p1, dtype=float)[:2] - np.asarray(p0, dtype=float)[:2]) / dt
    c, s = math.cos(heading0), math.sin(heading0)
    v = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    return v, float(v[0] * math.cos(forward_angle) + v[1] * math.sin(forward_angle))


def step_reward(v_f: float, flipped: bool, velocity_scale: float) -> float:
    """``exp(velocity_scale v_f)`` (eq. 6.23), or -1 when the step flipped the robot."""
    return FLIP_REWARD if flipped else math.exp(velocity_scale * v_f)


class LocomotionTask:
    """A robot, its discrete spaces and the step rule of Algorithm 5.

    Parameters
    ----------
    settings : TaskSettings
        The task.
    sim : RobotSim, optional
        An already built robot of ``settings.configuration`` (built otherwise).
    """

    def __init__(self, settings: TaskSettings | None = None, sim: RobotSim | None = None) -> None:
        self.settings = settings or TaskSettings()
        s = self.settings
        try:
            morph = load_morphology(s.configuration)
        except Exception as exc:  # MorphologyError or a registry KeyError, with its message
            raise QLearningError(f"TaskSettings.configuration: {exc}") from exc
        self.sim = sim or build_robot(morph, SimSettings(cof=s.cof, contact=s.contact))
        self.morphology = self.sim.morphology
        lo, hi = self.joint_bounds(self.morphology)
        self.lower, self.upper = lo, hi
        self.spaces = DiscreteSpaces(tuple(lo), tuple(hi), s.levels)
        self.forward_angle = (
            default_forward_angle(self.morphology) if s.forward_angle is None else s.forward_angle
        )
        self._n_ctrl = max(1, int(round(s.step_time_limit / s.control_period)))
        self.targets = np.zeros(self.sim.n_joints)
        self.sim.reset()  # every body's "up" axis (its own frame) in the flat zero pose
        self._up_axes = [
            self.sim.body_pose(b)[0].T[:, 2] for b in range(len(self.sim.body_names))
        ]

    @staticmethod
    def joint_bounds(morph: Morphology) -> tuple[np.ndarray, np.ndarray]:
        """Servo ranges of the modules (joint order), rad."""
        servos = [morph.part(m).part_type.servo for m in morph.module_names]
        return np.array([sv.q_min for sv in servos]), np.array([sv.q_max for sv in servos])

    def uprightness(self) -> float:
        """Mean over the rigid bodies of the vertical component of each one's start "up" axis.

        1 flat as built, 0 on average on edge, -1 upside down. The robot counts as flipped
        below 0: one module bent upright at a bound (the Minibot's end segments stand vertical
        at +-90 deg) is not a flip, the whole robot on its back is.
        """
        sim = self.sim
        return float(
            np.mean([(sim.body_pose(b)[0] @ u)[2] for b, u in enumerate(self._up_axes)])
        )

    @property
    def time(self) -> float:
        """Simulated time since the last reset, s."""
        return self.sim.time

    def reset(self, level_vector: np.ndarray | None = None) -> np.ndarray:
        """Put the robot at rest on the ground at a state's positions (middle state if None).

        Returns the measured level vector.
        """
        if level_vector is None:
            q0 = np.zeros(self.sim.n_joints)
        else:
            q0 = self.spaces.positions(level_vector)
        self.sim.reset(q0)
        self.targets = self.sim.joint_positions().copy() if level_vector is None else q0
        return self.spaces.discretise(self.sim.joint_positions())

    def step(self, targets: np.ndarray, on_tick=None) -> StepOutcome:
        """Send set-points ``targets`` (rad) and advance until reached or the time limit.

        Parameters
        ----------
        targets : ndarray
            Set-points, rad (clipped to the servo ranges by the robot).
        on_tick : callable, optional
            Called after every control period with the simulation (the environment feeds its
            links there).
        """
        s, sim = self.settings, self.sim
        self.targets = np.clip(np.asarray(targets, dtype=float), self.lower, self.upper)
        p0, h0, _ = sim.marker_state()
        t0 = sim.time
        sim.set_targets(self.targets)
        reached = False
        try:
            for _ in range(self._n_ctrl):
                sim.advance(s.control_period)
                if on_tick is not None:
                    on_tick(sim)
                if np.all(np.abs(sim.joint_positions() - self.targets) <= s.reach_tolerance):
                    reached = True
                    break
        except SimulationDiverged:
            dt = max(sim.time - t0, s.control_period)
            return StepOutcome(FLIP_REWARD, np.zeros(2), 0.0, dt, False, True, True)
        p1 = sim.marker_state()[0]
        dt = sim.time - t0
        v, v_f = forward_velocity(p0, p1, h0, dt, self.forward_angle)
        flipped = self.uprightness() < 0.0
        r = step_reward(v_f, flipped, s.velocity_scale)
        return StepOutcome(r, v, v_f, dt, reached, flipped)
