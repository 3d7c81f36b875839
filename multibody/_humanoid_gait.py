"""A model-based reference walk: footsteps, cart-table ZMP preview, leg IK; running a humanoid.

:func:`plan_walk` stands for the cart-table trajectories the thesis took from Monje et al.:
footsteps on a straight line, a ZMP reference on the support sole (moved linearly in double
support), the centre of mass from the preview servo (:mod:`multibody._zmp_preview`), swing
feet on cycloids, and the 10 driven leg joints from the analytic leg IK
(:mod:`multibody._leg_kinematics`) with the trunk upright at constant height; the pelvis is
placed so that the model's whole-body centre of mass (not only the cart) follows the plan.
:func:`run_trajectory` drives a :class:`HumanoidSim` with any joint trajectory (set-points
every 10 ms) and reports falls and speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from multibody._humanoid_build import HumanoidSim
from multibody._humanoid_model import HumanoidModel
from multibody._leg_kinematics import LegGeometry, leg_ik
from multibody._zmp_preview import PreviewSettings, ZmpPreview
from multibody.errors import SettingsError

#: The 10 driven joints in walking order (``oscillators.controllers.walking_joint_names``).
LEG_ORDER = tuple(f"{s}_{j}" for s in "rl" for j in ("hip_roll", "hip_pitch", "knee_pitch",
                                                      "ankle_pitch", "ankle_roll"))  # fmt: skip


@dataclass(frozen=True)
class WalkPlan:
    """Footsteps and timing of the reference walk.

    Parameters
    ----------
    step_length : float
        Forward distance between consecutive footholds, m (a stride is two steps).
    step_time : float
        Duration of one step (double support + single support), s; the gait period is two.
    double_support : float
        Double-support part of each step, s.
    step_height : float
        Swing-foot clearance, m.
    n_steps : int
        Steps (the last one brings the feet together).
    pelvis_height : float
        Pelvis (trunk frame) height above the ground while walking, m.
    foot_y : float
        Lateral position of each ankle from the mid-plane, m.
    zmp_inset : float
        The single-support ZMP reference lies this far inside the sole centre, towards the
        mid-plane, m (less sway; 0 puts it on the sole centre).
    crouch_time, settle_time : float
        From straight legs to the walking crouch, then standing still before the first step, s.
    end_time : float
        Standing after the last step, s.
    dt : float
        Sample time, s (the set-point interval).
    """

    step_length: float = 0.04
    step_time: float = 0.6
    double_support: float = 0.15
    step_height: float = 0.02
    n_steps: int = 12
    pelvis_height: float = 0.23
    foot_y: float = 0.040
    zmp_inset: float = 0.015
    crouch_time: float = 1.0
    settle_time: float = 0.5
    end_time: float = 1.0
    dt: float = 0.01

    def __post_init__(self) -> None:
        for name in ("step_time", "step_height", "pelvis_height", "foot_y", "crouch_time", "dt"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise SettingsError(f"WalkPlan.{name} must be > 0, got {v}")
        if not 0 < self.double_support < self.step_time:
            raise SettingsError(
                f"WalkPlan.double_support must be in (0, step_time = {self.step_time}), "
                f"got {self.double_support}"
            )
        if self.n_steps < 2:
            raise SettingsError(f"WalkPlan.n_steps must be >= 2, got {self.n_steps}")

    @property
    def period(self) -> float:
        """Gait period (two steps), s."""
        return 2 * self.step_time

    @property
    def walk_start(self) -> float:
        """Time of the first step's start, s."""
        return self.crouch_time + self.settle_time

    @property
    def duration(self) -> float:
        """Whole plan, s."""
        return self.walk_start + (self.n_steps + 1) * self.step_time + self.end_time


