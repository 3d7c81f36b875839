"""The CPG's limit cycle: closed form, shooting for the orbit, Floquet multipliers, perturbations.

Closed form (paper eqs. 5-6): with a common ``omega`` and loop-consistent biases,
``theta_i(t) -> X_i + R_i cos(omega t + psi_i + phi_0)``, ``psi_i`` the desired phase of
oscillator ``i`` (``psi_j - psi_i = varphi_ij``) and ``phi_0`` set by the initial condition.

The periodic orbit is refined by single shooting on the time-scaled ODE
``dx/ds = T f(x, p)``, ``s`` in [0, 1], with unknowns ``(x_0, T)``: the residual is
``x(1) - x_0 - 2 pi e_phi`` (each phase advances one turn) plus the phase condition
``phi_0(0) = phi_0`` of the guess. CVODES integrates with forward sensitivities, CasADi's
Newton rootfinder solves. The monodromy matrix is ``d x(T) / d x_0``; its eigenvalues are
the Floquet multipliers. One multiplier is 1 in exact arithmetic (the shift along the
orbit); the one whose eigenvector is most aligned with the flow ``f(x_0)`` is reported as
the trivial multiplier, and ``|mu_trivial - 1|`` gauges the accuracy.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..cpg import CpgNetwork
from ..errors import AnalysisError
from ..graph import phase_offsets
from .phase import circular_mean, wrap

__all__ = [
    "ClosedFormComparison",
    "PerturbationResponse",
    "PeriodicOrbit",
    "closed_form_theta",
    "compare_closed_form",
    "desired_phases",
    "periodic_orbit",
    "perturbation_response",
]


def _common_omega(net: CpgNetwork, p: np.ndarray) -> float:
    om = np.asarray(p)[: net.n]
    if np.ptp(om) > 1e-12:
        raise AnalysisError(
            f"the closed-form limit cycle needs one common omega; got {om.tolist()} rad/s"
        )
    return float(om[0])


def desired_phases(net: CpgNetwork, p: np.ndarray) -> np.ndarray:
    """Desired phase ``psi_i`` of each oscillator relative to the first of its component (rad).

    Raises :class:`~oscillators.errors.LoopConsistencyError` if the biases in ``p`` are not
    loop consistent (then no locked pattern exists).
    """
    graph = net.graph.with_biases(list(net.desired_phase_differences(p)))
    return np.asarray(phase_offsets(graph))


def closed_form_theta(
    t: np.ndarray,
    omega: float,
    amplitude: np.ndarray,
    offset: np.ndarray,
    phases: np.ndarray,
    phi0: float,
) -> np.ndarray:
    """``X_i + R_i cos(omega t + psi_i + phi_0)`` (rad), shape ``(len(t), N)``."""
    t = np.asarray(t, dtype=float)[:, None]
    return offset + amplitude * np.cos(omega * t + phases + phi0)


@dataclass(frozen=True)
class ClosedFormComparison:
    """A simulated run against the closed-form limit cycle over a window.

    Attributes
    ----------
    max_error, rms_error
        Over the window, of ``theta`` (rad).
    phi0
        Fitted common phase (rad).
    amplitude_error, offset_error, phase_error
        Per oscillator: ``r - R``, ``x - X``, ``wrap(phi - omega t - psi - phi0)`` at the end (rad).
    """

    max_error: float
    rms_error: float
    phi0: float
    amplitude_error: np.ndarray
    offset_error: np.ndarray
    phase_error: np.ndarray
    t: np.ndarray
    theta: np.ndarray
    theta_closed_form: np.ndarray

    def plot(self, ax=None):
        """Simulated (solid) against closed-form (dashed) outputs."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(8, 3))
        for k in range(self.theta.shape[1]):
            (ln,) = ax.plot(self.t, self.theta[:, k], lw=1)
            ax.plot(self.t, self.theta_closed_form[:, k], "--", color=ln.get_color(), lw=1)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("theta (rad)")
        ax.set_title(f"closed form vs simulation: max error {self.max_error:.2e} rad")
        return ax.figure


