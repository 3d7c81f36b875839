"""Ground contact: the settings, the named contact models, the corner geometry and the law.

Every block carries contact spheres at (a chosen subset of) its corners; each sphere touches a
huge ground sphere (a plane in practice) through Exudyn's ``ObjectContactSphereSphere``:
penalty normal force with Hunt-Crossley damping and regularised Coulomb friction.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import partial

import numpy as np

from multibody._exudyn import eii, exu
from multibody._parts import Block, PartType
from multibody._registry import Registry
from multibody.errors import SettingsError

#: Values of :attr:`ContactSettings.corners`.
CORNER_CHOICES = ("bottom", "bottom_outer", "all", "none")
_OV = exu.OutputVariableType


@dataclass(frozen=True)
class ContactSettings:
    """Penalty contact of corner spheres against a huge ground sphere (a plane in practice).

    Parameters
    ----------
    stiffness : float
        Normal contact stiffness per corner, N/m.
    damping : float
        Linear normal contact damping per corner, N s/m (0 by default: a linear damper jumps
        at touch-down and made Newton fail; Hunt-Crossley damping is used instead).
    friction_regularization : float
        Velocity below which Coulomb friction is proportional to slip velocity, m/s.
    sphere_radius : float
        Radius of the corner contact spheres, m.
    ground_radius : float
        Radius of the ground sphere, m (1e4 m: 12.5 um drop at 0.5 m from the origin).
    impact_model : int
        Exudyn impact model: 0 linear spring (+ linear damping), 1 Hunt-Crossley (damping
        grows with penetration: continuous at touch-down), 2 Gonthier et al.
    restitution : float
        Coefficient of restitution used by impact models 1 and 2.
    minimum_impact_velocity : float
        Lower bound of the impact velocity in the damping of impact models 1 and 2, m/s.
    activation_margin : float or None
        Height above the ground, m, below which a corner sphere's contact is active (3 mm);
        higher spheres are switched off between set-point intervals (``ContactGate``). Exact:
        a sphere off the ground exerts no force, and the runs are bit-identical to runs with
        every sphere always active (measured, ``docs/notes/multibody-yamor-speed.md``; at 3 mm
        no switched-off sphere came closer than 2.9 mm to the ground at any step, random gaits
        of up to 1.4 rad and 2.5 Hz included, ``docs/notes/multibody-feed.md``); ``None``
        keeps every sphere active.
    block_gate_min_off : int
        Inside a set-point block longer than the gate's 20 ms horizon the gate runs at every
        set-point period (:class:`BlockGate`, ~30 us per update) if at least this many spheres
        are above ``activation_margin`` at the block's start; otherwise every sphere stays
        active for the block. 16: an update costs about what eight switched-off spheres save
        over a set-point period, and fewer are off later in a block than at its start
        (Minibot at ``"bottom"``, 16 spheres, ~6 off: the gate in blocks 3-10 % slower with
        8-12; Y-bot and Lizard, 20-40 off: 5-8 % faster with 8-20;
        ``docs/notes/multibody-feed.md``). Exact either way.
    corners : str
        ``"bottom"`` (default): the corners of each block that face the ground at zero joint
        angles (on the 12 validation gaits the same crawls as every corner);
        ``"bottom_outer"``: the same without a module's inner corners on its hinge plane
        (fewer contacts, crawls up to 45 % off; the default of version 0.1);
        ``"all"``: every block vertex (robots that roll or flip); ``"none"``: no ground
        contact (rigs).
    """

    stiffness: float = 1.0e4
    damping: float = 0.0
    friction_regularization: float = 1.0e-2
    sphere_radius: float = 2.0e-3
    ground_radius: float = 1.0e4
    impact_model: int = 1
    restitution: float = 0.3
    minimum_impact_velocity: float = 0.01
    corners: str = "bottom"
    activation_margin: float | None = 0.003
    block_gate_min_off: int = 16

    def check(self) -> None:
        """Raise :class:`SettingsError` for an unknown corner choice or impact velocity."""
        if self.corners not in CORNER_CHOICES:
            raise SettingsError(
                f"ContactSettings.corners must be 'bottom', 'bottom_outer', 'all' or 'none', "
                f"got {self.corners!r}"
            )
        v0 = self.minimum_impact_velocity
        if not (math.isfinite(v0) and v0 >= 0.0):
            raise SettingsError(
                f"ContactSettings.minimum_impact_velocity must be a finite number >= 0 m/s, "
                f"got {v0}"
            )
        m = self.activation_margin
        if m is not None and not (isinstance(m, int | float) and math.isfinite(m) and m > 0.0):
            raise SettingsError(
                f"ContactSettings.activation_margin must be None or a finite number > 0 m, "
                f"got {m!r}"
            )
        k = self.block_gate_min_off
        if not (isinstance(k, int) and not isinstance(k, bool) and k >= 0):
            raise SettingsError(
                f"ContactSettings.block_gate_min_off must be an integer >= 0, got {k!r}"
            )


#: Contact models by name; ``SimSettings(contact=NAME)`` makes one. ``"default"`` is the
#: validated model, ``"sweep"`` a softer, faster one for parameter sweeps.
CONTACT_MODELS: Registry[ContactSettings] = Registry("contact model", SettingsError)
CONTACT_MODELS.register("default", ContactSettings)
CONTACT_MODELS.register(
    "sweep", partial(ContactSettings, stiffness=1.0e3, friction_regularization=3.0e-2)
)


class _Presets(Mapping):
    """Read-only ``{name: ContactSettings}`` view of :data:`CONTACT_MODELS`."""

    def __getitem__(self, name: str) -> ContactSettings:
        if name not in CONTACT_MODELS:
            raise KeyError(name)
        return CONTACT_MODELS.make(name)

    def __iter__(self) -> Iterator[str]:
        return iter(CONTACT_MODELS.names())

    def __len__(self) -> int:
        return len(CONTACT_MODELS)


#: The registered contact models as a mapping (kept for existing callers).
CONTACT_PRESETS: Mapping[str, ContactSettings] = _Presets()


# ---------------------------------------------------------------------- corner geometry
def contact_points(b: Block, r: float) -> np.ndarray:
    """Centres of spheres of radius ``r`` (m) inset into every corner of block ``b``.

    Returns an (n_vertices, 3) array in the part frame, m.
    """
    v = b.vertices()
    c = np.asarray(b.center)
    if b.sides == 0:
        return v - r * np.sign(v - c)
    d = v - c
    horiz = d.copy()
    horiz[:, 2] = 0.0
    horiz /= np.linalg.norm(horiz, axis=1, keepdims=True)
    return v - r * horiz - r * np.sign(d[:, 2:3]) * np.array([0.0, 0.0, 1.0])


def select_corners(pt: PartType, b: Block, pose: np.ndarray, cs: ContactSettings) -> np.ndarray:
    """Contact-sphere centres (part frame, m) of block ``b`` of a part at world ``pose``.

    ``cs.corners`` chooses them (see :class:`ContactSettings`): ``"bottom"`` keeps the
    vertices on the face nearest the ground, ``"bottom_outer"`` drops from those the ones on
    a module's hinge plane.
    """
    pts = contact_points(b, cs.sphere_radius)
    if cs.corners == "none":
        return pts[:0]
    if cs.corners == "all":
        return pts
    world_z = (pts @ pose[:3, :3].T + pose[:3, 3])[:, 2]
    on_bottom = world_z < world_z.min() + 1e-6
    pts = pts[on_bottom]
    if pt.active and cs.corners == "bottom_outer":
        axis = np.asarray(pt.hinge_axis)
        rel = b.vertices()[on_bottom] - np.asarray(pt.hinge_origin)
        rel_perp = rel - np.outer(rel @ axis, axis)
        # drop corners on the hinge plane (x = hinge x in the module frame)
        pts = pts[np.abs(rel_perp[:, 0]) > 1e-9]
    return pts


def ground_clearance(morph, poses: Mapping, r: float) -> float:
    """Lift (m) that puts the lowest corner sphere of any block on the ground.

    ``poses`` maps each segment of ``morph`` to its 4x4 world pose; every corner counts.
    """
    lowest = np.inf
    for p in morph.parts:
        for seg, blocks in p.part_type.blocks.items():
            t = poses[(p.name, seg)]
            for b in blocks:
                pts = contact_points(b, r) @ t[:3, :3].T + t[:3, 3]
                lowest = min(lowest, float(pts[:, 2].min()))
    return r - lowest


# ---------------------------------------------------------------------- the contact law
def add_ground(mbs, cs: ContactSettings) -> tuple[int, int]:
    """Add the ground object and the centre marker of the ground sphere; their indices."""
    ground = mbs.AddObject(eii.ObjectGround())
    marker = mbs.AddMarker(
        eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, -cs.ground_radius])
    )
    return ground, marker


def add_corner_contact(
    mbs, ground_marker: int, body: int, local: np.ndarray, cs: ContactSettings, cof: float
) -> int:
    """Add one corner sphere at ``local`` (body frame, m) of ``body``; the contact's index.

    ``cof`` is the Coulomb coefficient of friction against the ground.
    """
    mk = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=list(local)))
    return add_sphere_contact(mbs, ground_marker, mk, cs, cof)


def add_sphere_contact(
    mbs, ground_marker: int, marker: int, cs: ContactSettings, cof: float
) -> int:
    """Add a contact sphere at an existing rigid ``marker`` against the ground; its index."""
    mk = marker
    nd = mbs.AddNode(
        eii.NodeGenericData(numberOfDataCoordinates=4, initialCoordinates=[0.1, 0.0, 0.0, 0.0])
    )
    return mbs.AddObject(
        eii.ObjectContactSphereSphere(
            markerNumbers=[ground_marker, mk],
            nodeNumber=nd,
            spheresRadii=[cs.ground_radius, cs.sphere_radius],
            dynamicFriction=cof,
            frictionProportionalZone=cs.friction_regularization,
            contactStiffness=cs.stiffness,
            contactDamping=cs.damping,
            impactModel=cs.impact_model,
            restitutionCoefficient=cs.restitution,
            minimumImpactVelocity=cs.minimum_impact_velocity,
        )
    )


def contact_forces(mbs, contacts: list[int]) -> np.ndarray:
    """Ground reaction force on each corner sphere, N, shape (n_contacts, 3)."""
    # the connector reports the force on marker 0 (the ground sphere); negate for the robot
    forces = -np.array([mbs.GetObjectOutput(c, _OV.Force) for c in contacts])
    return forces.reshape(-1, 3)


def max_penetration(mbs, contacts: list[int]) -> float:
    """Largest corner penetration into the ground, m (0 if none touches)."""
    gaps = [float(np.ravel(mbs.GetObjectOutput(c, _OV.DisplacementLocal))[0]) for c in contacts]
    return float(max(0.0, -min(gaps))) if gaps else 0.0


# ---------------------------------------------------------------------- switching spheres off
class ContactGate:
    """Switches off the contact spheres far above the ground, between set-point intervals.

    Every contact is evaluated in each Newton residual and Jacobian whether it touches or not;
    with ``corners="all"`` half of them (the top corners) never touch, and a lifted leg's
    bottom corners do not either. Before each interval (:meth:`update`) the gate computes the
    height of every sphere above the ground from the body coordinates (one vectorised pass)
    and activates exactly those below ``margin`` now or at the end of the interval,
    extrapolated from the last interval's motion with a safety factor of 2; the others are
    switched off (``activeConnector``). Inside a set-point block, one solver call over many
    intervals, :class:`BlockGate` does the same at every set-point period. A sphere above the
    ground exerts no force, so the run is the same; a sphere switched on again still holds
    its lift-off state.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The assembled system.
    contacts : sequence of int
        Contact object indices (``ObjectContactSphereSphere``, marker 1 on the body).
    node_index : sequence of int
        First ODE2 coordinate of the body node carrying each contact.
    reference : ndarray
        Reference ODE2 coordinates of the system (position, Euler parameters per node).
    radius : float
        Sphere radius, m.
    margin : float
        Activation height of a sphere's lowest point above the ground, m.
    gravity : float
        Gravitational acceleration, m/s^2 (a sphere at rest may start to fall).
    block_min_off : int
        Least number of spheres above the margin for the gate to run inside a set-point
        block (``ContactSettings.block_gate_min_off``).
    """

    #: Factor on the last interval's approach when predicting the next interval's heights.
    SAFETY = 2.0
    #: Longest interval, s, with spheres switched off (longer ones: all active, and the first
    #: interval after a reset too, when there is no last motion to extrapolate).
    MAX_INTERVAL = 0.02

    def __init__(
        self,
        mbs,
        contacts,
        node_index,
        reference,
        radius: float,
        margin: float,
        gravity: float = 9.81,
        block_min_off: int = 16,
    ) -> None:
        self.mbs = mbs
        self.block_min_off = int(block_min_off)
        self.gravity = abs(float(gravity))
        self.contacts = [int(c) for c in contacts]
        self.margin = float(margin)
        self.radius = float(radius)
        nodes, body = np.unique(np.asarray(node_index, dtype=int), return_inverse=True)
        self._rows = nodes[:, None] + np.arange(7)  # (x, y, z, e0..e3) of each body node
        self._ref = np.asarray(reference, dtype=float)[self._rows]
        local = np.array(
            [
                mbs.GetMarker(mbs.GetObject(c)["markerNumbers"][1])["localPosition"]
                for c in self.contacts
            ],
            dtype=float,
        ).reshape(-1, 3)
        self._map = _height_map(body, local, len(nodes))
        self.active = np.ones(len(self.contacts), dtype=bool)
        self.switches = 0
        self.active_sum = 0  # active spheres summed over the intervals since the reset
        self.intervals = 0
        self._z_prev: np.ndarray | None = None
        self._dt_prev = 0.0
        self._t_prev: float | None = None  # time of the last update_at, s

    def heights(self) -> np.ndarray:
        """Height of each sphere's lowest point above the plane z = 0, m."""
        q = self.mbs.systemData.GetODE2Coordinates()[self._rows] + self._ref
        e = q[:, 3:7]
        features = np.concatenate((q[:, 2:3], (e[:, :, None] * e[:, None, :]).reshape(-1, 16)), 1)
        return self._map @ features.ravel() - self.radius

    def worth_running_in_blocks(self) -> bool:
        """At least :attr:`block_min_off` spheres above the margin now."""
        return bool(np.count_nonzero(self.heights() >= self.margin) >= self.block_min_off)

    def reset(self) -> None:
        """Every sphere active again (a run starts with the assembled contact state)."""
        self._set(np.ones(len(self.contacts), dtype=bool))
        self._z_prev = None
        self._dt_prev = 0.0
        self._t_prev = None
        self.switches = 0
        self.active_sum = 0
        self.intervals = 0

    @property
    def mean_active(self) -> float:
        """Mean number of active spheres per interval since the reset (all if none yet)."""
        return self.active_sum / self.intervals if self.intervals else float(len(self.active))

    def update(self, dt: float, now: float | None = None) -> None:
        """Choose the active spheres for the next ``dt`` s from the present state.

        For calls of one interval each: the approach rate is taken over the last update's
        ``dt``, or, right after a set-point block (:meth:`update_at`), over the time since
        that block's last update to ``now`` (s).
        """
        since = self._dt_prev if now is None or self._t_prev is None else now - self._t_prev
        self._t_prev = None
        self._choose(dt, since)

    def update_at(self, dt: float, now: float) -> None:
        """The same at time ``now`` (s) inside a long solver call (:class:`BlockGate`).

        The approach rate is taken over the time since the last update; a re-solve from an
        earlier time (``now`` before the last update) forgets the motion, so every sphere is
        active for this update's ``dt``.
        """
        since = self._dt_prev if self._t_prev is None else now - self._t_prev
        self._t_prev = now
        self._choose(dt, since)

    def _choose(self, dt: float, since: float) -> None:
        """Activate the spheres that may come below the margin in ``dt`` s (``since``: s)."""
        z = self.heights()
        if self._z_prev is None or dt > self.MAX_INTERVAL or since <= 0.0 or not self.contacts:
            self._z_prev, self._dt_prev = z, dt
            self._set(np.ones(len(self.contacts), dtype=bool))
            self._count()
            return
        rate = np.minimum((z - self._z_prev) / since, 0.0)
        low = z + self.SAFETY * (rate * dt - 0.5 * self.gravity * dt * dt)
        self._z_prev, self._dt_prev = z, dt
        self._set(np.minimum(z, low) < self.margin)
        self._count()

    def _count(self) -> None:
        self.active_sum += int(self.active.sum())
        self.intervals += 1

    def _set(self, want: np.ndarray) -> None:
        for k in np.flatnonzero(want != self.active):
            self.mbs.SetObjectParameter(self.contacts[k], "activeConnector", bool(want[k]))
            self.switches += 1
        self.active = want


