"""The stepping API: :class:`RobotSim` (build once, reset, set targets, advance, read sensors)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from multibody._build import BuiltSystem, build_system, exu
from multibody._geometry import euler_angles_zyx
from multibody._morphology import Morphology
from multibody._sensors import Sensors
from multibody._settings import SimSettings
from multibody.errors import SettingsError, SimulationDiverged

_TICKS_PER_S = 1_000_000_000  # simulated time is an integer number of nanoseconds
_FALL_THROUGH_M = 0.01  # a body frame this far below the ground has fallen through it (m)
_OV = exu.OutputVariableType
_CFG = exu.ConfigurationType


def _ep_from_matrix(rot: np.ndarray) -> np.ndarray:
    from exudyn.rigidBodyUtilities import RotationMatrix2EulerParameters

    return np.asarray(RotationMatrix2EulerParameters(rot))


class _JacobianReuse:
    """Solver hook that keeps the modified-Newton Jacobian across ``SolveSteps`` calls.

    Exudyn requests a new Jacobian at the start of every ``SolveSteps``; with one call per
    set-point interval that is one full (numerically differentiated) Jacobian per macro step.
    Installed with ``SetUserFunctionComputeNewtonJacobian``, this skips that first computation
    (the factorised matrix of the previous interval is kept) when the step size is the one the
    matrix was computed for and no item signalled a Jacobian update; every other request runs
    Exudyn's own computation. Newton's convergence test is unchanged, so only the iteration
    count can change, not the tolerance of the solution.
    """

    def __init__(self) -> None:
        self.interval_start = False  # set by RobotSim.advance before SolveSteps
        self.step_size: float | None = None  # step size of the current matrix; None: no matrix
        self.reused = 0

    def __call__(self, solver, mbs, settings) -> bool:
        if (
            self.interval_start
            and solver.it.currentStepSize == self.step_size
            and not mbs.solverSignalJacobianUpdate
        ):
            self.interval_start = False
            self.reused += 1
            return True
        self.interval_start = False
        solver.SetUserFunctionComputeNewtonJacobian(mbs, None)  # Exudyn's own computation
        try:
            solver.ComputeNewtonJacobian(mbs, settings)
        finally:
            solver.SetUserFunctionComputeNewtonJacobian(mbs, self)
        self.step_size = solver.it.currentStepSize
        return True


class RobotSim:
    """A robot in Exudyn that a co-simulation master can step.

    The system is assembled once; :meth:`advance` continues the same solver (no re-assembly, no
    re-initialisation), :meth:`set_targets` only writes the servos' set-point parameters.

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
        self._q_lo = np.array([s.q_min for s in self._sys.servos])
        self._q_hi = np.array([s.q_max for s in self._sys.servos])
        self._targets = np.zeros(self.n_joints)
        self._sim = self._make_settings()
        self._solver = None  # made by reset(): a new solver for every run
        self._jacobian_reuse: _JacobianReuse | None = None
        ode2 = self._sys.mbs.systemData.GetODE2Coordinates(configuration=_CFG.Initial)
        self._ode2_initial = np.asarray(ode2).copy()
        self._ref_coords = np.asarray(
            self._sys.mbs.systemData.GetODE2Coordinates(configuration=_CFG.Reference)
        ).copy()
        self._node_slices = [self._sys.mbs.GetNodeODE2Index(n) for n in self._sys.body_nodes]
        self._node_idx = np.array([np.arange(i, i + 7) for i in self._node_slices])
        # columns: |v|^2 of each body, then |de/dt|^2 (= |omega|^2 / 4) of each body
        n_b = len(self._node_slices)
        self._sq_select = np.zeros((len(self._ode2_initial), 2 * n_b))
        for bi, i in enumerate(self._node_slices):
            self._sq_select[i : i + 3, bi] = 1.0
            self._sq_select[i + 3 : i + 7, n_b + bi] = 1.0
        self._sq_limits = np.repeat(
            [self.settings.max_speed**2, (0.5 * self.settings.max_angular_speed) ** 2], n_b
        )
        # falling through the ground: a body frame (inside its blocks) this far below it
        self._z_idx = np.array([i + 2 for i in self._node_slices])
        self._z_ref = self._ref_coords[self._z_idx]
        no_ground = self.settings.contact_settings.corners == "none"
        self._z_floor = -np.inf if no_ground else -_FALL_THROUGH_M
        sd = self._sys.mbs.systemData
        self._data_initial = np.asarray(sd.GetDataCoordinates(configuration=_CFG.Initial)).copy()
        self._ae_initial = np.asarray(sd.GetAECoordinates(configuration=_CFG.Initial)).copy()
        self._counts_base: dict[str, int] = {}
        self._steps = 0
        self._recoveries = 0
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
        return self._steps

    def solver_statistics(self) -> dict[str, int]:
        """Work done since the last reset (for benchmarks and tuning).

        Returns
        -------
        dict
            ``steps`` (accepted time steps), ``newton_iterations``, ``jacobians`` (computed),
            ``jacobians_reused`` (kept across :meth:`advance` calls),
            ``discontinuous_iterations`` (contact/friction state iterations) and
            ``recoveries`` (re-solves of intervals in which Exudyn failed, one or two per
            failed interval, see :meth:`advance`).
        """
        it = self._solver.it
        raw = {
            "newton_iterations": int(it.newtonStepsCount),
            "jacobians": int(it.newtonJacobiCount),
            "discontinuous_iterations": int(it.discontinuousIterationsCount),
        }
        raw = {k: v + self._counts_base.get(k, 0) for k, v in raw.items()}
        reused = self._jacobian_reuse.reused if self._jacobian_reuse is not None else 0
        return {
            "steps": self._steps,
            "newton_iterations": raw["newton_iterations"],
            "jacobians": raw["jacobians"] - reused,
            "jacobians_reused": reused,
            "discontinuous_iterations": raw["discontinuous_iterations"],
            "recoveries": self._recoveries,
        }

    def _make_settings(self):
        s = exu.SimulationSettings()
        sv = self.settings.solver
        ti = s.timeIntegration
        ti.endTime = sv.step_size
        ti.numberOfSteps = 1
        ti.verboseMode = 0
        ti.generalizedAlpha.spectralRadius = sv.spectral_radius
        ti.generalizedAlpha.computeInitialAccelerations = True
        ti.newton.relativeTolerance = sv.relative_tolerance
        ti.newton.absoluteTolerance = sv.absolute_tolerance
        ti.newton.useModifiedNewton = sv.modified_newton
        ti.newton.modifiedNewtonContractivity = sv.contractivity
        ti.newton.maxModifiedNewtonIterations = sv.max_modified_iterations
        ti.adaptiveStep = sv.adaptive_step
        ti.minimumStepSize = sv.min_step
        ti.discontinuous.useRecommendedStepSize = sv.use_recommended_step
        if sv.dense:
            s.linearSolver.solverType = exu.LinearSolverType.EigenDense
        s.solution.file.write = False
        s.solution.sensors.active = False
        s.show.computationTime = False
        s.show.statistics = False
        return s

    # ------------------------------------------------------------------ stepping API
    def reset(self, q0: np.ndarray | None = None, height: float = 0.0) -> None:
        """Put the robot back on the ground at joint angles ``q0`` (rad), at rest, time 0.

        The system is not rebuilt; a new solver starts from the assembled state, so a run after
        a reset repeats a fresh build's run bit for bit. Set-points are set to
        ``q0`` (clipped). Robots with closed kinematic loops accept only zero angles. With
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
        self.set_targets(q)
        # the assembled contact and constraint state, not what a recovery last left in the
        # Initial configuration (that made a reset after a recovery differ from a fresh run)
        rest = (coords, np.zeros_like(coords), self._data_initial, self._ae_initial)
        # a new solver: the old one's step-size history made runs after a reset differ
        self._new_solver()
        self._init_solver(rest, 0.0, True, 1.0)
        self._ticks = 0
        self._steps = 0
        self._counts_base = {}
        self._recoveries = 0
        self._check(where="reset")

    def _new_solver(self) -> None:
        """A fresh Exudyn solver (and Jacobian hook) for a run from time 0.

        ``InitializeSolver`` keeps the previous run's step-size history (current, last and
        recommended step size), so re-initialising the old solver did not repeat a fresh run
        bit for bit; a new solver object does (and costs far less than a rebuild).
        """
        self._solver = exu.MainSolverImplicitSecondOrder()
        self._jacobian_reuse = None
        if self.settings.solver.reuse_jacobian:
            self._jacobian_reuse = _JacobianReuse()
            self._solver.SetUserFunctionComputeNewtonJacobian(self._sys.mbs, self._jacobian_reuse)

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
            coords[self._z_idx] += self._lift(q, shift, poses)
        return coords

    def _lift(self, q, shift, poses) -> float:
        from multibody._build import _contact_points

        cs = replace(self.settings.contact_settings, corners="all")
        lowest = np.inf
        for p in self.morphology.parts:
            for seg, blocks in p.part_type.blocks.items():
                t = shift @ poses[(p.name, seg)]
                for b in blocks:
                    pts = _contact_points(b, cs.sphere_radius, cs.corners)
                    lowest = min(lowest, float((pts @ t[:3, :3].T + t[:3, 3])[:, 2].min()))
        return cs.sphere_radius - lowest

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
        """Servo set-points, rad, shape (n_joints,), clipped to each servo's range."""
        q = np.clip(self._check_q(q_ref, "q_ref"), self._q_lo, self._q_hi)
        mbs = self._sys.mbs
        for sp, v in zip(self._sys.springs, q, strict=True):
            mbs.SetObjectParameter(sp, "offset", float(v))
        self._targets = q

    def advance(self, dt: float) -> None:
        """Advance the simulation by ``dt`` seconds (continuing the same solver).

        If Exudyn fails within the interval (its step size shrinks to the minimum without
        Newton converging, which happens rarely on stick/slip and servo-saturation kinks, from
        the solver's internal history rather than from the physics), or the interval ends
        diverged (NaN, a body faster than the limits: a numerical blow-up, seen once after
        657 s of an online snake run), the interval is solved again from its start state with
        a freshly initialised solver: first with the same settings, then with full Newton at a
        quarter of the step size. Both are the validated model; each retry is counted in
        :meth:`solver_statistics` (``recoveries``).

        Raises
        ------
        SimulationDiverged
            A solver failure or divergence that the retries did not resolve (a body that fell
            through the ground included).
        """
        if not dt > 0.0:
            raise SettingsError(f"advance(dt): dt must be > 0 s, got {dt}")
        ticks = int(round(dt * _TICKS_PER_S))
        t_end = (self._ticks + ticks) / _TICKS_PER_S
        start = self._state()
        ok = self._solve_to(t_end)
        diverged = self._divergence("advance", t_end) if ok else None
        if not ok or diverged is not None:
            t_fail = float(self._solver.it.currentTime)
            reason = self._solver.GetErrorString() if not ok else str(diverged)
            for modified_newton, step_factor in ((True, 1.0), (False, 0.25)):
                self._recoveries += 1
                if self._solve_again(start, t_end, modified_newton, step_factor):
                    diverged = self._divergence("advance", t_end)
                    if diverged is None:
                        break
            else:
                if diverged is not None:
                    raise diverged
                raise SimulationDiverged(
                    f"robot {self.morphology.name!r}: Exudyn solver failed at t = "
                    f"{t_fail:.4f} s ({reason}), also when the interval from "
                    f"t = {self.time:.4f} s was solved again with a fresh solver and with full "
                    "Newton at a quarter of the step; try SolverSettings with a smaller "
                    "step_size or the 'default' contact preset",
                    t_fail,
                    "solver",
                )
        self._ticks += ticks

    def _solve_to(self, t_end: float) -> bool:
        """Continue the solver to ``t_end`` (s); False if Exudyn failed."""
        self._solver.it.endTime = t_end
        if self._jacobian_reuse is not None:
            self._jacobian_reuse.interval_start = True
        ok = self._solver.SolveSteps(self._sys.mbs, self._sim)
        self._steps += max(0, int(self._solver.it.currentStepIndex) - 1)
        return bool(ok)

    def _solve_again(
        self, start: tuple, t_end: float, modified_newton: bool, step_factor: float
    ) -> bool:
        """Solve the current interval again from its ``start`` state with a fresh solver.

        The solver is re-initialised at the interval start with ``modified_newton`` and the
        maximum step scaled by ``step_factor``; after the interval it is re-initialised with
        the run's settings (at most two extra initialisations, only after a failure).
        """
        t0 = self.time
        self._init_solver(start, t0, modified_newton, step_factor)
        ok = self._solve_to(t_end)
        if ok:
            self._init_solver(self._state(), t_end, True, 1.0)
        return ok

    def _state(self) -> tuple:
        """Current (ODE2, ODE2_t, data, AE) coordinates, as Exudyn returns them."""
        sd = self._sys.mbs.systemData
        return (
            sd.GetODE2Coordinates(),
            sd.GetODE2Coordinates_t(),
            sd.GetDataCoordinates(),
            sd.GetAECoordinates(),
        )

    def _init_solver(
        self, state: tuple, t0: float, modified_newton: bool, step_factor: float
    ) -> None:
        """Initialise the solver at time ``t0`` (s) from ``state`` (q, v, data, AE)."""
        mbs = self._sys.mbs
        sd = mbs.systemData
        st = self.solver_statistics()
        base = {
            "newton_iterations": st["newton_iterations"],
            "jacobians": st["jacobians"] + st["jacobians_reused"],
            "discontinuous_iterations": st["discontinuous_iterations"],
        }
        q, v, data, ae = state
        sd.SetODE2Coordinates(q, configuration=_CFG.Initial)
        sd.SetODE2Coordinates_t(v, configuration=_CFG.Initial)
        sd.SetDataCoordinates(data, configuration=_CFG.Initial)
        sd.SetAECoordinates(ae, configuration=_CFG.Initial)
        ti = self._sim.timeIntegration
        sv = self.settings.solver
        ti.newton.useModifiedNewton = modified_newton and sv.modified_newton
        ti.startTime = t0
        ti.endTime = t0 + sv.step_size * step_factor
        self._solver.InitializeSolver(mbs, self._sim)
        self._solver.it.endTime = t0
        # Exudyn copies the Newton settings at initialisation (measured: flipping the flag
        # afterwards changes nothing), so the run's setting is restored here already
        ti.newton.useModifiedNewton = sv.modified_newton
        self._counts_base = base
        if self._jacobian_reuse is not None:
            self._jacobian_reuse.step_size = None

    def _check(self, where: str) -> None:
        """Raise :class:`SimulationDiverged` if :meth:`_divergence` finds a problem."""
        err = self._divergence(where)
        if err is not None:
            raise err

    def _divergence(self, where: str, t: float | None = None) -> SimulationDiverged | None:
        """The :class:`SimulationDiverged` for NaN, speeding or falling through the ground.

        Vectorised over the bodies (this runs after every macro step): each body node holds
        3 position and 4 Euler-parameter coordinates; for unit Euler parameters e,
        |omega| = 2 |de/dt|. A body frame more than 1 cm below the ground means a face
        without contact spheres reached it (with ``corners="bottom"``, e.g. a robot that
        rolled over): that is reported instead of sliding on under the floor.
        """
        t = self.time if t is None else t
        sd = self._sys.mbs.systemData
        v_all = np.asarray(sd.GetODE2Coordinates_t())
        q_all = np.asarray(sd.GetODE2Coordinates())
        z = q_all[self._z_idx] + self._z_ref
        finite_q = math.isfinite(q_all.sum())
        # fast path: squared speed and (|omega|/2)^2 of every body in one product, against the
        # squared limits; a NaN or inf fails a comparison and falls through to the detailed check
        if (
            ((v_all * v_all) @ self._sq_select <= self._sq_limits).all()
            and finite_q
            and z.min() >= self._z_floor
        ):
            return None
        if finite_q and z.min() < self._z_floor:
            bi = int(np.argmin(z))
            body = self._sys.body_names[bi]
            return SimulationDiverged(
                f"robot {self.morphology.name!r} fell through the ground in {where} at t = "
                f"{t:.4f} s: body {body!r} is {-z[bi] * 1000:.0f} mm below it; it "
                "touched the ground with a face that has no contact spheres (ContactSettings "
                f"corners={self.settings.contact_settings.corners!r}); use "
                "ContactSettings(corners='all') for motions that roll or tip the modules this far",
                t,
                body,
            )
        v, q = v_all[self._node_idx], q_all[self._node_idx]
        finite = np.all(np.isfinite(q), axis=1) & np.all(np.isfinite(v), axis=1)
        speed = np.where(finite, np.linalg.norm(v[:, :3], axis=1), np.inf)
        spin = np.where(finite, 2.0 * np.linalg.norm(v[:, 3:], axis=1), np.inf)
        bad = (speed > self.settings.max_speed) | (spin > self.settings.max_angular_speed)
        if not np.any(bad):
            return None
        bi = int(np.argmax(bad))
        body = self._sys.body_names[bi]
        if speed[bi] > self.settings.max_speed:
            what = f"has speed {speed[bi]:.3g} m/s (limit {self.settings.max_speed} m/s)"
        else:
            what = f"spins at {spin[bi]:.3g} rad/s (limit {self.settings.max_angular_speed} rad/s)"
        return SimulationDiverged(
            f"robot {self.morphology.name!r} diverged in {where} at t = {t:.4f} s: "
            f"body {body!r} {what}",
            t,
            body,
        )

    # ------------------------------------------------------------------ sensors
    def joint_positions(self) -> np.ndarray:
        """Hinge angles, rad."""
        mbs = self._sys.mbs
        return np.array([mbs.GetObjectOutput(s, _OV.Rotation) for s in self._sys.springs])

    def joint_torques(self) -> np.ndarray:
        """Torques the servos exert on their hinges, N m."""
        mbs = self._sys.mbs
        tq = -np.array([mbs.GetObjectOutput(s, _OV.TorqueLocal) for s in self._sys.springs])
        return tq.reshape(-1)

    def body_pose(self, bi: int) -> tuple[np.ndarray, np.ndarray]:
        """Rotation matrix and position (m) of body ``bi``'s frame."""
        mbs = self._sys.mbs
        nd = self._sys.body_nodes[bi]
        rot = np.asarray(mbs.GetNodeOutput(nd, _OV.RotationMatrix)).reshape(3, 3)
        return rot, np.asarray(mbs.GetNodeOutput(nd, _OV.Position))

    def body_poses(self) -> np.ndarray:
        """4x4 world poses of all bodies, shape (n_bodies, 4, 4) (positions in m)."""
        out = np.tile(np.eye(4), (len(self._sys.body_nodes), 1, 1))
        for bi in range(len(self._sys.body_nodes)):
            out[bi, :3, :3], out[bi, :3, 3] = self.body_pose(bi)
        return out

    def block_geometry(self) -> tuple[tuple[int, np.ndarray, int, tuple[float, ...]], ...]:
        """Drawable blocks: (body index, vertices in the body frame (m), prism sides, RGB)."""
        return tuple((b, v.copy(), n, c) for b, v, n, c in self._sys.body_blocks)

    def marker_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Orientation relative to the start and position (m) of the marker point."""
        rot, pos = self.body_pose(self._sys.marker_body)
        ref = self._sys.body_ref[self._sys.marker_body][:3, :3]
        return rot @ ref.T, pos + rot @ self._sys.marker_local

    def marker_state(self) -> tuple[np.ndarray, float, bool]:
        """Marker position (m), heading (rad) and upright flag in one call.

        The heading is the yaw of the marker part relative to its start orientation (z-y-x
        angles, as :attr:`Sensors.heading`); upright is False when the part's start "up" axis
        points below horizontal.
        """
        rel, pos = self.marker_pose()
        return pos, float(np.arctan2(rel[1, 0], rel[0, 0])), bool(rel[2, 2] > 0.0)

    def heading(self) -> float:
        """Yaw of the marker part relative to its start orientation, rad."""
        return self.marker_state()[1]

    def upright(self) -> bool:
        """False when the marker part is flipped (start "up" axis below horizontal)."""
        return self.marker_state()[2]

    def read_sensors(self) -> Sensors:
        """Snapshot of all measurements (see :class:`Sensors`)."""
        mbs = self._sys.mbs
        q = self.joint_positions()
        qd = np.array([mbs.GetObjectOutput(s, _OV.AngularVelocityLocal) for s in self._sys.springs])
        rel, pos = self.marker_pose()
        yaw, pitch, roll = euler_angles_zyx(rel)
        # the connector reports the force on marker 0 (the ground sphere); negate for the robot
        forces = -np.array([mbs.GetObjectOutput(c, _OV.Force) for c in self._sys.contacts])
        return Sensors(
            time=self.time,
            q=q,
            qd=qd.reshape(-1),
            q_target=self._targets.copy(),
            torque=self.joint_torques(),
            marker_position=pos,
            heading=yaw,
            roll=roll,
            pitch=pitch,
            upright=bool(rel[2, 2] > 0.0),
            contact_forces=forces.reshape(-1, 3),
        )

    def energy(self) -> tuple[float, float]:
        """Kinetic and gravitational potential energy (z = 0 datum) of all bodies, J."""
        mbs = self._sys.mbs
        kin = pot = 0.0
        for bi, obj in enumerate(self._sys.body_objects):
            p = mbs.GetObjectParameter(obj, "mass")
            inertia = np.asarray(mbs.GetObjectParameter(obj, "inertia"))
            com = np.asarray(mbs.GetObjectParameter(obj, "centerOfMass"))
            rot, pos = self.body_pose(bi)
            nd = self._sys.body_nodes[bi]
            v = np.asarray(mbs.GetNodeOutput(nd, _OV.Velocity))
            w_loc = np.asarray(mbs.GetNodeOutput(nd, _OV.AngularVelocityLocal))
            j = np.array(
                [
                    [inertia[0], inertia[5], inertia[4]],
                    [inertia[5], inertia[1], inertia[3]],
                    [inertia[4], inertia[3], inertia[2]],
                ]
            )
            v_com = v + rot @ np.cross(w_loc, com)
            kin += 0.5 * p * v_com @ v_com + 0.5 * w_loc @ (j - p * _skew2(com)) @ w_loc
            pot += p * self.settings.gravity * float((pos + rot @ com)[2])
        return float(kin), float(pot)

    def max_penetration(self) -> float:
        """Largest corner penetration into the ground, m (0 if none touches)."""
        mbs = self._sys.mbs
        gaps = [
            float(np.ravel(mbs.GetObjectOutput(c, _OV.DisplacementLocal))[0])
            for c in self._sys.contacts
        ]
        return float(max(0.0, -min(gaps)))


def _skew2(c: np.ndarray) -> np.ndarray:
    # parallel-axis term: m (|c|^2 I - c c^T); inertia about the reference point -> about the COM
    return -(c @ c * np.eye(3) - np.outer(c, c))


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
