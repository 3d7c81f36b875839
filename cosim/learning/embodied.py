"""Embodied evaluation of gaits through the robot's serial board and camera (thesis 5.3.2).

:class:`BoardEvaluator` is the fitness function of the embodied evolution loop: it drives a
sinusoidal gait over the serial link (:class:`hardware.client.BoardClient`, 50 Hz actuate
frames, board angle = 90 deg + hinge angle) for the evaluation time, in real time, and measures
the distance the marker travelled with the overhead camera (:func:`hardware.vision.find_marker`,
:meth:`hardware.vision.CameraModel.floor_pose`). The same code runs against the real Y1 board
and camera or against ``python -m cosim.board`` and :class:`cosim.adapters.board_plant.
RobotCamera`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from hardware.errors import MarkerNotFoundError
from hardware.vision import CameraModel, FloorPose, FrameSource, distance_travelled, find_marker

from ..errors import EvolutionError
from .evolution import genome_to_sine_gait

__all__ = ["BoardEvaluator"]


class BoardEvaluator:
    """``evaluator(genome) -> fitness``: one real-time evaluation of a sine-gait genome.

    Before each evaluation every servo is sent to its zero (90 deg) and given ``settle_s``;
    then the gait runs for ``duration_s`` with amplitudes ramped in over ``ramp_s``; fitness =
    camera distance from the start to the end of the gait / ``d_max`` (thesis: d / d_max; raw
    metres if ``d_max`` is None). A marker the camera cannot find at either end gives fitness 0
    and is counted in :attr:`lost_marker` (the robot left the view or flipped).

    Parameters
    ----------
    client : hardware.client.BoardClient
        The PC side of the link.
    addresses : sequence of int
        Board address of each joint, in the genome's joint order.
    camera : FrameSource
        Overhead camera (``read() -> BGR image``).
    camera_model : hardware.vision.CameraModel
        Its intrinsics and height.
    duration_s : float
        Gait time per evaluation (thesis: 25 s on the robot).
    settle_s : float
        Time at the zero posture before the start is measured (s).
    rate_hz : float
        Actuate frames per second.
    ramp_s : float
        Amplitude ramp-in (s).
    d_max : float, optional
        Normaliser of the distance (m).
    centre_deg : float
        Board angle of a straight hinge (deg).
    sleep : callable
        ``sleep(seconds)``; the wall clock paces the loop.
    """

    def __init__(
        self,
        client,
        addresses: Sequence[int],
        camera: FrameSource,
        camera_model: CameraModel,
        duration_s: float = 25.0,
        settle_s: float = 2.0,
        rate_hz: float = 50.0,
        ramp_s: float = 1.0,
        d_max: float | None = None,
        centre_deg: float = 90.0,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        if not (duration_s > 0 and settle_s >= 0 and rate_hz > 0 and ramp_s >= 0):
            raise EvolutionError(
                f"BoardEvaluator needs duration_s > 0, settle_s >= 0, rate_hz > 0, ramp_s >= 0; "
                f"got {duration_s}, {settle_s}, {rate_hz}, {ramp_s}"
            )
        if d_max is not None and not d_max > 0:
            raise EvolutionError(f"BoardEvaluator.d_max must be > 0 m: {d_max}")
        self.client = client
        self.addresses = tuple(addresses)
        self.camera = camera
        self.camera_model = camera_model
        self.duration_s = float(duration_s)
        self.settle_s = float(settle_s)
        self.period_s = 1.0 / rate_hz
        self.ramp_s = float(ramp_s)
        self.d_max = d_max
        self.centre_deg = float(centre_deg)
        self.sleep = sleep
        self.lost_marker = 0
        self.log: list[dict] = []

    def pose(self) -> FloorPose:
        """The marker's floor pose now (raises MarkerNotFoundError)."""
        return self.camera_model.floor_pose(find_marker(self.camera.read()))

    def zero(self) -> None:
        """Send every servo to its zero and wait ``settle_s``."""
        self.client.actuate(dict.fromkeys(self.addresses, self.centre_deg))
        self.sleep(self.settle_s)

    def __call__(self, genome: np.ndarray) -> float:
        """Zero, run the gait of ``genome`` for ``duration_s``, return the fitness."""
        gait = genome_to_sine_gait(genome, len(self.addresses))
        self.zero()
        try:
            start = self.pose()
        except MarkerNotFoundError:
            start = None
        t0 = time.monotonic()
        while (t := time.monotonic() - t0) < self.duration_s:
            q = gait.targets(t, ramp=self.ramp_s)
            self.client.actuate(
                {
                    a: self.centre_deg + math.degrees(v)
                    for a, v in zip(self.addresses, q, strict=True)
                }
            )
            self.sleep(max(0.0, self.period_s - (time.monotonic() - t0 - t)))
        try:
            end = self.pose()
        except MarkerNotFoundError:
            end = None
        if start is None or end is None:
            self.lost_marker += 1
            distance = 0.0
        else:
            distance = distance_travelled(start, end)
        fitness = distance / self.d_max if self.d_max else distance
        self.log.append(
            {"distance_m": distance, "fitness": fitness, "marker_found": end is not None}
        )
        return fitness
