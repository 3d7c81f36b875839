"""Assembling the Exudyn system of a morphology: rigid clusters, hinges, servos, contacts."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from multibody._contact import (
    ContactSettings,
    add_corner_contact,
    add_ground,
    ground_clearance,
    select_corners,
)
from multibody._exudyn import (
    CreateSymbolicUserFunction,
    InertiaCuboid,
    InertiaCylinder,
    RigidBodyInertia,
    eii,
    exu,
)
from multibody._feed import SetpointFeed
from multibody._morphology import Morphology, Segment
from multibody._parts import Block, ServoSpec
from multibody._settings import SimSettings
from multibody.errors import SettingsError

esym = exu.symbolic


@dataclass
class BuiltSystem:
    """Handles of an assembled Exudyn system (internal to :class:`RobotSim`)."""

    sc: object
    mbs: object
    body_names: list[str]
    body_objects: list[int]
    body_nodes: list[int]
    body_ref: list[np.ndarray]  # 4x4 reference pose of each body frame (world)
    segment_body: dict[Segment, int]
    springs: list[int]
    servos: list[ServoSpec]
    contacts: list[int]
    contact_body: list[int]
    marker_body: int
    marker_local: np.ndarray
    z_shift: float
    feed: SetpointFeed
    symbolic: list = field(default_factory=list)
    # (body index, block vertices in the body frame, prism sides (0: box), RGB colour)
    body_blocks: list[tuple[int, np.ndarray, int, tuple[float, float, float]]] = field(
        default_factory=list
    )


def _block_inertia_com(b: Block) -> np.ndarray:
    """Inertia tensor of a block about its centre, in the part frame, kg m^2."""
    if b.sides == 0:
        vol = float(np.prod(b.size))
        return np.asarray(InertiaCuboid(b.mass / vol, list(b.size)).InertiaCOM())
    a, _, h = b.size
    radius = a * 1.05  # cylinder of about the prism's area
    cyl = InertiaCylinder(b.mass / (math.pi * radius**2 * h), h, radius, 2)
    return np.asarray(cyl.InertiaCOM())


def _compose_inertia(items: list[tuple[float, np.ndarray, np.ndarray]]) -> RigidBodyInertia:
    """Combine (mass, com, inertia about com) items given in one body frame."""
    mass = sum(m for m, _, _ in items)
    com = sum(m * c for m, c, _ in items) / mass
    j = np.zeros((3, 3))
    for m, c, jc in items:
        d = c - com
        # parallel axis: J += Jc + m (|d|^2 I - d d^T)
        j += jc + m * (d @ d * np.eye(3) - np.outer(d, d))
    return RigidBodyInertia(mass=mass, inertiaTensor=j, com=com, inertiaTensorAtCOM=True)


def _servo_function(servo: ServoSpec, feed: SetpointFeed | None = None, i: int = 0):
    """Servo torque law for the torsional spring-damper's symbolic user function.

    A DC motor driven by a saturated PD command: ``v = clip(-(k e_db + d w) / tau, -1, 1)``,
    ``T = clip(tau (v - w / w_nl), -tau, tau)``; back-EMF makes ``w_nl`` the top speed and the
    current limit bounds the torque by the stall torque ``tau``. The set-point is servo ``i``'s
    commanded angle from ``feed``; without a feed, the spring's ``offset`` parameter (held).
    """
    tau, wnl, db = servo.max_torque, servo.no_load_speed, servo.dead_band
    inv_tau = 1.0 / tau if tau > 0 else 0.0

    def spring_torque(mbs, t, itemNumber, rotation, angularVelocity, stiffness, damping, offset):
        e = rotation - (offset if feed is None else feed.expression(i, t))
        # dead band: e_db = sign(e) max(|e| - db, 0)
        e_db = esym.sign(e) * esym.max(esym.abs(e) - db, 0.0)
        # normalised PD command v in [-1, 1]
        v = esym.min(esym.max(-(stiffness * e_db + damping * angularVelocity) * inv_tau, -1.0), 1.0)
        # motor torque with back-EMF, current-limited to the stall torque
        u = esym.min(esym.max(tau * (v - angularVelocity / wnl), -tau), tau)
        return -u  # the connector expects the restoring torque

    return spring_torque


def build_system(morph: Morphology, settings: SimSettings) -> BuiltSystem:
    """Create and assemble the Exudyn system of ``morph`` at zero joint angles."""
    cs: ContactSettings = settings.contact_settings
    poses = morph.segment_poses()
    # place the robot on the ground: its lowest corner sphere touches it
    z_shift = ground_clearance(morph, poses, cs.sphere_radius)
    for k in poses:
        poses[k] = poses[k].copy()
        poses[k][2, 3] += z_shift

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground, m_ground = add_ground(mbs, cs)
    names, objs, nodes, refs, seg_body = [], [], [], [], {}
    contacts, contact_body, body_blocks = [], [], []
    for ci, cluster in enumerate(morph.clusters):
        t_body = poses[cluster[0]]
        items = []
        local_pts = []
        for seg in cluster:
            rel = np.linalg.inv(t_body) @ poses[seg]
            for b in morph.part(seg[0]).part_type.blocks[seg[1]]:
                r = rel[:3, :3]
                c = r @ np.asarray(b.center) + rel[:3, 3]
                items.append((b.mass, c, r @ _block_inertia_com(b) @ r.T))
                pt = morph.part(seg[0]).part_type
                shade = 1.0 if seg[1] == "a" else 0.75  # the moving half a little darker
                colour = tuple(shade * x for x in pt.color)
                body_blocks.append((ci, b.vertices() @ r.T + rel[:3, 3], b.sides, colour))
                pts = select_corners(morph.part(seg[0]).part_type, b, poses[seg], cs)
                local_pts.extend(list(pts @ rel[:3, :3].T + rel[:3, 3]))
            seg_body[seg] = ci
        obj = mbs.CreateRigidBody(
            inertia=_compose_inertia(items),
            referencePosition=list(t_body[:3, 3]),
            referenceRotationMatrix=t_body[:3, :3].tolist(),
            gravity=[0.0, 0.0, -settings.gravity],
        )
        names.append("+".join(f"{p}.{s}" for p, s in cluster))
        objs.append(obj)
        nodes.append(mbs.GetObject(obj)["nodeNumber"])
        refs.append(t_body)
        for lp in local_pts:
            contacts.append(add_corner_contact(mbs, m_ground, obj, lp, cs, settings.cof))
            contact_body.append(ci)

    springs, servos, symbolic = [], [], []
    specs = [morph.part(m).part_type.servo for m in morph.module_names]
    feed = SetpointFeed(
        settings.feed_settings,
        [s.q_min for s in specs],
        [s.q_max for s in specs],
        settings.setpoint_block,
    )
    for i, m in enumerate(morph.module_names):
        pt = morph.part(m).part_type
        ta = poses[(m, "a")]
        origin = ta[:3, :3] @ np.asarray(pt.hinge_origin) + ta[:3, 3]
        axis = ta[:3, :3] @ np.asarray(pt.hinge_axis)
        e1 = ta[:3, :3] @ np.array([0.0, 0.0, 1.0])
        e1 = e1 - (e1 @ axis) * axis
        e1 /= np.linalg.norm(e1)
        r_h = np.column_stack([e1, np.cross(axis, e1), axis])
        b0, b1 = seg_body[(m, "a")], seg_body[(m, "b")]
        mk = []
        for b in (b0, b1):
            tb = refs[b]
            loc = tb[:3, :3].T @ (origin - tb[:3, 3])
            ht = exu.HT(rotation=tb[:3, :3].T @ r_h, translation=loc)
            mk.append(mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=objs[b], localHT=ht)))
        mbs.AddObject(eii.ObjectJointRevoluteZ(markerNumbers=mk))
        servo = pt.servo
        uf = CreateSymbolicUserFunction(
            mbs,
            _servo_function(servo, feed, i),
            "springTorqueUserFunction",
            itemTypeName="ObjectConnectorTorsionalSpringDamper",
        )
        symbolic.append(uf)
        sp = mbs.AddObject(
            eii.ObjectConnectorTorsionalSpringDamper(
                markerNumbers=mk,
                stiffness=servo.stiffness,
                damping=servo.damping,
                offset=0.0,
                springTorqueUserFunction=uf,
            )
        )
        springs.append(sp)
        servos.append(servo)
    for name in settings.fixed_parts:
        if name not in {p.name for p in morph.parts}:
            raise SettingsError(f"SimSettings.fixed_parts: unknown part {name!r} in {morph.name!r}")
        bi = seg_body[(name, "a")]
        mbs.CreateGenericJoint(
            itemNumbers=[ground, objs[bi]],
            position=list(refs[bi][:3, 3]),
            constrainedAxes=[1, 1, 1, 1, 1, 1],
            useGlobalFrame=True,
            show=False,
        )
    marker_seg = (morph.marker_part, "a")
    mpt = morph.part(morph.marker_part).part_type
    c_local = np.mean([np.asarray(b.center) for b in mpt.blocks["a"]], axis=0)
    mb = seg_body[marker_seg]
    rel = np.linalg.inv(refs[mb]) @ poses[marker_seg]
    marker_local = rel[:3, :3] @ c_local + rel[:3, 3]
    mbs.Assemble()
    return BuiltSystem(
        sc,
        mbs,
        names,
        objs,
        nodes,
        refs,
        seg_body,
        springs,
        servos,
        contacts,
        contact_body,
        mb,
        marker_local,
        z_shift,
        feed,
        symbolic,
        body_blocks,
    )
