"""A multibody robot behind the simulated servo board (SPEC section 6).

:class:`RobotServoPlant` is the ``plant`` of a :class:`hardware.SimulatedBoard`: the board's
actuate frames set the robot's servo set-points, its potentiometer reads are the robot's hinge
angles, and the board's wall-clock time drives the Exudyn simulation. A PC program talking to
the board over a pseudo-terminal or ``socket://`` then drives a physically simulated robot
exactly as it would drive the real Y1 through its serial board; :class:`RobotCamera` adds the
overhead camera (the marker rendered at the simulated marker pose, for
:func:`hardware.vision.find_marker`).

Board angles follow the thesis's servo convention: 0-180 deg with the hinge straight at
``centre_deg`` (90 deg), so board angle = ``centre_deg`` + hinge angle (deg).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence

import numpy as np

from hardware.errors import ConfigError
from hardware.vision import CameraModel, FloorPose, SyntheticCamera
from multibody import SimulationDiverged

__all__ = ["RobotCamera", "RobotServoPlant"]


class RobotServoPlant:
    """The servos of a :class:`multibody.RobotSim`, as a board's ``ServoPlant``.

    Parameters
    ----------
    sim : multibody.RobotSim
        The robot (built once; the plant only sets targets and advances it).
    addresses : sequence of int, optional
        Board address of each joint, in joint order; default ``0 .. n_joints - 1``.
    centre_deg : float
        Board angle of a straight hinge (deg).
    step_s : float
        Set-point interval of the simulation (s): wall time is spent in whole steps.
    max_lag_s : float
        If the simulation falls this far behind the wall clock (a slow machine, a paused
        process), the backlog beyond it is dropped and counted in :attr:`dropped_s` rather
        than simulated in one burst. A simulation that diverges (e.g. a body through the
        ground) is recorded in :attr:`failures` and the robot is reset to the start.

    Raises
    ------
    hardware.ConfigError
        Addresses that do not match the robot's joints, or bad step settings.
    """

    def __init__(
        self,
        sim,
        addresses: Sequence[int] | None = None,
        centre_deg: float = 90.0,
        step_s: float = 0.01,
        max_lag_s: float = 0.1,
    ) -> None:
        n = sim.n_joints
        addresses = tuple(range(n)) if addresses is None else tuple(addresses)
        if len(addresses) != n or len(set(addresses)) != n:
            raise ConfigError(
                f"RobotServoPlant: robot {sim.morphology.name!r} has {n} joints "
                f"{sim.joint_names}, so it needs {n} distinct board addresses, got {addresses}"
            )
        if not (step_s > 0 and max_lag_s >= step_s):
            raise ConfigError(
                f"RobotServoPlant needs step_s > 0 and max_lag_s >= step_s, got step_s={step_s}, "
                f"max_lag_s={max_lag_s}"
            )
        self.sim = sim
        self.addresses = addresses
        self.centre_deg = float(centre_deg)
        self.step_s = float(step_s)
        self.max_lag_s = float(max_lag_s)
        self.dropped_s = 0.0
        self.failures: list[str] = []  # SimulationDiverged messages; the robot was reset
        self._index = {a: i for i, a in enumerate(addresses)}
        self._targets = np.asarray(sim.joint_positions(), dtype=float).copy()
        self._angles_deg = self._read_angles()
        self._backlog = 0.0
        self.lock = threading.RLock()  # guards the sim for readers outside the board thread

    def _read_angles(self) -> np.ndarray:
        return self.centre_deg + np.degrees(self.sim.joint_positions())

    def command(self, address: int, angle_deg: float) -> None:
        """Set the servo target of the joint at ``address`` (board deg)."""
        with self.lock:
            self._targets[self._index[address]] = math.radians(angle_deg - self.centre_deg)
            self.sim.set_targets(self._targets)  # clipped to each servo's range by the sim

    def advance(self, dt_s: float) -> None:
        """Spend ``dt_s`` of wall time (s): simulate the whole set-point steps it completes."""
        with self.lock:
            self._backlog += dt_s
            if self._backlog > self.max_lag_s:
                self.dropped_s += self._backlog - self.max_lag_s
                self._backlog = self.max_lag_s
            n = int(self._backlog / self.step_s + 1e-9)
            if n:
                try:
                    self.sim.advance(n * self.step_s)
                except SimulationDiverged as exc:
                    # the simulated robot "broke" (it cannot on the bench): note it and put it
                    # back at the start, as the operator would, so the board keeps serving
                    self.failures.append(str(exc))
                    self.reset()
                    return
                self._backlog -= n * self.step_s
                self._angles_deg = self._read_angles()

    def angle(self, address: int) -> float:
        """Hinge angle of the joint at ``address`` (board deg)."""
        return float(self._angles_deg[self._index[address]])

    def reset(self) -> None:
        """Put the robot back at the start, at rest, zero targets (the operator moving it)."""
        with self.lock:
            self.sim.reset()
            self._targets = np.zeros(self.sim.n_joints)
            self._backlog = 0.0
            self._angles_deg = self._read_angles()

    def floor_pose(self) -> FloorPose:
        """Marker position on the floor (m) and heading (rad) of the robot."""
        with self.lock:
            rot, pos = self.sim.marker_pose()
        return FloorPose(float(pos[0]), float(pos[1]), math.atan2(rot[1, 0], rot[0, 0]))


class RobotCamera(SyntheticCamera):
    """The overhead camera of the thesis's set-up, looking at a simulated robot.

    Each :meth:`read` renders the three-disc marker at the robot's current marker pose
    (:meth:`RobotServoPlant.floor_pose`), so the PC side measures distance with the same
    vision code (:func:`hardware.vision.find_marker`, :meth:`CameraModel.floor_pose`) as on the
    real robot.

    Parameters
    ----------
    plant : RobotServoPlant
        The robot behind the board.
    camera : hardware.CameraModel
        Intrinsics and height; default: 640 x 480 px, f = 500 px, 1.5 m above the floor
        (about 2.9 mm per pixel, a 1.9 x 1.4 m field of view centred on the start).
    **kwargs
        Rendering options of :class:`hardware.SyntheticCamera`.
    """

    def __init__(self, plant: RobotServoPlant, camera: CameraModel | None = None, **kwargs):
        camera = camera or CameraModel(fx=500.0, fy=500.0, cx=320.0, cy=240.0, height_m=1.5)
        super().__init__(camera, **kwargs)
        self.plant = plant

    def read(self) -> np.ndarray:
        """One BGR frame (uint8) with the marker where the simulated robot is now."""
        self.pose = self.plant.floor_pose()
        return super().read()
