"""Cart-table ZMP preview control (Katayama et al. 1985; Kajita et al. 2003).

The centre of mass moves at constant height ``z_c`` as a cart on a table: per axis, state
``x = (c, c', c'')``, input the jerk ``u``, sampled at ``dt``::

    x[k+1] = A x[k] + B u[k],     p[k] = C x[k],     C = (1, 0, -z_c / g)

with ``p`` the zero-moment point. The servo is the optimal preview servo of the system
augmented with the ZMP error's integral (Katayama's formulation): the discrete LQR of
``(A~, B~)`` with weight ``Q_e`` on the ZMP error and ``R`` on the jerk (python-control
``dlqr``) gives the integral gain ``G_i`` and the state gain ``G_x``; the preview gains
``G_p(j)``, ``j = 1..N``, follow from the same Riccati solution::

    u[k] = -G_i sum_{i<=k} (p[i] - p_ref[i]) - G_x x[k] - sum_j G_p(j) p_ref[k + j]
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from multibody.errors import SettingsError


@dataclass(frozen=True)
class PreviewSettings:
    """Cart-table preview controller settings.

    Parameters
    ----------
    dt : float
        Sample time, s.
    z_c : float
        Centre-of-mass height, m.
    preview : float
        Preview horizon, s.
    q_e, r : float
        LQR weights on the ZMP error (1/m^2) and the jerk (s^6/m^2).
    gravity : float
        m/s^2.
    """

    dt: float = 0.01
    z_c: float = 0.28
    preview: float = 1.6
    q_e: float = 1.0
    r: float = 1.0e-6
    gravity: float = 9.81

    def __post_init__(self) -> None:
        for name in ("dt", "z_c", "preview", "q_e", "r", "gravity"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise SettingsError(f"PreviewSettings.{name} must be > 0, got {v}")


class ZmpPreview:
    """Gains of the cart-table preview servo (see the module docstring)."""

    def __init__(self, settings: PreviewSettings | None = None) -> None:
        s = self.settings = settings or PreviewSettings()
        dt = s.dt
        self.a = np.array([[1.0, dt, dt * dt / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
        self.b = np.array([[dt**3 / 6], [dt * dt / 2], [dt]])
        self.c = np.array([[1.0, 0.0, -s.z_c / s.gravity]])
        # augmented with the integral of the ZMP error: (e, x) -> (e + C A x + C B u, A x + B u)
        at = np.zeros((4, 4))
        at[0, 0] = 1.0
        at[0, 1:] = self.c @ self.a
        at[1:, 1:] = self.a
        bt = np.vstack([self.c @ self.b, self.b])
        it = np.array([[1.0], [0.0], [0.0], [0.0]])
        qt = np.zeros((4, 4))
        qt[0, 0] = s.q_e
        k, p, _ = control.dlqr(at, bt, qt, np.array([[s.r]]))
        k = np.asarray(k)
        p = np.asarray(p)
        self.g_i = float(k[0, 0])
        self.g_x = k[0, 1:].copy()
        ac = at - bt @ k
        gain = np.linalg.inv(np.array([[s.r]]) + bt.T @ p @ bt)
        n = int(round(s.preview / dt))
        g_p = np.zeros(n)
        g_p[0] = -self.g_i
        x = -ac.T @ p @ it
        for j in range(1, n):
            g_p[j] = float((gain @ bt.T @ x)[0, 0])
            x = ac.T @ x
        self.g_p = g_p

    @property
    def horizon(self) -> int:
        """Preview samples."""
        return self.g_p.size

    def track(
        self, zmp_ref: np.ndarray, x0: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Centre-of-mass states and ZMP along a reference, per axis.

        Parameters
        ----------
        zmp_ref : ndarray, shape (n,) or (n, k)
            ZMP reference per sample (m); the last value is held beyond the end for preview.
        x0 : ndarray, shape (3,) or (3, k), optional
            Initial (c, c', c'') per axis; default at rest above the first reference.

        Returns
        -------
        states : ndarray, shape (n, 3) or (n, 3, k)
            (position m, velocity m/s, acceleration m/s^2) of the centre of mass.
        zmp : ndarray, shape (n,) or (n, k)
            The cart-table ZMP ``C x`` (m).
        """
        ref = np.asarray(zmp_ref, dtype=float)
        squeeze = ref.ndim == 1
        ref = ref.reshape(ref.shape[0], -1)
        n, m = ref.shape
        pad = np.vstack([ref, np.repeat(ref[-1:], self.horizon, axis=0)])
        x = np.zeros((3, m))
        x[0] = ref[0]
        if x0 is not None:
            x = np.asarray(x0, dtype=float).reshape(3, -1) * np.ones((1, m))
        states = np.zeros((n, 3, m))
        zmp = np.zeros((n, m))
        e_sum = np.zeros(m)
        for k in range(n):
            p = (self.c @ x)[0]
            states[k], zmp[k] = x, p
            e_sum += p - ref[k]
            u = -self.g_i * e_sum - self.g_x @ x - self.g_p @ pad[k + 1 : k + 1 + self.horizon]
            x = self.a @ x + self.b * u
        if squeeze:
            return states[:, :, 0], zmp[:, 0]
        return states, zmp
