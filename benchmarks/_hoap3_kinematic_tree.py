"""HOAP-3 as a floating-base ObjectKinematicTree (the route not taken), against rigid bodies.

The same bodies, inertias, joints and sole contact as ``build_humanoid``, as one kinematic
tree: 3 prismatic + 3 revolute base joints (Euler angles z-y-x), then the 10 leg joints;
servos as the tree's linear PD (stiffness; damping + stall torque / no-load speed: the
project's servo law linearised, no saturation), set-points fed every 10 ms through
``jointPositionOffsetVector``; the project's integrator and solver settings. Prints the
standing and walking real-time factors (CPU) of both routes in one run
(``docs/notes/hoap3-model.md``).

Usage: ``python benchmarks/_hoap3_kinematic_tree.py``
"""

from __future__ import annotations

import time

import numpy as np

from multibody import (
    SimSettings,
    WalkPlan,
    build_humanoid,
    humanoid_settings,
    load_humanoid,
    plan_walk,
    run_trajectory,
)
from multibody._contact import add_ground, add_sphere_contact
from multibody._exudyn import eii, exu
from multibody._solver import Integrator

_JT = exu.JointType
_AXIS = {0: _JT.RevoluteX, 1: _JT.RevoluteY, 2: _JT.RevoluteZ}


def build_tree(model, settings):
    """(mbs, tree object, number of coordinates) of ``model`` as a kinematic tree."""
    cs = settings.contact_settings
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    _, m_ground = add_ground(mbs, cs)
    types = [_JT.PrismaticX, _JT.PrismaticY, _JT.PrismaticZ, _JT.RevoluteZ, _JT.RevoluteY,
             _JT.RevoluteX]  # fmt: skip
    parents, offsets = [-1, 0, 1, 2, 3, 4], [[0.0, 0.0, 0.0]] * 6
    masses, inertias, coms = [0.0] * 5, [np.zeros((3, 3))] * 5, [[0.0, 0.0, 0.0]] * 5
    trunk = model.bodies[0]
    masses.append(trunk.mass)
    inertias.append(trunk.inertia())
    coms.append(list(trunk.com))
    link = {trunk.name: 5}
    for j in model.joints:
        b = model.body(j.child)
        types.append(_AXIS[j.axis])
        parents.append(link[j.parent])
        offsets.append(list(j.position))
        masses.append(b.mass)
        inertias.append(b.inertia())
        coms.append(list(b.com))
        link[j.child] = len(types) - 1
    n = len(types)
    q0 = np.zeros(n)
    q0[2] = model.standing_height()
    sv = model.servo
    node = mbs.AddNode(eii.NodeGenericODE2(referenceCoordinates=[0.0] * n,
                                           initialCoordinates=list(q0),
                                           initialCoordinates_t=[0.0] * n,
                                           numberOfODE2Coordinates=n))  # fmt: skip
    lists = []
    for kind, items in ((exu.Matrix3DList, [np.eye(3)] * n), (exu.Vector3DList, offsets),
                        (exu.Matrix3DList, inertias), (exu.Vector3DList, coms)):  # fmt: skip
        lst = kind()
        for x in items:
            lst.Append(x)
        lists.append(lst)
    tree = mbs.AddObject(eii.ObjectKinematicTree(
        nodeNumber=node, jointTypes=types, linkParents=parents, jointTransformations=lists[0],
        jointOffsets=lists[1], linkInertiasCOM=lists[2], linkCOMs=lists[3], linkMasses=masses,
        baseOffset=[0.0, 0.0, 0.0], gravity=[0.0, 0.0, -settings.gravity],
        jointPControlVector=[0.0] * 6 + [sv.stiffness] * 10,
        jointDControlVector=[0.0] * 6 + [sv.damping + sv.max_torque / sv.no_load_speed] * 10,
        jointPositionOffsetVector=[0.0] * n, jointVelocityOffsetVector=[0.0] * n))  # fmt: skip
    for side in "rl":
        for p in model.sole_points():
            mk = mbs.AddMarker(eii.MarkerKinematicTreeRigid(
                objectNumber=tree, linkNumber=link[f"{side}_foot"], localPosition=list(p)))
            add_sphere_contact(mbs, m_ground, mk, cs, settings.cof)
    mbs.Assemble()
    return mbs, tree, n


def run_tree(mbs, tree, n, settings, feed, duration):
    """Feed ``feed(t)`` every 10 ms; (rtf on CPU, fell, base coordinates)."""
    cfg = exu.ConfigurationType
    sd = mbs.systemData
    integ = Integrator(mbs, settings.solver)
    integ.start((np.asarray(sd.GetODE2Coordinates(configuration=cfg.Initial)), np.zeros(n),
                 np.asarray(sd.GetDataCoordinates(configuration=cfg.Initial)),
                 np.asarray(sd.GetAECoordinates(configuration=cfg.Initial))))  # fmt: skip
    steps = int(round(duration / 0.01))
    c0 = time.process_time()
    fell = False
    for k in range(steps):
        mbs.SetObjectParameter(tree, "jointPositionOffsetVector", [0.0] * 6 + list(feed(k * 0.01)))
        ok = integ.solve_to((k + 1) * 0.01)
        q = np.asarray(sd.GetODE2Coordinates())
        if not ok or abs(q[4]) > 0.8 or abs(q[5]) > 0.8:
            fell = True
            break
    return duration / (time.process_time() - c0), fell, q[:3]


def main() -> None:
    """Both routes, standing 3 s and the 8-step reference walk."""
    model = load_humanoid("hoap3")
    settings = humanoid_settings(model, SimSettings())
    gait = plan_walk(model, WalkPlan(n_steps=8))
    dur = gait.plan.duration
    mbs, tree, n = build_tree(model, settings)
    for label, feed, d in (("stand", lambda t: np.zeros(10), 3.0), ("walk", gait.at, dur)):
        rtf, fell, base = run_tree(mbs, tree, n, settings, feed, d)
        print(f"kinematic tree {label}: rtf {rtf:.2f}, fell {fell}, base {np.round(base, 4)}")
    sim = build_humanoid(model)
    r = run_trajectory(sim, lambda t: np.zeros(10), 3.0)
    print(f"rigid bodies stand: rtf {3.0 / r.cpu_time:.2f}")
    r = run_trajectory(sim, gait.at, dur, window=(gait.plan.walk_start, dur))
    print(f"rigid bodies walk: rtf {dur / r.cpu_time:.2f}, fell {r.fell}, "
          f"distance {r.distance:.4f} m")


if __name__ == "__main__":
    main()