def compare_closed_form(
    net: CpgNetwork, p: np.ndarray, t: np.ndarray, states: np.ndarray, window: float = 4.0
) -> ClosedFormComparison:
    """Compare a run's last ``window`` seconds with the closed-form limit cycle."""
    omega = _common_omega(net, p)
    psi = desired_phases(net, p)
    s = net.split_state(np.asarray(states))
    t = np.asarray(t)
    sel = t >= t[-1] - window
    amp, off = np.asarray(p)[net.n : 2 * net.n], np.asarray(p)[2 * net.n : 3 * net.n]
    phi0 = float(circular_mean(s["phi"][-1] - omega * t[-1] - psi))
    theta = s["x"][sel] + s["r"][sel] * np.cos(s["phi"][sel])
    cf = closed_form_theta(t[sel], omega, amp, off, psi, phi0)
    err = theta - cf
    return ClosedFormComparison(
        float(np.max(np.abs(err))),
        float(np.sqrt(np.mean(err**2))),
        phi0,
        s["r"][-1] - amp,
        s["x"][-1] - off,
        wrap(s["phi"][-1] - omega * t[-1] - psi - phi0),
        t[sel],
        theta,
        cf,
    )


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit of the CPG and its stability.

    Attributes
    ----------
    x0
        A point on the orbit (state layout of :class:`CpgNetwork`).
    period
        Period (s).
    monodromy
        ``d x(T) / d x_0``, shape ``(5 N, 5 N)``.
    multipliers
        Floquet multipliers, sorted by decreasing modulus.
    trivial_index
        Index in ``multipliers`` of the trivial multiplier (flow direction).
    trivial_error
        ``|mu_trivial - 1|``: the accuracy gauge.
    residual
        Norm of the shooting residual at the solution.
    """

    x0: np.ndarray
    period: float
    monodromy: np.ndarray
    multipliers: np.ndarray
    trivial_index: int
    trivial_error: float
    residual: float

    @property
    def stable(self) -> bool:
        """All non-trivial multipliers strictly inside the unit circle."""
        others = np.delete(self.multipliers, self.trivial_index)
        return bool(np.all(np.abs(others) < 1.0))

    def plot(self, ax=None):
        """Multipliers in the complex plane with the unit circle."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(4, 4))
        a = np.linspace(0, 2 * np.pi, 200)
        ax.plot(np.cos(a), np.sin(a), "k-", lw=0.6)
        mu = self.multipliers
        ax.plot(mu.real, mu.imag, "o", label="Floquet multipliers")
        ax.plot(
            mu[self.trivial_index].real,
            mu[self.trivial_index].imag,
            "r*",
            ms=12,
            label=f"trivial (|mu-1| = {self.trivial_error:.1e})",
        )
        ax.set_aspect("equal")
        ax.set_xlabel("Re")
        ax.set_ylabel("Im")
        ax.legend(fontsize="small")
        ax.set_title(f"period {self.period:.6g} s")
        return ax.figure


def periodic_orbit(
    net: CpgNetwork,
    p: np.ndarray,
    x_guess: np.ndarray | None = None,
    period_guess: float | None = None,
    tol: float = 1e-12,
) -> PeriodicOrbit:
    """Refine a periodic orbit by shooting and compute its Floquet multipliers.

    Parameters
    ----------
    net, p
        Network and parameter vector.
    x_guess
        A state near the orbit; default: 30 s of simulation from a fixed start.
    period_guess
        Default ``2 pi / omega`` (mean omega).
    tol
        Integrator tolerance (relative and absolute).
    """
    p = net.check_parameters(p)
    n, nx = net.n, 5 * net.n
    if x_guess is None:
        sim = net.simulator(method="rk4")
        x0 = net.initial_state(phi=np.zeros(n), r=p[n : 2 * n], x=p[2 * n : 3 * n])
        x_guess = sim.run(x0, p, 3000).x_end
    x_guess = net.check_state(x_guess, "x_guess")
    if period_guess is None:
        period_guess = 2 * np.pi / float(np.mean(p[:n]))
    x = ca.MX.sym("x", nx)
    tt = ca.MX.sym("T")
    dae = {"x": x, "p": tt, "ode": tt * net.ode(x, ca.DM(p))}
    # ad_weight 0: forward sensitivities (the adjoint problem of the stiff r/x states fails)
    opts = {"abstol": tol, "reltol": tol, "max_num_steps": 10**6, "ad_weight": 0}
    flow = ca.integrator("cpg_shoot", "cvodes", dae, 0.0, 1.0, opts)
    z = ca.MX.sym("z", nx + 1)
    x1 = flow(x0=z[:nx], p=z[nx])["xf"]
    shift = np.zeros(nx)
    shift[0::5] = 2 * np.pi
    anchor = float(x_guess[0])
    res = ca.vertcat(x1 - z[:nx] - shift, z[0] - anchor)
    rf = ca.rootfinder(
        "cpg_orbit",
        "newton",
        ca.Function("g", [z], [res]),
        {"abstol": 1e-11, "max_iter": 50, "error_on_fail": False},
    )
    sol = np.asarray(rf(np.concatenate([x_guess, [period_guess]]))).ravel()
    xs, period = sol[:nx], float(sol[nx])
    residual = float(np.linalg.norm(np.asarray(ca.Function("g", [z], [res])(sol)).ravel()))
    if not np.isfinite(period) or period <= 0 or residual > 1e-6:
        raise AnalysisError(
            f"shooting did not converge (period {period}, residual {residual:.2e}); is the "
            "network phase-locked (common omega, consistent biases)? try a better x_guess"
        )
    xm = ca.MX.sym("x0", nx)
    jac = ca.Function("mono", [xm, tt], [ca.jacobian(flow(x0=xm, p=tt)["xf"], xm)])
    mono = np.asarray(jac(xs, period))
    mu, vec = np.linalg.eig(mono)
    order = np.argsort(-np.abs(mu))
    mu, vec = mu[order], vec[:, order]
    flow_dir = np.asarray(net.ode(xs, p)).ravel()
    flow_dir /= np.linalg.norm(flow_dir)
    align = np.abs(vec.conj().T @ flow_dir) / np.linalg.norm(vec, axis=0)
    k = int(np.argmax(align))
    return PeriodicOrbit(xs, period, mono, mu, k, float(abs(mu[k] - 1.0)), residual)