@dataclass
class ReferenceGait:
    """A planned walk (see :func:`plan_walk`); arrays per sample ``t``.

    Attributes
    ----------
    q : ndarray (n, 10)
        Joint set-points in :data:`LEG_ORDER`, rad.
    com : ndarray (n, 2)
        Planned centre of mass (x, y), m.
    zmp_ref, zmp : ndarray (n, 2)
        ZMP reference and the cart-table ZMP of the planned motion, m.
    ankles : dict
        ``"r"``/``"l"`` -> (n, 3) ankle positions, m.
    support : ndarray (n,) of str
        ``"rl"`` double support, ``"r"`` or ``"l"`` single support on that foot.
    """

    plan: WalkPlan
    preview: PreviewSettings
    t: np.ndarray
    q: np.ndarray
    com: np.ndarray
    zmp_ref: np.ndarray
    zmp: np.ndarray
    ankles: dict
    support: np.ndarray
    sole: tuple[float, float, float] = (0.0, 0.0, 0.0)  # (forward, length, width), m

    def support_polygon(self, k: int) -> np.ndarray:
        """Corners (x, y) of the support region at sample ``k`` (convex hull of the soles), m."""
        fwd, length, width = self.sole
        pts = []
        for side in self.support[k]:
            a = self.ankles[side][k]
            cx = a[0] + fwd
            pts += [(cx + sx * length / 2, a[1] + sy * width / 2)
                    for sx in (-1, 1) for sy in (-1, 1)]  # fmt: skip
        return _convex_hull(np.array(pts))

    def steady_window(self, n_periods: int = 2) -> tuple[float, float]:
        """(start, end) s of whole periods of steady walking (after the first two steps)."""
        p = self.plan
        start = p.walk_start + 2 * p.step_time
        end = start + n_periods * p.period
        last = p.walk_start + (p.n_steps - 1) * p.step_time
        if end > last + 1e-9:
            raise SettingsError(
                f"steady_window: {n_periods} periods of {p.period} s do not fit in "
                f"{p.n_steps} steps; plan more steps"
            )
        return start, end

    def joint(self, name: str) -> np.ndarray:
        """Set-points of one joint (rad)."""
        return self.q[:, LEG_ORDER.index(name)]

    def at(self, t: float) -> np.ndarray:
        """Set-points at time ``t`` (s), linear between samples, held after the end."""
        return np.array([np.interp(t, self.t, self.q[:, j]) for j in range(self.q.shape[1])])


def _convex_hull(p: np.ndarray) -> np.ndarray:
    pts = sorted(map(tuple, p))
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for q in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


def inside_polygon(point: np.ndarray, hull: np.ndarray, margin: float = 0.0) -> bool:
    """Whether ``point`` lies in the counter-clockwise convex ``hull``.

    It must be at least ``margin`` (m) inside every edge.
    """
    n = len(hull)
    for i in range(n):
        a, b = hull[i], hull[(i + 1) % n]
        edge = b - a
        normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)  # inward for CCW
        if (np.asarray(point) - a) @ normal < margin:
            return False
    return True


def _footsteps(plan: WalkPlan, t: np.ndarray, x0: float):
    """Ankle x/z per side, the support label and the ZMP reference (sole centres)."""
    n = t.size
    ax = {"r": np.full(n, x0), "l": np.full(n, x0)}
    az = {"r": np.zeros(n), "l": np.zeros(n)}
    support = np.full(n, "rl", dtype=object)
    # foothold x of each side after each step; the right foot starts
    land = []
    pos = {"r": x0, "l": x0}
    for k in range(plan.n_steps + 1):
        side = "r" if k % 2 == 0 else "l"
        other = "l" if side == "r" else "r"
        target = pos[other] + plan.step_length if k < plan.n_steps else pos[other]
        land.append((side, pos[side], target))
        pos[side] = target
    ts0 = plan.walk_start
    for k, (side, x_from, x_to) in enumerate(land):
        other = "l" if side == "r" else "r"
        t_ss = ts0 + k * plan.step_time + plan.double_support
        t_end = ts0 + (k + 1) * plan.step_time
        swing = (t >= t_ss) & (t < t_end)
        s = (t[swing] - t_ss) / (t_end - t_ss)
        ax[side][swing] = x_from + (x_to - x_from) * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
        az[side][swing] = plan.step_height * (1 - np.cos(2 * np.pi * s)) / 2
        ax[side][t >= t_end] = x_to
        support[swing] = other
    return ax, az, support, land


