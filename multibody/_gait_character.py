"""What kind of walk a humanoid trajectory is: stance, steps, slip, clearance, heading.

A fast forward displacement says little by itself: a gait can shuffle on sliding soles, hop
or turn. :func:`gait_character` walks a trajectory once (as :func:`run_trajectory`) and reads
the soles' ground forces and positions at every set-point tick of the evaluation window.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from multibody._humanoid_build import HumanoidSim
from multibody._humanoid_gait import WalkResult, run_trajectory
from multibody.errors import SettingsError

__all__ = ["FootCharacter", "GaitCharacter", "gait_character"]

#: A foot is loaded above this share of the body weight, unloaded again below the second.
LOAD_ON, LOAD_OFF = 0.10, 0.02
#: An unloaded phase is a step when the sole centre rises at least this much, m (a foot
#: rocking on its edge during the weight transfer lifts its centre 2-3 mm).
STEP_LIFT = 0.005


@dataclass(frozen=True)
class FootCharacter:
    """One foot over the evaluation window.

    Attributes
    ----------
    duty_factor : float
        Share of the window with the foot loaded (stance), 0-1.
    touchdowns : int
        Unloaded -> loaded transitions (every lift, rocking on an edge included).
    steps : int
        Touchdowns after an unloaded phase in which the sole centre rose at least
        ``STEP_LIFT`` above its height at lift-off.
    slip_m : float
        Horizontal travel of the sole centre while loaded, m.
    travel_m : float
        Horizontal travel of the sole centre over the window, m.
    clearance_m : float
        Highest sole-centre height over the window minus its lowest, m (swing height).
    """

    duty_factor: float
    touchdowns: int
    steps: int
    slip_m: float
    travel_m: float
    clearance_m: float

    @property
    def slip_ratio(self) -> float:
        """Share of the sole's travel made while loaded (0: it only moves in the air)."""
        return self.slip_m / self.travel_m if self.travel_m > 0 else 0.0


@dataclass(frozen=True)
class GaitCharacter:
    """A walk's kind: both feet, support phases and the trunk over the window.

    Attributes
    ----------
    walk : WalkResult
        The run (fall, forward distance and speed, m and m/s).
    feet : dict
        ``{"r": FootCharacter, "l": FootCharacter}``.
    double_support, flight : float
        Shares of the window with both feet / neither foot loaded, 0-1.
    step_frequency_hz : float
        Steps of both feet per second of the window, Hz.
    heading_change_deg : float
        Trunk yaw at the window's end minus at its start, deg (turning).
    lateral_m : float
        Sideways pelvis displacement over the window, m.
    max_tilt_deg : float
        Largest trunk tilt from the vertical in the window, deg.
    """

    walk: WalkResult
    feet: dict
    double_support: float
    flight: float
    step_frequency_hz: float
    heading_change_deg: float
    lateral_m: float
    max_tilt_deg: float

    def as_dict(self) -> dict:
        """Plain figures (JSON-ready): the walk's, the support's and each foot's."""
        out = {
            "fell": self.walk.fell,
            "forward_m": self.walk.distance,
            "speed_m_s": self.walk.speed,
            "double_support": self.double_support,
            "flight": self.flight,
            "step_frequency_hz": self.step_frequency_hz,
            "heading_change_deg": self.heading_change_deg,
            "lateral_m": self.lateral_m,
            "max_tilt_deg": self.max_tilt_deg,
        }
        for side, f in self.feet.items():
            out |= {
                f"{side}_duty_factor": f.duty_factor,
                f"{side}_touchdowns": f.touchdowns,
                f"{side}_steps": f.steps,
                f"{side}_slip_m": f.slip_m,
                f"{side}_slip_ratio": f.slip_ratio,
                f"{side}_clearance_m": f.clearance_m,
            }
        return out


