"""How a robot moved: net displacement, path length, straightness and heading drift.

The run summary, the gait searches and the drivers judge a crawl by these numbers, computed
from the marker point's track on the floor and the heading (yaw relative to the start).

Definitions (all in the floor plane):

- **net displacement** ``d``: distance from the start to the end position (m);
- **path length**: sum of the distances between consecutive samples (m);
- **direction of travel** ``u``: the unit vector from start to end;
- **lateral drift**: the largest distance of the track from the straight line through the
  start along ``u`` (m), also as a fraction of ``d`` (a semicircle gives 0.5, a straight crawl
  close to 0);
- **heading drift**: heading at the end minus heading at the start, unwrapped (rad);
- **mean speed along the heading**: the mean of the velocity projected on the robot's own
  direction of travel, ``h(t) = Rz(psi(t) - mean psi) u`` (cm/s). For a straight crawl it is
  ``d / T``; for a robot that turns while it crawls it counts the progress along its body,
  about path length / T.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["PathMetrics", "path_metrics"]


@dataclass(frozen=True)
class PathMetrics:
    """Straightness and progress of one crawl (see the module docstring for definitions).

    Attributes
    ----------
    duration_s : float
        Time covered by the track (s).
    net_displacement_m, path_length_m, lateral_drift_m : float
        Distances in the floor plane (m).
    lateral_drift_ratio : float
        ``lateral_drift_m / net_displacement_m`` (``inf`` when the robot did not move).
    heading_drift_rad : float
        End minus start heading, unwrapped (rad).
    mean_speed_cm_s : float
        Net displacement over duration (cm/s).
    speed_along_heading_cm_s : float
        Mean velocity along the robot's own direction of travel (cm/s).
    """

    duration_s: float
    net_displacement_m: float
    path_length_m: float
    lateral_drift_m: float
    lateral_drift_ratio: float
    heading_drift_rad: float
    mean_speed_cm_s: float
    speed_along_heading_cm_s: float

    def as_dict(self) -> dict:
        """Plain dict for JSON summaries."""
        return asdict(self)


def path_metrics(t: np.ndarray, position: np.ndarray, heading: np.ndarray) -> PathMetrics:
    """Compute :class:`PathMetrics` from a sampled track.

    Parameters
    ----------
    t : array (n,)
        Sample times (s), increasing.
    position : array (n, 2) or (n, 3)
        Marker position (m); only x and y are used.
    heading : array (n,) or (n, 1)
        Yaw relative to the start (rad), wrapped or not.

    Returns
    -------
    PathMetrics
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    p = np.asarray(position, dtype=float)[:, :2]
    psi = np.unwrap(np.asarray(heading, dtype=float).reshape(-1))
    if not (len(t) == len(p) == len(psi)) or len(t) < 2:
        raise ValueError(
            f"path_metrics needs at least 2 samples of equal length; got t {len(t)}, "
            f"position {len(p)}, heading {len(psi)}"
        )
    duration = float(t[-1] - t[0])
    rel = p - p[0]
    d = rel[-1]
    net = float(math.hypot(*d))
    steps = np.diff(p, axis=0)
    path = float(np.hypot(steps[:, 0], steps[:, 1]).sum())
    if net > 0:
        u = d / net
        lateral = float(np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0]).max())
        ratio = lateral / net
        a = psi[:-1] - psi.mean()
        h = np.column_stack(
            [np.cos(a) * u[0] - np.sin(a) * u[1], np.sin(a) * u[0] + np.cos(a) * u[1]]
        )
        along = float((steps * h).sum()) / duration if duration > 0 else 0.0
    else:
        lateral, ratio, along = 0.0, math.inf, 0.0
    return PathMetrics(
        duration_s=duration,
        net_displacement_m=net,
        path_length_m=path,
        lateral_drift_m=lateral,
        lateral_drift_ratio=ratio,
        heading_drift_rad=float(psi[-1] - psi[0]),
        mean_speed_cm_s=100 * net / duration if duration > 0 else 0.0,
        speed_along_heading_cm_s=100 * along,
    )