def _zmp_reference(plan: WalkPlan, t: np.ndarray, land, x0: float, fwd: float) -> np.ndarray:
    """ZMP reference (x, y).

    Between the feet standing, on the support sole in single support (``zmp_inset`` inside
    its centre), moved linearly over each double support.
    """
    y = {"r": -plan.foot_y + plan.zmp_inset, "l": plan.foot_y - plan.zmp_inset}
    # key points: (time, x, y)
    keys = [(0.0, x0 + fwd, 0.0), (plan.walk_start, x0 + fwd, 0.0)]
    feet = {"r": x0, "l": x0}
    for k, (side, _, x_to) in enumerate(land):
        other = "l" if side == "r" else "r"
        t0 = plan.walk_start + k * plan.step_time
        p = (feet[other] + fwd, y[other])
        keys += [(t0 + plan.double_support, *p), (t0 + plan.step_time, *p)]
        feet[side] = x_to
    t_last = plan.walk_start + len(land) * plan.step_time
    end = feet["r"] + fwd
    keys += [(t_last + plan.double_support, end, 0.0), (t[-1] + 1.0, end, 0.0)]
    kt = np.array([k[0] for k in keys])
    return np.column_stack([np.interp(t, kt, [k[1] for k in keys]),
                            np.interp(t, kt, [k[2] for k in keys])])  # fmt: skip


def plan_walk(model: HumanoidModel, plan: WalkPlan | None = None,
              preview: PreviewSettings | None = None) -> ReferenceGait:  # fmt: skip
    """Plan a straight walk of ``model`` (see the module docstring).

    The cart height of the preview defaults to the model's centre-of-mass height in the
    walking crouch.
    """
    plan = plan or WalkPlan()
    geo = LegGeometry.of(model)
    ankle_h = model.dimensions["leg_link4"]
    fwd = model.foot.forward
    dt = plan.dt
    t = np.arange(0.0, plan.duration + 1e-9, dt)
    n = t.size
    zp = plan.pelvis_height - ankle_h  # hip-to-ankle height in the crouch
    q_crouch = _pose_ik(geo, {"r": np.array([0.0, -plan.foot_y, -zp]),
                              "l": np.array([0.0, plan.foot_y, -zp])})  # fmt: skip
    com_off = model.com(q_crouch)  # CoM relative to the pelvis in the crouch
    if preview is None:
        preview = PreviewSettings(dt=dt, z_c=plan.pelvis_height + float(com_off[2]))
    x0 = 0.0  # start ankles; the pelvis is placed to put the CoM above the sole centres
    ax, az, support, land = _footsteps(plan, t, x0)
    zmp_ref = _zmp_reference(plan, t, land, x0, fwd)
    zmp_ctl = ZmpPreview(preview)
    states, zmp = zmp_ctl.track(zmp_ref)
    com = states[:, 0, :]
    ankles = {s: np.column_stack([ax[s], np.full(n, (-1 if s == "r" else 1) * plan.foot_y),
                                  ankle_h + az[s]]) for s in "rl"}  # fmt: skip
    q = np.zeros((n, 10))
    pelvis = np.zeros((n, 3))
    off = com_off.copy()
    for k in range(n):
        pel = np.array([com[k, 0] - off[0], com[k, 1] - off[1], plan.pelvis_height])
        for _ in range(3):  # the whole-body CoM (with the legs where they are) on the plan
            qk = _pose_ik(geo, {s: ankles[s][k] - pel for s in "rl"})
            c = model.com(qk)
            pel[:2] = com[k] - c[:2]
        q[k] = qk
        off = c
        pelvis[k] = pel
    # the first crouch_time: from straight legs into the crouch (cosine blend)
    crouch = t < plan.crouch_time
    w = (1 - np.cos(np.pi * t[crouch] / plan.crouch_time)) / 2
    q0 = q[np.argmax(~crouch)]
    q[crouch] = w[:, None] * q0[None, :]
    return ReferenceGait(plan, preview, t, q, com, zmp_ref, zmp, ankles, support,
                         (fwd, model.foot.length, model.foot.width))  # fmt: skip


def _pose_ik(geo: LegGeometry, ankle_rel: dict) -> np.ndarray:
    """The 10 angles (LEG_ORDER) for ankle positions relative to the pelvis (trunk frame)."""
    return np.concatenate([leg_ik(geo, s, ankle_rel[s]) for s in "rl"])


