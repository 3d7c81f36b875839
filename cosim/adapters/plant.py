"""The multibody plant (an Exudyn :class:`multibody.RobotSim`) as a co-simulation component.

Port mapping only: every macro step writes ``q_ref`` to the servos, continues the same solver
(``RobotSim.advance``) and copies the robot's readings to the outputs. ``reset()`` is
``RobotSim.reset`` (bit-reproducible: a run after it equals a fresh build's run).
"""

from __future__ import annotations

import numpy as np

from ..component import Component
from ..ports import Port

__all__ = ["RobotPlant"]


class RobotPlant(Component):
    """Exudyn robot: input ``q_ref`` (rad), outputs joint angles, pose and (optionally) more.

    Outputs: ``q`` (rad), ``position`` (marker point, m, 3), ``heading`` (rad), ``upright``
    (1 upright, 0 flipped); with ``full_sensors`` also ``qd`` (rad/s), ``torque`` (N m),
    ``roll_pitch`` (rad, 2).

    Parameters
    ----------
    name
        Component name.
    morphology
        A :class:`multibody.Morphology`, a built-in name (``"ybot"``) or a file path.
    settings
        :class:`multibody.SimSettings` (friction, contact, solver); default settings.
    step
        Macro step (s); the solver takes its own (adaptive) steps inside.
    q0
        Initial joint angles on reset (rad), default zeros.
    full_sensors
        Read the full :class:`multibody.Sensors` every step (about 60 us more per step).
    """

    def __init__(
        self,
        name: str,
        morphology,
        settings=None,
        step: float = 0.01,
        q0: np.ndarray | None = None,
        full_sensors: bool = False,
    ) -> None:
        from multibody import build_robot, load_morphology

        if not hasattr(morphology, "module_names"):
            morphology = load_morphology(morphology)
        self.morphology = morphology
        self.settings = settings
        sim = build_robot(morphology, settings)
        n = sim.n_joints
        outs = [
            Port("q", n, "rad", "hinge angles"),
            Port("position", 3, "m", "marker point"),
            Port("heading", 1, "rad", "yaw relative to the start"),
            Port("upright", 1, "", "1 upright, 0 flipped"),
        ]
        if full_sensors:
            outs += [
                Port("qd", n, "rad/s"),
                Port("torque", n, "N m"),
                Port("roll_pitch", 2, "rad"),
            ]
        super().__init__(name, step, [Port("q_ref", n, "rad", "servo set-points")], outs)
        self.sim = sim
        self.q0 = None if q0 is None else np.asarray(q0, dtype=float)
        self.full_sensors = bool(full_sensors)
        self._reset()

    def _reset(self) -> None:
        self.sim.reset(self.q0)
        self._read()

    def _read(self) -> None:
        y = self.y
        if self.full_sensors:
            s = self.sim.read_sensors()
            y["q"][:] = s.q
            y["qd"][:] = s.qd
            y["torque"][:] = s.torque
            y["roll_pitch"][:] = (s.roll, s.pitch)
            y["position"][:] = s.marker_position
            y["heading"][0] = s.heading
            y["upright"][0] = 1.0 if s.upright else 0.0
            return
        y["q"][:] = self.sim.joint_positions()
        y["position"][:], y["heading"][0], upright = self.sim.marker_state()
        y["upright"][0] = 1.0 if upright else 0.0

    def _step(self, t: float, dt: float) -> None:
        self.sim.set_targets(self.u["q_ref"])
        self.sim.advance(dt)
        self._read()