def _steps(loaded: np.ndarray, z: np.ndarray) -> int:
    """Touchdowns ending an unloaded phase whose sole rose ``STEP_LIFT`` above lift-off."""
    count, lift_z, peak = 0, None, -math.inf
    for i in range(1, loaded.size):
        if loaded[i - 1] and not loaded[i]:
            lift_z, peak = z[i - 1], z[i]
        elif not loaded[i]:
            peak = max(peak, z[i])
        elif not loaded[i - 1] and lift_z is not None:
            count += int(peak - lift_z >= STEP_LIFT)
            lift_z = None
    return count


def _yaw(rot: np.ndarray) -> float:
    return math.atan2(rot[1, 0], rot[0, 0])


def gait_character(
    sim: HumanoidSim,
    q_of_t: Callable[[float], np.ndarray],
    duration: float,
    window: tuple[float, float],
    dt: float = 0.01,
    q0: np.ndarray | None = None,
) -> GaitCharacter:
    """Walk ``q_of_t`` on ``sim`` for ``duration`` s and describe the window's gait.

    Every ``dt`` s inside ``window`` (s) the ground force on each sole is summed; a foot counts
    as loaded from ``LOAD_ON`` of the body weight on and until it drops under ``LOAD_OFF``
    (hysteresis, no chatter at touchdown). After a fall the figures cover the time up to it.
    """
    weight = sim.model.mass * abs(sim.settings.gravity)  # N, the simulation's own gravity
    side_of = np.array([0 if b == "r_foot" else 1 for b in sim.contact_body])
    ticks: list[tuple] = []

    def observe(t: float, s: HumanoidSim) -> None:
        if window[0] - 1e-9 <= t <= window[1] + 1e-9:
            fz = s.contact_forces()[:, 2]
            load = [float(fz[side_of == k].sum()) for k in (0, 1)]
            rot, pos = s.trunk_pose()
            ticks.append((load, [s.sole_centre(x) for x in "rl"], rot, pos, s.tilt()))

    walk = run_trajectory(sim, q_of_t, duration, window=window, dt=dt, q0=q0, record=False,
                          on_tick=observe)  # fmt: skip
    n = len(ticks)
    if n < 2:
        raise SettingsError(f"gait_character: the window {window} s holds fewer than two ticks")
    loaded = np.zeros((n, 2), dtype=bool)
    state = [True, True]
    for i, (load, *_) in enumerate(ticks):
        for k in (0, 1):
            share = abs(load[k]) / weight
            state[k] = share > LOAD_OFF if state[k] else share > LOAD_ON
        loaded[i] = state
    soles = np.array([tk[1] for tk in ticks])  # (n, 2, 3)
    step = np.linalg.norm(np.diff(soles[:, :, :2], axis=0), axis=2)  # (n-1, 2)
    feet = {}
    for k, side in enumerate("rl"):
        on = loaded[:, k]
        both = on[1:] & on[:-1]
        feet[side] = FootCharacter(
            duty_factor=float(on.mean()),
            touchdowns=int(np.sum(~on[:-1] & on[1:])),
            steps=_steps(on, soles[:, k, 2]),
            slip_m=float(step[both, k].sum()),
            travel_m=float(step[:, k].sum()),
            clearance_m=float(soles[:, k, 2].max() - soles[:, k, 2].min()),
        )
    span = (n - 1) * dt
    first, last = ticks[0], ticks[-1]
    turn = math.degrees(_yaw(last[2]) - _yaw(first[2]))
    turn = (turn + 180.0) % 360.0 - 180.0
    return GaitCharacter(
        walk=walk,
        feet=feet,
        double_support=float(np.mean(loaded.all(axis=1))),
        flight=float(np.mean(~loaded.any(axis=1))),
        step_frequency_hz=sum(f.steps for f in feet.values()) / span,
        heading_change_deg=turn,
        lateral_m=float(last[3][1] - first[3][1]),
        max_tilt_deg=math.degrees(max(tk[4] for tk in ticks)),
    )
