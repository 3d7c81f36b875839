"""Long crawling runs with energy, penetration and progress monitoring (stability checks)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from multibody._gaits import SineGait
from multibody._sim import RobotSim
from multibody.errors import SettingsError

TRACE_COLUMNS = (
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "kinetic_J",
    "potential_J",
    "penetration_m",
    "tracking_rms_rad",
)


@dataclass(frozen=True)
class CrawlTrace:
    """Samples of a monitored run (:func:`monitored_crawl`).

    Attributes
    ----------
    name : str
        Robot name.
    gait : str
        Gait label.
    table : ndarray, shape (n, 8)
        One row per sample, columns :data:`TRACE_COLUMNS` (time s, marker position m, kinetic
        and gravitational energy J, largest corner penetration m, RMS hinge tracking error rad).
    wall_time : float
        Wall-clock time of the run, s.
    upright : bool
        Marker part upright at the end.
    """

    name: str
    gait: str
    table: np.ndarray
    wall_time: float
    upright: bool

    def column(self, name: str) -> np.ndarray:
        """One column of :attr:`table` by its name in :data:`TRACE_COLUMNS`."""
        return self.table[:, TRACE_COLUMNS.index(name)]

    def summary(self) -> dict:
        """Figures of merit: distance, per-half progress, extremes of energy and penetration."""
        t, x, y = self.column("t_s"), self.column("x_m"), self.column("y_m")
        xy = np.column_stack([x, y]) - [x[0], y[0]]
        mid = len(t) // 2
        return {
            "robot": self.name,
            "gait": self.gait,
            "duration_s": float(t[-1]),
            "distance_m": float(np.linalg.norm(xy[-1])),
            "first_half_m": float(np.linalg.norm(xy[mid] - xy[0])),
            "second_half_m": float(np.linalg.norm(xy[-1] - xy[mid])),
            "max_kinetic_J": float(self.column("kinetic_J").max()),
            "max_height_m": float(self.column("z_m").max()),
            "max_penetration_m": float(self.column("penetration_m").max()),
            "tracking_rms_deg": float(
                np.degrees(np.sqrt(np.mean(self.column("tracking_rms_rad") ** 2)))
            ),
            "upright": self.upright,
            "real_time_factor": float(t[-1] / self.wall_time),
        }


def monitored_crawl(
    sim: RobotSim,
    gait: SineGait,
    duration: float,
    sample: float = 0.1,
    macro_step: float = 0.01,
) -> CrawlTrace:
    """Reset ``sim``, drive it with ``gait`` and sample energy, penetration and tracking.

    Divergence raises :class:`multibody.SimulationDiverged` (from :meth:`RobotSim.advance`).

    Parameters
    ----------
    sim : RobotSim
        The robot.
    gait : SineGait
        Set-points (amplitudes ramped in over 1 s).
    duration : float
        Simulated time, s.
    sample : float
        Sampling interval, s (a whole number of macro steps).
    macro_step : float
        Set-point interval, s.

    Returns
    -------
    CrawlTrace
    """
    every = int(round(sample / macro_step))
    if every < 1 or abs(every * macro_step - sample) > 1e-12:
        raise SettingsError(
            f"monitored_crawl: sample ({sample} s) must be a multiple of "
            f"macro_step ({macro_step} s)"
        )
    sim.reset()
    rows = [_row(sim)]
    t0 = time.perf_counter()
    for k in range(int(round(duration / macro_step))):
        sim.set_targets(gait.targets(k * macro_step))
        sim.advance(macro_step)
        if (k + 1) % every == 0:
            rows.append(_row(sim))
    wall = time.perf_counter() - t0
    return CrawlTrace(
        sim.morphology.name, gait.name, np.asarray(rows), wall, sim.read_sensors().upright
    )


def _row(sim: RobotSim) -> list[float]:
    s = sim.read_sensors()
    kin, pot = sim.energy()
    err = float(np.sqrt(np.mean((s.q - s.q_target) ** 2)))
    return [s.time, *s.marker_position, kin, pot, sim.max_penetration(), err]