@dataclass
class WalkResult:
    """Outcome of :func:`run_trajectory`.

    Attributes
    ----------
    fell : bool
        A fall was detected (:class:`FallLimits`); ``fall_time`` s.
    distance : float
        Forward (x) displacement of the pelvis over the evaluation window, m (0 after a fall).
    speed : float
        ``distance`` / window length, m/s.
    displacement : ndarray
        Pelvis displacement (m, world x, y, z) over the window, or up to the fall.
    steps : int
        Solver steps of the run.
    """

    fell: bool
    fall_time: float | None
    distance: float
    speed: float
    window: tuple[float, float]
    t: np.ndarray = field(repr=False)
    pelvis: np.ndarray = field(repr=False)
    q: np.ndarray = field(repr=False)
    q_ref: np.ndarray = field(repr=False)
    cpu_time: float = 0.0
    displacement: np.ndarray = field(default_factory=lambda: np.zeros(3), repr=False)
    steps: int = 0

    @property
    def success(self) -> bool:
        """Walked the whole run without falling."""
        return not self.fell


def run_trajectory(
    sim: HumanoidSim,
    q_of_t: Callable[[float], np.ndarray],
    duration: float,
    window: tuple[float, float] | None = None,
    dt: float = 0.01,
    q0: np.ndarray | None = None,
    base_velocity: np.ndarray | None = None,
    record: bool = True,
    on_tick: Callable[[float, HumanoidSim], None] | None = None,
) -> WalkResult:
    """Reset ``sim`` (at ``q0``), feed ``q_of_t(t)`` every ``dt`` s for ``duration`` s.

    Stops at a fall. The speed is measured over ``window`` (default: the whole run).
    ``on_tick(t, sim)`` is called after every completed interval (``t`` its end, s).
    """
    import time as _time

    sim.reset(q0, base_velocity=base_velocity)
    window = window or (0.0, duration)
    n = int(round(duration / dt))
    ts, pel, qs, qr = [], [], [], []
    p_start = p_end = None
    cpu0 = _time.process_time()
    for k in range(n):
        t = k * dt
        q = q_of_t(t)
        sim.set_targets(q)
        if p_start is None and t >= window[0] - 1e-9:
            p_start = sim.trunk_pose()[1].copy()
        if sim.advance(dt):
            break
        if on_tick is not None:
            on_tick(t + dt, sim)
        if t + dt <= window[1] + 1e-9:
            p_end = sim.trunk_pose()[1].copy()
        if record:
            ts.append(t + dt)
            pel.append(sim.trunk_pose()[1].copy())
            qs.append(sim.joint_positions())
            qr.append(np.asarray(q, dtype=float))
    cpu = _time.process_time() - cpu0
    fell = sim.fallen
    disp = np.zeros(3) if p_start is None or p_end is None else p_end - p_start
    dist = 0.0 if fell else float(disp[0])
    length = window[1] - window[0]
    return WalkResult(fell, sim.fall_time, dist, dist / length if length > 0 else 0.0, window,
                      np.array(ts), np.array(pel), np.array(qs), np.array(qr), cpu, disp,
                      int(sim.solver_statistics()["steps"]))  # fmt: skip


def perturbed_runs(
    sim: HumanoidSim,
    q_of_t: Callable[[float], np.ndarray],
    duration: float,
    window: tuple[float, float],
    n_runs: int = 10,
    seed: int = 0,
    q_sd: float = math.radians(0.5),
    v_max: float = 0.02,
) -> list[WalkResult]:
    """Walk ``n_runs`` times from perturbed starts (success rate, speed spread).

    Each start adds normal noise (SD ``q_sd`` rad, clipped at 2 SD) to the joint angles and a
    uniform horizontal velocity of up to ``v_max`` m/s per axis to every body.
    """
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n_runs):
        q0 = rng.normal(0.0, q_sd, sim.n_joints).clip(-2 * q_sd, 2 * q_sd)
        v0 = np.array([*rng.uniform(-v_max, v_max, 2), 0.0])
        out.append(run_trajectory(sim, q_of_t, duration, window=window, q0=q0,
                                  base_velocity=v0, record=False))  # fmt: skip
    return out