@dataclass(frozen=True)
class PerturbationResponse:
    """Return to the limit cycle after a perturbation of the state.

    Attributes
    ----------
    t
        Times (s) after the perturbation.
    distance
        ``max_i`` of ``|wrap(phase-lag error)|``, ``|r - R|``, ``|x - X|`` (rad) over time.
    recovery_time
        First time (s) after which ``distance < tol`` holds to the end (inf if never).
    decay_rate
        Fitted exponential rate (1/s) of the distance's tail (NaN if too short).
    tol
        Recovery tolerance (rad).
    """

    t: np.ndarray
    distance: np.ndarray
    recovery_time: float
    decay_rate: float
    tol: float

    def plot(self, ax=None):
        """Distance to the limit cycle, log scale."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 3))
        ax.semilogy(self.t, np.maximum(self.distance, 1e-16))
        ax.axhline(self.tol, color="k", ls="--", lw=0.8)
        ax.set_xlabel("time after perturbation (s)")
        ax.set_ylabel("distance to limit cycle (rad)")
        return ax.figure


def perturbation_response(
    net: CpgNetwork,
    p: np.ndarray,
    x_cycle: np.ndarray,
    delta: np.ndarray,
    duration: float = 10.0,
    dt: float = 0.01,
    tol: float = 1e-3,
) -> PerturbationResponse:
    """Simulate from ``x_cycle + delta`` and measure the return to the locked pattern.

    Parameters
    ----------
    net, p
        Network and parameters.
    x_cycle
        A state on (or near) the limit cycle.
    delta
        Perturbation added to the state (same layout).
    duration
        Simulated time after the perturbation (s).
    dt
        Step (s), RK4.
    tol
        Recovery tolerance (rad).
    """
    x_cycle = net.check_state(x_cycle, "x_cycle")
    x0 = net.check_state(x_cycle + np.asarray(delta, dtype=float), "x_cycle + delta")
    sim = net.simulator(dt=dt, method="rk4")
    tr = sim.run(x0, p, int(round(duration / dt)), states=True)
    s = net.split_state(tr.y)
    n = net.n
    psi = desired_phases(net, p)
    lag_err = wrap((s["phi"] - psi) - (s["phi"][:, :1] - psi[0]))
    dist = np.max(
        np.concatenate(
            [np.abs(lag_err), np.abs(s["r"] - p[n : 2 * n]), np.abs(s["x"] - p[2 * n : 3 * n])],
            axis=1,
        ),
        axis=1,
    )
    bad = np.flatnonzero(dist >= tol)
    rec = float(tr.t[bad[-1] + 1]) if bad.size and bad[-1] + 1 < len(tr.t) else 0.0
    if bad.size and bad[-1] + 1 >= len(tr.t):
        rec = float("inf")
    tail = (dist > 1e-12) & (dist < tol) & (tr.t >= rec)
    rate = float("nan")
    if np.count_nonzero(tail) > 10:
        rate = float(-np.polyfit(tr.t[tail], np.log(dist[tail]), 1)[0])
    return PerturbationResponse(tr.t, dist, rec, rate, tol)