class BlockGate:
    """Runs a :class:`ContactGate` inside one long solver call (a set-point block).

    Installed as Exudyn's PreStep user function for the call. At the first step that starts
    ``period`` s or more after the last update, the gate is updated from the step's start
    state for ``period + max_step`` s: up to the next update at the latest, which comes at
    the start of the first step beginning ``period`` s later. A step retried at a smaller
    size starts at the same time and changes nothing; a re-solve from an earlier time (a
    recovery of the block) updates the gate at once, without its motion history (every
    sphere active for a period).

    Parameters
    ----------
    gate : ContactGate
        The gate.
    integ : Integrator
        The integrator running the call (a step starts at the current time less the step).
    period : float
        Time between updates, s (the set-point period).
    max_step : float
        Largest solver step, s.
    """

    def __init__(self, gate: ContactGate, integ, period: float, max_step: float):
        self.gate = gate
        self.integ = integ
        self.period = float(period)
        self.horizon = float(period + max_step)
        self._last: float | None = None  # start of the step of the last update, s

    def __call__(self, mbs, t: float) -> bool:
        it = self.integ.solver.it
        start = float(it.currentTime - it.currentStepSize)
        last = self._last
        if (
            last is None  # the call's first step
            or start >= last + self.period - _TIME_EPS
            or start < last - _TIME_EPS  # solved again from an earlier time
        ):
            self.gate.update_at(self.horizon, start)
            self._last = start
        return True


