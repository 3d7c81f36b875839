"""MJCF of a :class:`multibody.Morphology` for the MuJoCo peer reference (benchmark only).

Same bodies (rigid clusters of blocks with the same masses), hinges, PD gains and torque limits
as the Exudyn model; MuJoCo's soft box-plane contact with the same friction coefficient.

The servo law of the Exudyn model, ``T = clip(clip(-(k e + d w), -tau, tau) - tau w / w_nl,
-tau, tau)``, is built from MuJoCo's own actuators: a torque-limited position servo (kp = k,
kv = d, force range +-tau), a velocity actuator at zero command with kv = tau / w_nl (the
back-EMF: torque falls linearly to 0 at the no-load speed), and the joint's
``actuatorfrcrange`` +-tau (the current limit on their sum). What differs (``DIFFERENCES``): no
dead band, set-points held for 10 ms (zero-order hold), MuJoCo's soft box-plane contact instead
of Hunt-Crossley corner spheres.
"""

from __future__ import annotations

import time
from collections import deque

import numpy as np

from multibody import Morphology, SineGait

#: What the twin does not share with the Exudyn model (printed by the benchmark).
DIFFERENCES = (
    "no servo dead band (0.5 deg in Exudyn)",
    "set-points held over each 10 ms interval (Exudyn default: ramped over the interval)",
    "MuJoCo soft box-plane contact (Exudyn: Hunt-Crossley spheres on the bottom corners)",
)


def _quat(rot: np.ndarray) -> str:
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(rot).as_quat()
    return f"{w:.9g} {x:.9g} {y:.9g} {z:.9g}"


def _vec(v) -> str:
    return " ".join(f"{float(x):.9g}" for x in v)


