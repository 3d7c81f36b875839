"""The stepping API: :class:`RobotSim` (build once, reset, set targets, advance, read sensors).

The jobs live beside it: assembly in ``_build``, ground contact in ``_contact``, the solver and
its settings in ``_solver`` (Jacobian reuse in ``_jacobian``), retries of failed intervals in
``_recovery``, divergence checks in ``_divergence`` and sensor reading in ``_sensors``.
"""

from __future__ import annotations

import math

import numpy as np

from multibody._build import BuiltSystem, build_system
from multibody._contact import BlockGate, ContactGate, ground_clearance, max_penetration
from multibody._divergence import DivergenceCheck
from multibody._exudyn import RotationMatrix2EulerParameters, exu
from multibody._morphology import Morphology
from multibody._recovery import solve_interval
from multibody._sensors import Readout, Sensors
from multibody._settings import SimSettings
from multibody._solver import Integrator
from multibody.errors import SettingsError

_TICKS_PER_S = 1_000_000_000  # simulated time is an integer number of nanoseconds
_CFG = exu.ConfigurationType


def _ep_from_matrix(rot: np.ndarray) -> np.ndarray:
    return np.asarray(RotationMatrix2EulerParameters(rot))


class RobotSim:
    """A robot in Exudyn that a co-simulation master can step.

    The system is assembled once; :meth:`advance` continues the same solver (no re-assembly, no
    re-initialisation), :meth:`set_targets` only writes the servos' set-point parameters and
    :meth:`reset` starts a run again that repeats a fresh build's run bit for bit.

    Parameters
    ----------
    morph : Morphology
        The robot.
    settings : SimSettings
        Contact, friction and solver settings.
    """

    def __init__(self, morph: Morphology, settings: SimSettings | None = None) -> None:
        self.morphology = morph
        self.settings = settings or SimSettings()
        self._sys: BuiltSystem = build_system(morph, self.settings)
        mbs = self._sys.mbs
        self._q_lo = np.array([s.q_min for s in self._sys.servos])
        self._q_hi = np.array([s.q_max for s in self._sys.servos])
        self._targets = np.zeros(self.n_joints)
        sd = mbs.systemData
        self._ode2_initial = np.asarray(sd.GetODE2Coordinates(configuration=_CFG.Initial)).copy()
        self._ref_coords = np.asarray(sd.GetODE2Coordinates(configuration=_CFG.Reference)).copy()
        self._data_initial = np.asarray(sd.GetDataCoordinates(configuration=_CFG.Initial)).copy()
        self._ae_initial = np.asarray(sd.GetAECoordinates(configuration=_CFG.Initial)).copy()
        self._node_slices = [mbs.GetNodeODE2Index(n) for n in self._sys.body_nodes]
        self._z_idx = np.array([i + 2 for i in self._node_slices])
        self._divergence = DivergenceCheck(
            mbs,
            self._node_slices,
            self._ref_coords[self._z_idx],
            self._sys.body_names,
            morph.name,
            self.settings,
        )
        self._integ = Integrator(mbs, self.settings.solver)
        cs = self.settings.contact_settings
        self._gate: ContactGate | None = None
        if cs.activation_margin is not None and self._sys.contacts:
            self._gate = ContactGate(
                mbs,
                self._sys.contacts,
                [self._node_slices[b] for b in self._sys.contact_body],
                self._ref_coords,
                cs.sphere_radius,
                cs.activation_margin,
                self.settings.gravity,
                cs.block_gate_min_off,
            )
        self._read = Readout(self._sys, self.settings.gravity)
        self._ticks = 0
        self.reset()

    # ------------------------------------------------------------------ properties
    @property
    def n_joints(self) -> int:
        """Number of actuated hinges."""
        return len(self._sys.springs)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Hinge names in joint order."""
        return self.morphology.joint_names

    @property
    def n_contacts(self) -> int:
        """Number of corner contact spheres against the ground (ContactSettings.corners)."""
        return len(self._sys.contacts)

    @property
    def body_names(self) -> tuple[str, ...]:
        """Rigid bodies (clusters of rigidly connected segments)."""
        return tuple(self._sys.body_names)

    @property
    def time(self) -> float:
        """Simulated time since the last reset, s (whole nanoseconds: no float drift)."""
        return self._ticks / _TICKS_PER_S

    @property
    def solver_steps(self) -> int:
        """Time steps taken since the last reset."""
        return self._integ.steps

    def solver_statistics(self) -> dict[str, int]:
        """Work done since the last reset (for benchmarks and tuning).

        Returns
        -------
        dict
            ``steps`` (accepted time steps), ``newton_iterations``, ``jacobians`` (computed),
            ``jacobians_reused`` (kept across :meth:`advance` calls),
            ``discontinuous_iterations`` (contact/friction state iterations) and
            ``recoveries`` (re-solves of intervals in which Exudyn failed, one or two per
            failed interval, see :meth:`advance`), ``contact_switches`` (contact spheres
            switched on or off by :attr:`ContactSettings.activation_margin`) and
            ``active_contacts`` (the mean number of active spheres per update of the gate:
            one per :meth:`advance` call, one per set-point period inside a block where the
            gate runs, a float).
        """
        st = self._integ.statistics()
        gate = self._gate
        st["contact_switches"] = gate.switches if gate is not None else 0
        st["active_contacts"] = gate.mean_active if gate is not None else float(self.n_contacts)
        return st

    # ------------------------------------------------------------------ stepping API
    def reset(self, q0: np.ndarray | None = None, height: float = 0.0) -> None:
        """Put the robot back on the ground at joint angles ``q0`` (rad), at rest, time 0.

        The system is not rebuilt; a new solver starts from the assembled state, so a run after
        a reset repeats a fresh build's run bit for bit. Set-points are set to ``q0``
        (clipped). Robots with closed kinematic loops accept only zero angles. With
        ``fixed_parts`` the first body stays where it was built (no drop onto the ground).

        Parameters
        ----------
        q0 : ndarray, optional
            Joint angles, rad, shape (n_joints,); zeros by default.
        height : float
            Extra height of the lowest contact point above the ground, m (drop tests).
        """
        q = np.zeros(self.n_joints) if q0 is None else self._check_q(q0, "q0")
        q = np.clip(q, self._q_lo, self._q_hi)
        if np.any(q != 0.0) and self.morphology.has_loops:
            raise SettingsError(
                f"reset(q0): robot {self.morphology.name!r} has a closed kinematic loop; "
                "only q0 = 0 is supported"
            )
        coords = self._coordinates_for(q)
        if height:
            coords[self._z_idx] += float(height)
        self._targets = q
        self._sys.feed.reset(q)
        if self._gate is not None:
            self._gate.reset()
        # the assembled contact and constraint state, not what a recovery last left in the
        # Initial configuration (that made a reset after a recovery differ from a fresh run)
        self._integ.start((coords, np.zeros_like(coords), self._data_initial, self._ae_initial))
        self._ticks = 0
        err = self._divergence("reset", 0.0)
        if err is not None:
            raise err

    def _coordinates_for(self, q: np.ndarray) -> np.ndarray:
        if not np.any(q):
            return self._ode2_initial.copy()
        poses = self.morphology.segment_poses(q)
        # keep the first body where it was; drop the robot onto the ground
        first = self.morphology.clusters[0][0]
        shift = self._sys.body_ref[0] @ np.linalg.inv(poses[first])
        coords = np.zeros_like(self._ref_coords)
        for bi, cluster in enumerate(self.morphology.clusters):
            t = shift @ poses[cluster[0]]
            idx = self._node_slices[bi]
            ref = self._ref_coords[idx : idx + 7]
            coords[idx : idx + 3] = t[:3, 3] - ref[:3]
            coords[idx + 3 : idx + 7] = _ep_from_matrix(t[:3, :3]) - ref[3:7]
        if not self.settings.fixed_parts:
            moved = {k: shift @ t for k, t in poses.items()}
            r = self.settings.contact_settings.sphere_radius
            coords[self._z_idx] += ground_clearance(self.morphology, moved, r)
        return coords

    def _check_q(self, q: np.ndarray, what: str) -> np.ndarray:
        arr = np.asarray(q, dtype=float).reshape(-1)
        if arr.shape != (self.n_joints,):
            raise SettingsError(
                f"{what} must have shape ({self.n_joints},) for joints {self.joint_names}, "
                f"got shape {np.shape(q)}"
            )
        if not np.all(np.isfinite(arr)):
            raise SettingsError(f"{what} must be finite, got {arr}")
        return arr

    def set_targets(self, q_ref: np.ndarray) -> None:
        """Servo set-points, rad, shape (n_joints,), clipped to each servo's range.

        The servos see them through the feed of :attr:`SimSettings.feed` (default: ramped
        from the present command to ``q_ref`` over one set-point period; always clipped to the
        servo range).
        """
        q = np.clip(self._check_q(q_ref, "q_ref"), self._q_lo, self._q_hi)
        self._sys.feed.set(q, self.time)
        self._targets = q

    @property
    def setpoint_block(self) -> int:
        """Most set-points one :meth:`advance_setpoints` call may carry."""
        return self._sys.feed.capacity

    def advance_setpoints(self, q_refs: np.ndarray, period: float) -> None:
        """Set-points ``q_refs[k]`` at ``time + k * period`` and advance ``len(q_refs) * period``.

        One solver call instead of ``len(q_refs)`` pairs of :meth:`set_targets` and
        ``advance(period)``, with the same commanded angles (the feed holds the block ahead):
        for open-loop set-points. Failed or diverged blocks are solved again as in
        :meth:`advance`.

        Parameters
        ----------
        q_refs : ndarray, shape (n, n_joints)
            Set-points, rad, clipped to each servo's range; 1 <= n <= :attr:`setpoint_block`.
        period : float
            Time between set-points, s.

        Raises
        ------
        SettingsError
            A block of the wrong shape or size, non-finite set-points or ``period`` <= 0.
        SimulationDiverged
            As :meth:`advance`.
        """
        q = np.asarray(q_refs, dtype=float)
        if q.ndim != 2 or q.shape[1] != self.n_joints or not 1 <= len(q) <= self.setpoint_block:
            raise SettingsError(
                f"advance_setpoints(q_refs): expected shape (n, {self.n_joints}) with 1 <= n <= "
                f"{self.setpoint_block} (SimSettings.setpoint_block) for robot "
                f"{self.morphology.name!r}, got {q.shape}"
            )
        if not (math.isfinite(period) and period > 0.0):
            raise SettingsError(f"advance_setpoints(period): must be > 0 s, got {period}")
        if not np.isfinite(q).all():  # one check per block; the row's message as set_targets'
            bad = int(np.flatnonzero(~np.isfinite(q).all(axis=1))[0])
            self._check_q(q[bad], f"q_refs[{bad}]")
        q = np.clip(q, self._q_lo, self._q_hi)
        ticks = int(round(period * _TICKS_PER_S))
        times = [(self._ticks + k * ticks) / _TICKS_PER_S for k in range(len(q))]
        self._sys.feed.set_block(q, times)
        self._targets = q[-1]
        self._integ.block = len(q) > 1
        try:
            self._solve(len(q) * ticks, len(q) * period, period)
        finally:
            self._integ.block = False

    def advance(self, dt: float) -> None:
        """Advance the simulation by ``dt`` seconds (continuing the same solver).

        An interval in which Exudyn fails, or that ends diverged (NaN, a body faster than the
        limits), is solved again from its start state with a freshly initialised solver: with
        the same settings, then with full Newton at a quarter of the step (``_recovery``).
        Each retry counts in :meth:`solver_statistics` (``recoveries``).

        Raises
        ------
        SimulationDiverged
            A solver failure or divergence that the retries did not resolve (a body that fell
            through the ground included).
        """
        if not dt > 0.0:
            raise SettingsError(f"advance(dt): dt must be > 0 s, got {dt}")
        self._solve(int(round(dt * _TICKS_PER_S)), dt)

    def _solve(self, ticks: int, dt: float, period: float | None = None) -> None:
        """Solve the next ``ticks`` ns (``dt`` s; contact gate, retries), move the clock.

        ``period`` (s): set-points that far apart inside the call (a block); a call longer
        than the gate's horizon then runs the gate at every period (:class:`BlockGate`) where
        enough spheres are off the ground (``ContactSettings.block_gate_min_off``).
        """
        t_end = (self._ticks + ticks) / _TICKS_PER_S
        gate, in_call = self._gate, None
        if gate is not None:
            step = self.settings.solver.step_size
            long_block = period is not None and dt > gate.MAX_INTERVAL >= period + step
            if long_block and gate.worth_running_in_blocks():
                in_call = BlockGate(gate, self._integ, period, step)
                self._sys.mbs.SetPreStepUserFunction(in_call)
            else:
                gate.update(dt, self.time)
        try:
            solve_interval(
                self._integ,
                self.time,
                t_end,
                lambda t: self._divergence("advance", t),
                self.morphology.name,
            )
        finally:
            if in_call is not None:
                self._sys.mbs.SetPreStepUserFunction(0)
        self._ticks += ticks

    # ------------------------------------------------------------------ sensors
    def joint_positions(self) -> np.ndarray:
        """Hinge angles, rad."""
        return self._read.joint_positions()

    def commanded_angles(self) -> np.ndarray:
        """Set-points as the servo law sees them now (after the feed, clipped), rad."""
        return self._sys.feed.commanded(self.time)

    def joint_torques(self) -> np.ndarray:
        """Torques the servos exert on their hinges, N m."""
        return self._read.joint_torques()

    def body_pose(self, bi: int) -> tuple[np.ndarray, np.ndarray]:
        """Rotation matrix and position (m) of body ``bi``'s frame."""
        return self._read.body_pose(bi)

    def body_poses(self) -> np.ndarray:
        """4x4 world poses of all bodies, shape (n_bodies, 4, 4) (positions in m)."""
        out = np.tile(np.eye(4), (len(self._sys.body_nodes), 1, 1))
        for bi in range(len(self._sys.body_nodes)):
            out[bi, :3, :3], out[bi, :3, 3] = self._read.body_pose(bi)
        return out

    def block_geometry(self) -> tuple[tuple[int, np.ndarray, int, tuple[float, ...]], ...]:
        """Drawable blocks: (body index, vertices in the body frame (m), prism sides, RGB)."""
        return tuple((b, v.copy(), n, c) for b, v, n, c in self._sys.body_blocks)

    def marker_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Orientation relative to the start and position (m) of the marker point."""
        return self._read.marker_pose()

    def marker_state(self) -> tuple[np.ndarray, float, bool]:
        """Marker position (m), heading (rad) and upright flag in one call.

        The heading is the yaw of the marker part relative to its start orientation (z-y-x
        angles, as :attr:`Sensors.heading`); upright is False when the part's start "up" axis
        points below horizontal.
        """
        return self._read.marker_state()

    def heading(self) -> float:
        """Yaw of the marker part relative to its start orientation, rad."""
        return self._read.marker_state()[1]

    def upright(self) -> bool:
        """False when the marker part is flipped (start "up" axis below horizontal)."""
        return self._read.marker_state()[2]

    def read_sensors(self) -> Sensors:
        """Snapshot of all measurements (see :class:`Sensors`)."""
        return self._read.sensors(self.time, self._targets)

    def energy(self) -> tuple[float, float]:
        """Kinetic and gravitational potential energy (z = 0 datum) of all bodies, J."""
        return self._read.energy()

    def max_penetration(self) -> float:
        """Largest corner penetration into the ground, m (0 if none touches)."""
        return max_penetration(self._sys.mbs, self._sys.contacts)


def build_robot(morph: Morphology, settings: SimSettings | None = None) -> RobotSim:
    """Build the Exudyn model of ``morph`` (see :class:`RobotSim`).

    Parameters
    ----------
    morph : Morphology
        The robot, e.g. from :func:`multibody.load_morphology`.
    settings : SimSettings, optional
        Defaults: COF 0.8, the validated ``"default"`` contact, generalized-alpha, 2 ms steps.

    Returns
    -------
    RobotSim
    """
    return RobotSim(morph, settings)