#: Tolerance on step start times, s (Exudyn sums step sizes into the time).
_TIME_EPS = 1.0e-9


def _height_map(body: np.ndarray, local: np.ndarray, n_bodies: int) -> np.ndarray:
    """Matrix from per-body (z, e_j e_k) features to the height of each sphere's centre.

    The height of a point at ``local`` (body frame) of a body at height ``z`` with Euler
    parameters ``e`` is ``z + R[2] @ local``, and the third row of the rotation matrix is
    ``(2 (e1 e3 - e0 e2), 2 (e2 e3 + e0 e1), e0^2 - e1^2 - e2^2 + e3^2)``: linear in the
    products ``e_j e_k`` (column ``1 + 4 j + k`` of a body's 17 features).
    """
    m = np.zeros((len(body), n_bodies, 17))
    lx, ly, lz = local[:, 0], local[:, 1], local[:, 2]
    rows = np.arange(len(body))
    for (j, k), coef in (
        ((1, 3), 2 * lx),
        ((0, 2), -2 * lx),
        ((2, 3), 2 * ly),
        ((0, 1), 2 * ly),
        ((0, 0), lz),
        ((1, 1), -lz),
        ((2, 2), -lz),
        ((3, 3), lz),
    ):
        m[rows, body, 1 + 4 * j + k] = coef
    m[rows, body, 0] = 1.0
    return m.reshape(len(body), -1)
