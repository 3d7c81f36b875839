"""Open-loop sinusoidal gaits for checks, examples and benchmarks (thesis eq. 3.1)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from multibody._morphology import Morphology
from multibody._sim import RobotSim
from multibody.errors import SettingsError


@dataclass(frozen=True)
class SineGait:
    """``theta_i(t) = O_i + A_i sin(2 pi f t + phi_i)`` for every joint.

    Parameters
    ----------
    amplitude : tuple of float
        A_i, rad.
    phase : tuple of float
        phi_i, rad.
    frequency : float
        f, Hz.
    offset : tuple of float, optional
        O_i, rad (zeros if empty).
    name : str
        Label for tables.
    """

    amplitude: tuple[float, ...]
    phase: tuple[float, ...]
    frequency: float = 1.0
    offset: tuple[float, ...] = ()
    name: str = ""

    def targets(self, t: float, ramp: float = 1.0) -> np.ndarray:
        """Set-points at time ``t`` (s), amplitudes ramped in linearly over ``ramp`` s, rad."""
        a = np.asarray(self.amplitude, float) * (min(1.0, t / ramp) if ramp > 0 else 1.0)
        o = np.asarray(self.offset, float) if self.offset else 0.0
        return o + a * np.sin(2 * np.pi * self.frequency * t + np.asarray(self.phase, float))


@dataclass(frozen=True)
class GaitResult:
    """Outcome of :func:`run_gait`.

    Attributes
    ----------
    displacement : ndarray, shape (3,)
        Marker displacement from start to end, m.
    distance : float
        Horizontal crawl distance (norm of the xy displacement), m.
    duration : float
        Simulated time, s.
    wall_time : float
        Wall-clock time of the stepping loop, s.
    real_time_factor : float
        duration / wall_time.
    upright : bool
        Marker part upright at the end.
    """

    displacement: np.ndarray
    distance: float
    duration: float
    wall_time: float
    real_time_factor: float
    upright: bool


def run_gait(
    sim: RobotSim, gait: SineGait, duration: float, macro_step: float = 0.01, ramp: float = 1.0
) -> GaitResult:
    """Reset ``sim`` and drive it open-loop like a co-simulation master would.

    Parameters
    ----------
    sim : RobotSim
        The robot.
    gait : SineGait
        Set-point generator (one entry per joint).
    duration : float
        Simulated time, s.
    macro_step : float
        Interval between set-point updates, s.
    ramp : float
        Amplitude ramp-in time, s.

    Returns
    -------
    GaitResult
    """
    if len(gait.amplitude) != sim.n_joints or len(gait.phase) != sim.n_joints:
        raise SettingsError(
            f"gait {gait.name!r} has {len(gait.amplitude)} amplitudes / {len(gait.phase)} "
            f"phases, robot {sim.morphology.name!r} has {sim.n_joints} joints"
        )
    sim.reset()
    p0 = sim.read_sensors().marker_position
    n = int(round(duration / macro_step))
    t0 = time.perf_counter()
    for k in range(n):
        sim.set_targets(gait.targets(k * macro_step, ramp))
        sim.advance(macro_step)
    wall = time.perf_counter() - t0
    s = sim.read_sensors()
    d = s.marker_position - p0
    return GaitResult(
        d, float(np.hypot(d[0], d[1])), n * macro_step, wall, n * macro_step / wall, s.upright
    )


def validation_gaits(name: str) -> tuple[SineGait, ...]:
    """Four or more distinct 1 Hz crawling gaits used to validate settings on ``name``.

    Defined for ``minibot``, ``ybot`` and ``lizard`` (phases after the thesis' descriptions).
    """
    q = np.pi / 2
    if name == "minibot":
        return tuple(
            SineGait((0.7, 0.7), (0.0, ph), 1.0, name=f"phase {ph:+.2f}")
            for ph in (2.0, -2.0, 2.5, -2.5)
        )
    if name == "ybot":
        # heads in phase, phase growing towards the tail (thesis 3.1.4) and reversed
        out = []
        for ph in (np.pi / 3, -np.pi / 3, q, -q):
            out.append(
                SineGait((0.6, 0.6, 0.6, 0.6), (0.0, 0.0, ph, 2 * ph), 1.0, name=f"wave {ph:+.2f}")
            )
        return tuple(out)
    if name == "lizard":
        # limbs 1-4, spines 1-2 (joint order limb_1, limb_2, spine_1, spine_2, limb_3, limb_4)
        amp = (0.6, 0.6, 0.4, 0.4, 0.6, 0.6)
        return (
            SineGait(amp, (0.0, 0.0, q, q, np.pi, np.pi), 1.0, name="bound"),
            SineGait(amp, (np.pi, np.pi, q, q, 0.0, 0.0), 1.0, name="bound reversed"),
            SineGait(amp, (0.0, q, np.pi, 3 * q, 0.0, q), 1.0, name="wave"),
            SineGait(amp, (0.0, -q, -np.pi, -3 * q, 0.0, -q), 1.0, name="wave reversed"),
        )
    raise SettingsError(f"no validation gaits for {name!r}; known: minibot, ybot, lizard")


def demo_gait(morph: Morphology) -> SineGait:
    """A gait to look at: the first validation gait if ``morph`` has them, else a 1 Hz wave.

    The wave drives every joint with 0.5 rad and a phase lag of 90 deg from joint to joint.
    """
    try:
        return validation_gaits(morph.name)[0]
    except SettingsError:
        n = len(morph.joint_names)
        phase = tuple(-0.5 * np.pi * k for k in range(n))
        return SineGait((0.5,) * n, phase, 1.0, name="wave")
