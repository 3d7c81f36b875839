"""Linear process models for Kalman filtering, discretised exactly.

A continuous model ``x' = A (x - c) + G w`` with white noise ``w`` of spectral density ``Qc``
becomes ``x_k+1 - c = F (x_k - c) + v_k`` with ``F = expm(A dt)`` and
``Q = int_0^dt expm(A s) G Qc G' expm(A s)' ds``, both from one matrix exponential (Van Loan).
Filtering runs on the deviation ``x - c`` from the equilibrium ``c`` (the sinusoid's offset).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import expm

from identification.errors import ModelError


def van_loan(
    a: ArrayLike, g: ArrayLike, qc: ArrayLike, dt: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exact discretisation of ``x' = A x + G w``, ``E[w w'] = Qc delta``.

    Parameters
    ----------
    a : array_like, shape (n, n)
        Continuous state matrix (1/s).
    g : array_like, shape (n, m)
        Noise input matrix.
    qc : array_like, shape (m, m)
        Noise spectral density (state units^2 / s per unit of G).
    dt : float
        Time step (s).

    Returns
    -------
    F : ndarray, shape (n, n)
        State transition ``expm(A dt)``.
    Q : ndarray, shape (n, n)
        Discrete process noise covariance.

    References
    ----------
    C. F. Van Loan (1978), "Computing integrals involving the matrix exponential", IEEE Trans.
    Automatic Control 23(3), 395-404.
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    g = np.asarray(g, dtype=float).reshape(a.shape[0], -1)
    qc = np.atleast_2d(np.asarray(qc, dtype=float))
    if dt <= 0 or a.shape[0] != a.shape[1] or qc.shape != (g.shape[1], g.shape[1]):
        raise ModelError(f"bad shapes or dt: A {a.shape}, G {g.shape}, Qc {qc.shape}, dt {dt}")
    n = a.shape[0]
    # M = [[-A, G Qc G'], [0, A']] dt ;  expm(M) = [[., F^-1 Q], [0, F']]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = g @ qc @ g.T
    m[n:, n:] = a.T
    e = expm(m * dt)
    f = e[n:, n:].T
    q = f @ e[:n, n:]
    return f, 0.5 * (q + q.T)


@dataclass(frozen=True, eq=False)
class ProcessModel:
    """A discretised linear process model with a scalar position measurement.

    Attributes
    ----------
    name : str
        ``"sinusoidal"``, ``"sinusoidal_offset"``, ``"constant_velocity"`` or
        ``"constant_acceleration"``.
    dt : float
        Time step (s).
    A : ndarray, shape (n, n)
        Continuous state matrix (1/s).
    G : ndarray, shape (n, m)
        Noise input matrix.
    qc : float
        Process noise spectral density (state units^2 / s^k).
    F : ndarray, shape (n, n)
        Discrete state transition.
    Q : ndarray, shape (n, n)
        Discrete process noise covariance.
    H : ndarray, shape (1, n)
        Measurement matrix (position).
    equilibrium : ndarray, shape (n,)
        ``c``: the state the model relaxes around (offset of a sinusoid; zeros otherwise).
    state_names : tuple of str
        Names and units of the states.
    qc_offset : float
        Spectral density of the offset random walk (deg^2/s), ``sinusoidal_offset`` only.
    """

    name: str
    dt: float
    A: NDArray[np.float64]
    G: NDArray[np.float64]
    qc: float
    F: NDArray[np.float64]
    Q: NDArray[np.float64]
    H: NDArray[np.float64]
    equilibrium: NDArray[np.float64]
    state_names: tuple[str, ...]
    qc_offset: float = 0.0

    @property
    def dim_x(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    def with_noise(self, qc: float) -> ProcessModel:
        """Same model with another process noise density ``qc``."""
        return _build(
            self.name,
            self.A,
            self.G,
            qc,
            self.dt,
            self.equilibrium,
            self.state_names,
            self.qc_offset,
        )

    @property
    def qc_matrix(self) -> NDArray[np.float64]:
        """Spectral density matrix of the noise inputs (columns of ``G``)."""
        return np.diag([self.qc, self.qc_offset][: self.G.shape[1]])


def _build(name, a, g, qc, dt, equilibrium, names, qc_offset=0.0) -> ProcessModel:
    for value in (qc, qc_offset):
        if not value >= 0 or not np.isfinite(value):
            raise ModelError(f"process noise density must be finite and >= 0, got {value}")
    densities = np.diag([qc, qc_offset][: g.shape[1]])
    f, q = van_loan(a, g, densities, dt)
    h = np.zeros((1, a.shape[0]))
    h[0, 0] = 1.0
    return ProcessModel(
        name,
        float(dt),
        a,
        g,
        float(qc),
        f,
        q,
        h,
        np.asarray(equilibrium),
        names,
        float(qc_offset),
    )


def sinusoidal_model(omega: float, qc: float, dt: float, offset: float = 0.0) -> ProcessModel:
    """The thesis's sinusoidal model (section 5.1.3): a harmonic oscillator at ``omega``.

    ``d/dt [p, v] = [[0, 1], [-omega^2, 0]] [p - offset, v] + [0, 1] w``.

    Parameters
    ----------
    omega : float
        Angular frequency of the controller (rad/s).
    qc : float
        Spectral density of the velocity noise (deg^2/s^3 for angles in deg).
    dt : float
        Time step (s).
    offset : float
        Offset of the sinusoid (deg); the oscillation is about this position.

    Returns
    -------
    ProcessModel
        States (position deg, velocity deg/s).
    """
    if omega <= 0:
        raise ModelError(f"omega must be > 0 rad/s, got {omega}")
    a = np.array([[0.0, 1.0], [-(omega**2), 0.0]])
    g = np.array([[0.0], [1.0]])
    names = ("position_deg", "velocity_deg_s")
    return _build("sinusoidal", a, g, qc, dt, np.array([offset, 0.0]), names)


def sinusoidal_offset_model(
    omega: float, qc: float, dt: float, qc_offset: float = 1e-3
) -> ProcessModel:
    """Sinusoidal model whose offset is a third, slowly drifting state.

    ``p' = v``, ``v' = -omega^2 (p - b) + w_v``, ``b' = w_b``: the oscillation centre ``b`` is
    estimated instead of given (the thesis's controller offset, eq. 5.7).

    Parameters
    ----------
    omega : float
        Angular frequency of the controller (rad/s).
    qc : float
        Spectral density of the velocity noise (deg^2/s^3).
    dt : float
        Time step (s).
    qc_offset : float
        Spectral density of the offset random walk (deg^2/s).

    Returns
    -------
    ProcessModel
        States (position deg, velocity deg/s, offset deg).
    """
    if omega <= 0:
        raise ModelError(f"omega must be > 0 rad/s, got {omega}")
    w2 = omega**2
    a = np.array([[0.0, 1.0, 0.0], [-w2, 0.0, w2], [0.0, 0.0, 0.0]])
    g = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    names = ("position_deg", "velocity_deg_s", "offset_deg")
    return _build("sinusoidal_offset", a, g, qc, dt, np.zeros(3), names, qc_offset)


def constant_velocity_model(qc: float, dt: float) -> ProcessModel:
    """Constant velocity driven by white acceleration noise of density ``qc`` (deg^2/s^3).

    Parameters
    ----------
    qc : float
        Spectral density of the acceleration noise.
    dt : float
        Time step (s).

    Returns
    -------
    ProcessModel
        States (position deg, velocity deg/s).
    """
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    g = np.array([[0.0], [1.0]])
    return _build(
        "constant_velocity", a, g, qc, dt, np.zeros(2), ("position_deg", "velocity_deg_s")
    )


def constant_acceleration_model(qc: float, dt: float) -> ProcessModel:
    """Constant acceleration driven by white jerk noise of density ``qc`` (deg^2/s^5).

    Parameters
    ----------
    qc : float
        Spectral density of the jerk noise.
    dt : float
        Time step (s).

    Returns
    -------
    ProcessModel
        States (position deg, velocity deg/s, acceleration deg/s^2).
    """
    a = np.diag([1.0, 1.0], 1)
    g = np.array([[0.0], [0.0], [1.0]])
    names = ("position_deg", "velocity_deg_s", "acceleration_deg_s2")
    return _build("constant_acceleration", a, g, qc, dt, np.zeros(3), names)
