"""A humanoid in Exudyn: rigid bodies, servo-driven revolute joints, sole contact, falls.

:func:`build_humanoid` assembles a :class:`HumanoidModel` (e.g. ``load_humanoid("hoap3")``)
as one Exudyn rigid body per model body (Euler-parameter nodes), an ``ObjectJointRevoluteZ``
plus the project's servo (``ObjectConnectorTorsionalSpringDamper`` with the symbolic
torque- and speed-limited PD of :mod:`multibody._build`) per driven joint, and corner spheres
on each sole in the project's frictional contact (:mod:`multibody._contact`). The solver,
its retries and the divergence checks are the modular robots' (``_solver``, ``_recovery``,
``_divergence``). A floating-base ``ObjectKinematicTree`` was the other route; the measured
comparison is in ``docs/notes/hoap3-model.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from multibody._build import _servo_function
from multibody._contact import add_corner_contact, add_ground, contact_forces, max_penetration
from multibody._divergence import DivergenceCheck
from multibody._exudyn import (
    CreateSymbolicUserFunction,
    RigidBodyInertia,
    RotationMatrix2EulerParameters,
    eii,
    exu,
)
from multibody._feed import SetpointFeed
from multibody._humanoid_model import HumanoidModel
from multibody._recovery import solve_interval
from multibody._settings import SimSettings
from multibody._solver import Integrator
from multibody.errors import SettingsError

#: The humanoid's default set-point feed (``docs/notes/hoap3-feed.md``: speed and fidelity of
#: the four feeds on the HOAP-3 walks).
HUMANOID_FEED = "interpolate"

_OV = exu.OutputVariableType
_CFG = exu.ConfigurationType
_TICKS_PER_S = 1_000_000_000
#: Joint-axis frames: columns (e1, e2, axis) with the joint axis on the marker's local z.
_AXIS_FRAMES = (
    np.array([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]]),  # x
    np.array([[0.0, 1, 0], [0, 0, 1], [1, 0, 0]]),  # y
    np.eye(3),  # z
)


@dataclass(frozen=True)
class FallLimits:
    """When a humanoid counts as fallen.

    Parameters
    ----------
    max_tilt_deg : float
        Angle between the trunk's up axis and the vertical, deg.
    min_height_ratio : float
        Trunk frame height under this fraction of its standing height.
    """

    max_tilt_deg: float = 45.0
    min_height_ratio: float = 0.6


def humanoid_settings(model: HumanoidModel, base: SimSettings | None = None) -> SimSettings:
    """``base`` (default settings) with the model's sole contact applied.

    The model's ``[contact]`` table and sole sphere radius replace those fields of the
    contact model. Without ``base``: the default settings with the feed :data:`HUMANOID_FEED`.
    """
    base = base or SimSettings(feed=HUMANOID_FEED)
    cs = replace(base.contact_settings, sphere_radius=model.foot.sphere_radius, **model.contact)
    return base.with_(contact=cs)


class HumanoidSim:
    """A humanoid that a master steps: reset, set-points, advance, trunk pose, falls.

    Parameters
    ----------
    model : HumanoidModel
        The robot.
    settings : SimSettings, optional
        Friction, solver; the contact model is completed by :func:`humanoid_settings`
        (pass ``apply_model_contact=False`` to use ``settings.contact`` as it is).
    falls : FallLimits
        Fall detection.
    """

    def __init__(
        self,
        model: HumanoidModel,
        settings: SimSettings | None = None,
        falls: FallLimits | None = None,
        apply_model_contact: bool = True,
    ) -> None:
        self.model = model
        self.settings = humanoid_settings(model, settings) if apply_model_contact else (
            settings or SimSettings(feed=HUMANOID_FEED))  # fmt: skip
        self.falls = falls or FallLimits()
        self._build()
        self._integ = Integrator(self.mbs, self.settings.solver)
        self._divergence = DivergenceCheck(
            self.mbs, self._slices, self._ref[self._z_idx], list(model.body_names), model.name,
            self.settings,
        )  # fmt: skip
        self._ticks = 0
        self.fallen = False
        self.fall_time: float | None = None
        self.reset()

    # ------------------------------------------------------------------ assembly
    def _build(self) -> None:
        model, settings = self.model, self.settings
        cs = settings.contact_settings
        self.standing_height = model.standing_height()
        base = np.eye(4)
        base[2, 3] = self.standing_height
        poses = model.body_poses(base=base)
        sc = exu.SystemContainer()
        mbs = sc.AddSystem()
        _, m_ground = add_ground(mbs, cs)
        objs, nodes = {}, {}
        for b in model.bodies:
            t = poses[b.name]
            inertia = RigidBodyInertia(mass=b.mass, inertiaTensor=b.inertia(), com=b.com,
                                       inertiaTensorAtCOM=True)  # fmt: skip
            o = mbs.CreateRigidBody(
                inertia=inertia,
                referencePosition=list(t[:3, 3]),
                referenceRotationMatrix=t[:3, :3].tolist(),
                gravity=[0.0, 0.0, -settings.gravity],
            )
            objs[b.name] = o
            nodes[b.name] = mbs.GetObject(o)["nodeNumber"]
        self.contacts, self.contact_body = [], []
        if cs.corners != "none":
            for side in "rl":
                for p in model.sole_points():
                    self.contacts.append(add_corner_contact(mbs, m_ground, objs[f"{side}_foot"], p,
                                                            cs, settings.cof))  # fmt: skip
                    self.contact_body.append(f"{side}_foot")
        self.springs, self._symbolic = [], []
        self._q_lo = np.array([j.q_min for j in model.joints])
        self._q_hi = np.array([j.q_max for j in model.joints])
        self.feed = SetpointFeed(settings.feed_settings, self._q_lo, self._q_hi)
        for i, j in enumerate(model.joints):
            frame = _AXIS_FRAMES[j.axis]
            # child frame = parent frame translated to the joint at zero angle
            mk = [
                mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=objs[j.parent],
                                                  localHT=exu.HT(rotation=frame,
                                                                 translation=list(j.position)))),
                mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=objs[j.child],
                                                  localHT=exu.HT(rotation=frame,
                                                                 translation=[0.0, 0.0, 0.0]))),
            ]  # fmt: skip
            mbs.AddObject(eii.ObjectJointRevoluteZ(markerNumbers=mk))
            servo = model.servo_for(j)
            uf = CreateSymbolicUserFunction(mbs, _servo_function(servo, self.feed, i),
                                            "springTorqueUserFunction",
                                            itemTypeName="ObjectConnectorTorsionalSpringDamper")
            self._symbolic.append(uf)
            self.springs.append(mbs.AddObject(eii.ObjectConnectorTorsionalSpringDamper(
                markerNumbers=mk, stiffness=servo.stiffness, damping=servo.damping, offset=0.0,
                springTorqueUserFunction=uf)))  # fmt: skip
        trunk = model.bodies[0]
        m_push = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=objs[trunk.name],
                                                   localPosition=list(trunk.com)))
        self._push = mbs.AddLoad(eii.LoadForceVector(markerNumber=m_push, loadVector=[0.0] * 3))
        mbs.Assemble()
        self.sc, self.mbs = sc, mbs
        self._objs, self._nodes = objs, nodes
        self._ref_poses = poses
        self._targets = np.zeros(len(model.joints))
        sd = mbs.systemData
        self._ref = np.asarray(sd.GetODE2Coordinates(configuration=_CFG.Reference)).copy()
        self._data0 = np.asarray(sd.GetDataCoordinates(configuration=_CFG.Initial)).copy()
        self._ae0 = np.asarray(sd.GetAECoordinates(configuration=_CFG.Initial)).copy()
        self._slices = [mbs.GetNodeODE2Index(nodes[b]) for b in model.body_names]
        self._z_idx = np.array([i + 2 for i in self._slices])
        self._trunk_node = nodes[model.marker]

    # ------------------------------------------------------------------ properties
    @property
    def joint_names(self) -> tuple[str, ...]:
        """Driven joints in set-point order."""
        return self.model.joint_names

    @property
    def n_joints(self) -> int:
        """Number of driven joints."""
        return len(self.springs)

    @property
    def time(self) -> float:
        """Simulated time since the last reset, s."""
        return self._ticks / _TICKS_PER_S

    def solver_statistics(self) -> dict[str, int]:
        """Work since the last reset (see :meth:`multibody.RobotSim.solver_statistics`)."""
        return self._integ.statistics()

    # ------------------------------------------------------------------ stepping
    def reset(self, q0: np.ndarray | None = None, base_xy: tuple[float, float] = (0.0, 0.0),
              base_velocity: np.ndarray | None = None, height: float = 0.0) -> None:
        """Stand at joint angles ``q0`` (rad; zeros: straight), time 0, set-points ``q0``.

        The lowest sole sphere is put on the ground (``height`` m above it), the robot at rest
        or with every body moving at ``base_velocity`` (m/s).
        """
        q = np.zeros(self.n_joints) if q0 is None else self._check(q0, "q0")
        q = np.clip(q, self._q_lo, self._q_hi)
        poses = self.model.body_poses(q)
        pts = self.model.sole_points()
        z_low = min(float((poses[f"{s}_foot"][:3, :3] @ pts.T).T[:, 2].min()
                          + poses[f"{s}_foot"][2, 3]) for s in "rl")  # fmt: skip
        shift = np.eye(4)
        shift[:3, 3] = [base_xy[0], base_xy[1], self.model.foot.sphere_radius - z_low + height]
        coords = np.zeros_like(self._ref)
        vel = np.zeros_like(self._ref)
        for b, i in zip(self.model.body_names, self._slices, strict=True):
            t = shift @ poses[b]
            ref = self._ref[i : i + 7]
            coords[i : i + 3] = t[:3, 3] - ref[:3]
            coords[i + 3 : i + 7] = np.asarray(RotationMatrix2EulerParameters(t[:3, :3])) - ref[3:]
            if base_velocity is not None:
                vel[i : i + 3] = base_velocity
        self.feed.reset(q)
        self._targets = q
        self.push([0.0, 0.0, 0.0])
        self._integ.start((coords, vel, self._data0, self._ae0))
        self._ticks = 0
        self.fallen = False
        self.fall_time = None

    def _check(self, q, what: str) -> np.ndarray:
        arr = np.asarray(q, dtype=float).reshape(-1)
        if arr.shape != (self.n_joints,) or not np.all(np.isfinite(arr)):
            raise SettingsError(
                f"{what} must be {self.n_joints} finite angles (rad) for {self.joint_names}, "
                f"got {np.shape(q)} {arr if arr.size < 20 else ''}"
            )
        return arr

    def set_targets(self, q_ref: np.ndarray) -> None:
        """Servo set-points, rad, in :attr:`joint_names` order, clipped to each range.

        The servos see them through the feed of :attr:`SimSettings.feed` (``multibody._feed``,
        as the modular robots; always clipped to the servo range).
        """
        q = np.clip(self._check(q_ref, "q_ref"), self._q_lo, self._q_hi)
        self.feed.set(q, self.time)
        self._targets = q

    def commanded_angles(self) -> np.ndarray:
        """Set-points as the servo law sees them now (after the feed, clipped), rad."""
        return self.feed.commanded(self.time)

    def push(self, force: np.ndarray) -> None:
        """A constant force (N, world frame) on the trunk's centre of mass until changed."""
        self.mbs.SetLoadParameter(self._push, "loadVector", [float(f) for f in force])

    def advance(self, dt: float) -> bool:
        """Advance by ``dt`` s; returns :attr:`fallen` (checked at the interval's end).

        Raises
        ------
        SimulationDiverged
            As :meth:`multibody.RobotSim.advance`.
        """
        if not dt > 0.0:
            raise SettingsError(f"advance(dt): dt must be > 0 s, got {dt}")
        ticks = int(round(dt * _TICKS_PER_S))
        t_end = (self._ticks + ticks) / _TICKS_PER_S
        solve_interval(self._integ, self.time, t_end, lambda t: self._divergence("advance", t),
                       self.model.name)  # fmt: skip
        self._ticks += ticks
        if not self.fallen and self.is_fallen():
            self.fallen, self.fall_time = True, self.time
        return self.fallen

    # ------------------------------------------------------------------ sensors
    def trunk_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Rotation matrix and position (m) of the trunk frame (the pelvis centre)."""
        nd = self._trunk_node
        rot = np.asarray(self.mbs.GetNodeOutput(nd, _OV.RotationMatrix)).reshape(3, 3)
        return rot, np.asarray(self.mbs.GetNodeOutput(nd, _OV.Position))

    def tilt(self) -> float:
        """Angle of the trunk's up axis from the vertical, rad."""
        rot, _ = self.trunk_pose()
        return float(math.acos(max(-1.0, min(1.0, rot[2, 2]))))

    def is_fallen(self) -> bool:
        """Trunk tilted past the limit or its height under the limit (:class:`FallLimits`)."""
        _, pos = self.trunk_pose()
        return bool(self.tilt() > math.radians(self.falls.max_tilt_deg)
                    or pos[2] < self.falls.min_height_ratio * self.standing_height)  # fmt: skip

    def body_pose(self, name: str) -> np.ndarray:
        """4x4 world pose of body ``name`` (m)."""
        nd = self._nodes[name]
        t = np.eye(4)
        t[:3, :3] = np.asarray(self.mbs.GetNodeOutput(nd, _OV.RotationMatrix)).reshape(3, 3)
        t[:3, 3] = self.mbs.GetNodeOutput(nd, _OV.Position)
        return t

    def body_poses(self) -> np.ndarray:
        """World poses of every body, shape (n_bodies, 4, 4), in ``model.body_names`` order."""
        return np.array([self.body_pose(b) for b in self.model.body_names])

    @property
    def morphology(self) -> HumanoidModel:
        """The model (named like a morphology, for :class:`multibody.Recording`)."""
        return self.model

    def marker_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Rotation and position (m) of the trunk frame (the pose marker)."""
        return self.trunk_pose()

    def block_geometry(self) -> tuple[tuple[int, np.ndarray, int, tuple[float, ...]], ...]:
        """Drawable boxes per body for :class:`multibody.Recording`.

        Tuples (body index, vertices in the body frame (m), 0, RGB); sizes for drawing only.
        """
        m = self.model
        d = m.dimensions
        f = m.foot
        sign = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)])

        def box(centre, size):
            return np.asarray(centre) + 0.5 * sign * np.asarray(size)

        shapes = {
            "trunk": [((-0.01, 0.0, 0.11), (0.09, 0.15, 0.16), (0.55, 0.6, 0.75)),
                      ((0.0, 0.0, 0.27), (0.09, 0.08, 0.09), (0.75, 0.75, 0.8)),
                      ((0.0, -0.111, 0.09), (0.04, 0.04, 0.17), (0.5, 0.55, 0.7)),
                      ((0.0, 0.111, 0.09), (0.04, 0.04, 0.17), (0.5, 0.55, 0.7))],
            "thigh": [((0.0, 0.0, -d["leg_link2"] / 2), (0.045, 0.04, d["leg_link2"]),
                       (0.35, 0.45, 0.7))],
            "shank": [((0.0, 0.0, -d["leg_link3"] / 2), (0.04, 0.035, d["leg_link3"]),
                       (0.3, 0.4, 0.65))],
            "foot": [((f.forward, 0.0, -d["leg_link4"] + 0.006), (f.length, f.width, 0.012),
                      (0.25, 0.25, 0.3))],
        }  # fmt: skip
        out = []
        for bi, name in enumerate(m.body_names):
            key = name if name == "trunk" else name.split("_", 1)[1]
            for c, size, colour in shapes.get(key, []):
                out.append((bi, box(c, size), 0, colour))
        return tuple(out)

    def com(self) -> np.ndarray:
        """Whole-body centre of mass, m."""
        total = np.zeros(3)
        for b in self.model.bodies:
            t = self.body_pose(b.name)
            total += b.mass * (t[:3, :3] @ b.com + t[:3, 3])
        return total / self.model.mass

    def sole_centre(self, side: str) -> np.ndarray:
        """World position of the centre of the ``"r"`` or ``"l"`` sole, m."""
        t = self.body_pose(f"{side}_foot")
        c = self.model.sole_points().mean(axis=0)
        return t[:3, :3] @ c + t[:3, 3]

    def joint_positions(self) -> np.ndarray:
        """Joint angles, rad."""
        return np.array([self.mbs.GetObjectOutput(s, _OV.Rotation) for s in self.springs])

    def joint_torques(self) -> np.ndarray:
        """Servo torques on the joints, N m."""
        return -np.array([self.mbs.GetObjectOutput(s, _OV.TorqueLocal) for s in self.springs])

    def contact_forces(self) -> np.ndarray:
        """Ground force on each sole sphere, N, shape (n, 3)."""
        return contact_forces(self.mbs, self.contacts)

    def max_penetration(self) -> float:
        """Largest sole-sphere penetration into the ground, m."""
        return max_penetration(self.mbs, self.contacts)


def build_humanoid(model: HumanoidModel, settings: SimSettings | None = None,
                   falls: FallLimits | None = None) -> HumanoidSim:
    """Assemble ``model`` in Exudyn (see :class:`HumanoidSim`)."""  # fmt: skip
    return HumanoidSim(model, settings, falls)