def morphology_to_mjcf(morph: Morphology, cof: float = 0.8, timestep: float = 1e-3) -> str:
    """MJCF text of ``morph`` standing on a plane at zero joint angles."""
    poses = morph.segment_poses()
    clusters = morph.clusters
    body_of = {seg: i for i, c in enumerate(clusters) for seg in c}
    ref = [poses[c[0]] for c in clusters]
    # lowest vertex -> z shift so that the robot rests on the plane
    low = min(
        float((b.vertices() @ poses[(p.name, s)][:3, :3].T + poses[(p.name, s)][:3, 3])[:, 2].min())
        for p in morph.parts
        for s, blocks in p.part_type.blocks.items()
        for b in blocks
    )
    hinges = {}  # child cluster -> (parent cluster, module)
    adj: dict[int, list[tuple[int, str]]] = {i: [] for i in range(len(clusters))}
    for m in morph.module_names:
        a, b = body_of[(m, "a")], body_of[(m, "b")]
        adj[a].append((b, m))
        adj[b].append((a, m))
    seen, order, queue = {0}, [0], deque([0])
    while queue:
        u = queue.popleft()
        for v, m in adj[u]:
            if v not in seen:
                seen.add(v)
                hinges[v] = (u, m)
                order.append(v)
                queue.append(v)
    children: dict[int, list[int]] = {i: [] for i in range(len(clusters))}
    for v, (u, _) in hinges.items():
        children[u].append(v)

    def geoms(ci: int) -> list[str]:
        out = []
        inv = np.linalg.inv(ref[ci])
        for seg in clusters[ci]:
            rel = inv @ poses[seg]
            for b in morph.part(seg[0]).part_type.blocks[seg[1]]:
                c = rel[:3, :3] @ np.asarray(b.center) + rel[:3, 3]
                if b.sides == 0:
                    size = 0.5 * np.asarray(b.size)
                    out.append(
                        f'<geom type="box" size="{_vec(size)}" pos="{_vec(c)}" '
                        f'quat="{_quat(rel[:3, :3])}" mass="{b.mass}"/>'
                    )
                else:
                    a, _, h = b.size
                    out.append(
                        f'<geom type="cylinder" size="{a} {h / 2}" pos="{_vec(c)}" '
                        f'quat="{_quat(rel[:3, :3])}" mass="{b.mass}"/>'
                    )
        return out

    def body(ci: int, parent: int | None) -> list[str]:
        if parent is None:
            t = ref[ci].copy()
            t[2, 3] -= low
            head = f'<body name="b{ci}" pos="{_vec(t[:3, 3])}" quat="{_quat(t[:3, :3])}">'
            joint = ['<freejoint name="root"/>']
        else:
            rel = np.linalg.inv(ref[parent]) @ ref[ci]
            head = f'<body name="b{ci}" pos="{_vec(rel[:3, 3])}" quat="{_quat(rel[:3, :3])}">'
            m = hinges[ci][1]
            pt = morph.part(m).part_type
            ta = poses[(m, "a")]
            origin = ta[:3, :3] @ np.asarray(pt.hinge_origin) + ta[:3, 3]
            axis = ta[:3, :3] @ np.asarray(pt.hinge_axis)
            inv = np.linalg.inv(ref[ci])
            o_loc = inv[:3, :3] @ origin + inv[:3, 3]
            a_loc = inv[:3, :3] @ axis
            # child = segment b rotates +q about the axis relative to a; flip if child is a
            if body_of[(m, "b")] != ci:
                a_loc = -a_loc
            tau = pt.servo.max_torque
            joint = [
                f'<joint name="{m}" type="hinge" pos="{_vec(o_loc)}" axis="{_vec(a_loc)}" '
                f'actuatorfrcrange="{-tau} {tau}" actuatorfrclimited="true"/>'
            ]
        inner = joint + geoms(ci)
        for ch in children[ci]:
            inner += body(ch, ci)
        return [head] + inner + ["</body>"]

    acts = []
    for m in morph.module_names:
        s = morph.part(m).part_type.servo
        acts.append(
            f'<position joint="{m}" kp="{s.stiffness}" kv="{s.damping}" forcelimited="true" '
            f'forcerange="{-s.max_torque} {s.max_torque}" ctrlrange="{s.q_min} {s.q_max}" '
            'ctrllimited="true"/>'
        )
    for m in morph.module_names:  # back-EMF: -tau / w_nl * w (zero command), summed and clipped
        s = morph.part(m).part_type.servo
        acts.append(
            f'<velocity joint="{m}" kv="{s.max_torque / s.no_load_speed}" ctrllimited="false"/>'
        )
    return "\n".join(
        [
            f'<mujoco model="{morph.name}">',
            f'<option timestep="{timestep}" gravity="0 0 -9.81" integrator="implicitfast"/>',
            f'<default><geom contype="1" conaffinity="0" friction="{cof} 0.005 0.0001"/></default>',
            "<worldbody>",
            '<geom name="floor" type="plane" size="5 5 0.1" contype="0" conaffinity="1"/>',
            *body(0, None),
            "</worldbody>",
            "<actuator>",
            *acts,
            "</actuator>",
            "</mujoco>",
        ]
    )


def run_mujoco_gait(morph: Morphology, gait: SineGait, duration: float, timestep: float = 1e-3):
    """Drive the MuJoCo twin with ``gait`` (set-points every 10 ms, amplitudes ramped in over
    1 s as ``run_gait``); return (real-time factor in CPU time, marker-body displacement, m)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(morphology_to_mjcf(morph, timestep=timestep))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    p0 = data.xpos[1].copy()
    sub = int(round(0.01 / timestep))
    n = int(round(duration / 0.01))
    t0 = time.process_time()
    nj = len(morph.module_names)
    for k in range(n):
        data.ctrl[:nj] = gait.targets(k * 0.01)
        for _ in range(sub):
            mujoco.mj_step(model, data)
    wall = time.process_time() - t0
    if not np.all(np.isfinite(data.qpos)):
        raise RuntimeError("MuJoCo run diverged")
    return n * 0.01 / wall, data.xpos[1] - p0
