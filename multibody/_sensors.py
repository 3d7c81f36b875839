"""Sensor readings of a simulated robot and the potentiometer model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from multibody.errors import SettingsError


@dataclass(frozen=True)
class PotentiometerModel:
    """Linear potentiometer with position-dependent Gaussian noise (caller supplies the values).

    ``reading = offset + gain * q + N(0, sigma(q))`` with
    ``sigma(q) = sigma0 + sigma_slope * |q|``, and ``sigma_edge`` instead where
    ``|q| > edge_start`` (the thesis saw very high variance near the end of the range).

    Parameters
    ----------
    gain : float
        Reading per radian, units/rad.
    offset : float
        Reading at q = 0, units.
    sigma0 : float
        Noise standard deviation at q = 0, units.
    sigma_slope : float
        Increase of the standard deviation per radian of |q|, units/rad.
    sigma_edge : float
        Standard deviation beyond ``edge_start``, units.
    edge_start : float
        |q| beyond which ``sigma_edge`` applies, rad.
    """

    gain: float = 1.0
    offset: float = 0.0
    sigma0: float = 0.0
    sigma_slope: float = 0.0
    sigma_edge: float = 0.0
    edge_start: float = np.inf

    def sigma(self, q: np.ndarray) -> np.ndarray:
        """Noise standard deviation at positions ``q`` (rad), units."""
        aq = np.abs(np.asarray(q, dtype=float))
        base = self.sigma0 + self.sigma_slope * aq
        return np.where(aq > self.edge_start, np.maximum(self.sigma_edge, base), base)

    def read(self, q: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Noisy readings for true positions ``q`` (rad)."""
        if not isinstance(rng, np.random.Generator):
            raise SettingsError(f"rng must be a numpy Generator, got {type(rng).__name__}")
        q = np.asarray(q, dtype=float)
        return self.offset + self.gain * q + rng.normal(0.0, 1.0, q.shape) * self.sigma(q)


@dataclass(frozen=True)
class Sensors:
    """One snapshot of the simulated robot's measurements.

    Parameters
    ----------
    time : float
        Simulated time, s.
    q, qd : ndarray, shape (n_joints,)
        True hinge positions, rad, and velocities, rad/s.
    q_target : ndarray, shape (n_joints,)
        Servo set-points after clipping, rad.
    torque : ndarray, shape (n_joints,)
        Servo torques acting on segment b about the hinge axis, N m.
    marker_position : ndarray, shape (3,)
        Position of the marker point (centre of the marker part's segment a), m.
    heading : float
        Yaw of the marker part relative to its start orientation, rad.
    roll, pitch : float
        Roll and pitch of the marker part relative to its start orientation, rad.
    upright : bool
        False when the marker part is flipped (its start "up" axis points below horizontal).
    contact_forces : ndarray, shape (n_contacts, 3)
        Ground reaction force on each corner sphere, N.
    """

    time: float
    q: np.ndarray
    qd: np.ndarray
    q_target: np.ndarray
    torque: np.ndarray
    marker_position: np.ndarray
    heading: float
    roll: float
    pitch: float
    upright: bool
    contact_forces: np.ndarray

    def potentiometer(self, model: PotentiometerModel, rng: np.random.Generator) -> np.ndarray:
        """Hinge positions as potentiometer readings (model parameters from the caller).

        Parameters
        ----------
        model : PotentiometerModel
            Gain, offset and noise parameters.
        rng : numpy.random.Generator
            Random source (seeded by the caller).

        Returns
        -------
        ndarray, shape (n_joints,)
        """
        return model.read(self.q, rng)
