"""Detecting a diverged simulation: NaN, a body too fast, a body fallen through the ground."""

from __future__ import annotations

import math

import numpy as np

from multibody._settings import SimSettings
from multibody.errors import SimulationDiverged

_FALL_THROUGH_M = 0.01  # a body frame this far below the ground has fallen through it (m)


class DivergenceCheck:
    """Checks the current state of one system against the limits of its settings.

    Each body node holds 3 position and 4 Euler-parameter coordinates; for unit Euler
    parameters e, |omega| = 2 |de/dt|. A body frame (inside its blocks) more than 1 cm below
    the ground means a face without contact spheres reached it (``corners="bottom"`` and a
    robot that rolled over): that is reported instead of sliding on under the floor.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    node_slices : list of int
        First ODE2 index of each body node.
    z_ref : ndarray
        Reference height of each body frame, m.
    body_names : list of str
        Body names, for messages.
    robot : str
        Robot name, for messages.
    settings : SimSettings
        Speed limits and the contact corners.
    """

    def __init__(
        self,
        mbs,
        node_slices: list[int],
        z_ref: np.ndarray,
        body_names: list[str],
        robot: str,
        settings: SimSettings,
    ) -> None:
        self.mbs = mbs
        self.body_names = body_names
        self.robot = robot
        self.settings = settings
        self.z_idx = np.array([i + 2 for i in node_slices])
        self.z_ref = z_ref
        self.node_idx = np.array([np.arange(i, i + 7) for i in node_slices])
        n_ode2 = len(np.asarray(mbs.systemData.GetODE2Coordinates()))
        # columns: |v|^2 of each body, then |de/dt|^2 (= |omega|^2 / 4) of each body
        n_b = len(node_slices)
        self.sq_select = np.zeros((n_ode2, 2 * n_b))
        for bi, i in enumerate(node_slices):
            self.sq_select[i : i + 3, bi] = 1.0
            self.sq_select[i + 3 : i + 7, n_b + bi] = 1.0
        self.sq_limits = np.repeat(
            [settings.max_speed**2, (0.5 * settings.max_angular_speed) ** 2], n_b
        )
        no_ground = settings.contact_settings.corners == "none"
        self.z_floor = -np.inf if no_ground else -_FALL_THROUGH_M

    def __call__(self, where: str, t: float) -> SimulationDiverged | None:
        """The error for the current state (in ``where`` at ``t`` s), None if it is fine.

        Vectorised over the bodies: this runs after every macro step.
        """
        sd = self.mbs.systemData
        v_all = np.asarray(sd.GetODE2Coordinates_t())
        q_all = np.asarray(sd.GetODE2Coordinates())
        z = q_all[self.z_idx] + self.z_ref
        finite_q = math.isfinite(q_all.sum())
        # fast path: squared speed and (|omega|/2)^2 of every body in one product, against the
        # squared limits; a NaN or inf fails a comparison and falls through to the detailed check
        if (
            ((v_all * v_all) @ self.sq_select <= self.sq_limits).all()
            and finite_q
            and z.min() >= self.z_floor
        ):
            return None
        if finite_q and z.min() < self.z_floor:
            bi = int(np.argmin(z))
            body = self.body_names[bi]
            return SimulationDiverged(
                f"robot {self.robot!r} fell through the ground in {where} at t = "
                f"{t:.4f} s: body {body!r} is {-z[bi] * 1000:.0f} mm below it; it "
                "touched the ground with a face that has no contact spheres (ContactSettings "
                f"corners={self.settings.contact_settings.corners!r}); use "
                "ContactSettings(corners='all') for motions that roll or tip the modules this far",
                t,
                body,
            )
        v, q = v_all[self.node_idx], q_all[self.node_idx]
        finite = np.all(np.isfinite(q), axis=1) & np.all(np.isfinite(v), axis=1)
        speed = np.where(finite, np.linalg.norm(v[:, :3], axis=1), np.inf)
        spin = np.where(finite, 2.0 * np.linalg.norm(v[:, 3:], axis=1), np.inf)
        max_speed, max_spin = self.settings.max_speed, self.settings.max_angular_speed
        bad = (speed > max_speed) | (spin > max_spin)
        if not np.any(bad):
            return None
        bi = int(np.argmax(bad))
        body = self.body_names[bi]
        if speed[bi] > max_speed:
            what = f"has speed {speed[bi]:.3g} m/s (limit {max_speed} m/s)"
        else:
            what = f"spins at {spin[bi]:.3g} rad/s (limit {max_spin} rad/s)"
        return SimulationDiverged(
            f"robot {self.robot!r} diverged in {where} at t = {t:.4f} s: body {body!r} {what}",
            t,
            body,
        )
