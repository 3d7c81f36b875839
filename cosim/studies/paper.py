"""Experiments of the paper's section 5.1 (sparse and delayed communication, Figs. 8-9).

* :func:`convergence_trial` -- cycles until every coupled pair is within 0.1 rad of its
  desired phase lag, for a communication step of ``k`` integration steps (Fig. 8).
* :func:`delay_trial` -- mean and max phase-lag error at the end of a run (50 s in the paper)
  for a link delay, at a 50 ms communication step (Fig. 9).

Both run the 5-oscillator chain (omega = pi/2 rad/s, w = 5, Euler 10 ms, travelling wave
``varphi = 2 pi / 5``) as a distributed CPG: one compiled oscillator per module, coupled only
through :class:`~cosim.links.Link` objects. Either the chain runs alone (phases straight from
the oscillators' states) or the YaMoR snake body (Exudyn) is in the loop: the modules'
set-points drive its servos and the phases are taken from the *measured* joint angles (their
peaks). The servos under ground contact add a joint-dependent lag of their own, which also
drifts slowly (by ~0.1 rad over a minute) as the snake's contact configuration changes, so
the body has no fixed desired lags:

* Fig. 8 with the body: the measured lags have converged once the oscillators have converged
  and the joint lags stay within ``tol`` of the lags the body settles to (their circular
  mean over the last ``settle_cycles`` cycles of the trial).
* Fig. 9 with the body: the error is against the same body, from the same start, over the
  same time, with a message every step and no delay (:func:`body_reference_lags`).

A convergence trial stops early once the lags have stayed within tolerance for
``settle_cycles`` cycles (the run is advanced in chunks of the same master, so stopping
early changes nothing before the stop).

References
----------
The CPG + Powell paper in ``seeds/001_*.txt``, section 5.1.1, Figs. 8 and 9.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oscillators import CpgNetwork, chain
from oscillators.analysis import (
    PhaseData,
    cycles_to_converge,
    phases_from_states,
    wrap,
)
from oscillators.errors import AnalysisError

from ..adapters import RobotPlant, distributed_cpg
from ..errors import CosimError
from ..links import LinkSettings
from ..master import Master
from ..metrics import PhaseLagError, joint_phases

__all__ = [
    "ChainSetup",
    "body_reference_lags",
    "convergence_trial",
    "delay_trial",
    "joint_phases",
]

STARTS = ("random", "locked")


@dataclass(frozen=True)
class ChainSetup:
    """The paper's test chain.

    Parameters
    ----------
    n
        Number of oscillators (modules).
    omega
        Angular frequency (rad/s).
    weight
        Coupling weight w_ij (1/s).
    amplitude
        Amplitude R_i (rad).
    lag
        Desired phase lag phi_{k+1} - phi_k (rad).
    dt
        Integration step of every module (s).
    morphology
        Body for the body-in-the-loop runs (a built-in name or a file).
    """

    n: int = 5
    omega: float = np.pi / 2
    weight: float = 5.0
    amplitude: float = 0.5
    lag: float = 2 * np.pi / 5
    dt: float = 0.01
    morphology: str = "yamor_snake"

    @property
    def frequency(self) -> float:
        """Oscillation frequency (Hz)."""
        return self.omega / (2 * np.pi)

    @property
    def period(self) -> float:
        """Oscillation period (s)."""
        return 1.0 / self.frequency

    def network(self) -> tuple[CpgNetwork, np.ndarray]:
        """Network and parameter vector."""
        net = CpgNetwork(chain(self.n, self.weight, self.lag))
        return net, net.parameters(omega=self.omega, amplitude=self.amplitude)

    def initial_state(self, start: str, seed: int) -> np.ndarray:
        """Initial state of the whole network; amplitudes start at R (rad).

        ``"random"``: phases uniform in [0, 2 pi) from ``seed`` (the paper's random starts);
        ``"locked"``: already on the desired lags.
        """
        if start not in STARTS:
            raise CosimError(f"start must be one of {STARTS}, got {start!r}")
        net, _ = self.network()
        if start == "locked":
            phi = self.lag * np.arange(self.n)
        else:
            phi = np.random.default_rng(seed).uniform(0, 2 * np.pi, self.n)
        return net.initial_state(phi=phi, r=self.amplitude)

    @property
    def pairs(self) -> list[tuple[int, int]]:
        """Coupled pairs ``(k, k + 1)``."""
        return [(k, k + 1) for k in range(self.n - 1)]


class _Trial:
    """One distributed-CPG run (optionally with the body), advanced in chunks."""

    def __init__(
        self,
        setup: ChainSetup,
        x0,
        link: LinkSettings,
        body: bool,
        seed: int,
        desired: np.ndarray | None = None,
    ):
        net, p = setup.network()
        d = distributed_cpg(net, p, x0, link=link, step=setup.dt)
        self.names = d.names
        self.body = body
        m = Master(tick="1ms", seed=seed)  # events only at steps: a fine tick is free
        d.add_to(m)
        m.record(*[f"{n}.pr" for n in d.names])
        if body:
            m.add(RobotPlant("plant", setup.morphology, step=setup.dt))
            d.drive(m, "plant.q_ref")
            m.record("plant.q")
        # the lag error of the last 2 s: of the joints' peaks with the body, else the states
        desired = np.full(setup.n - 1, setup.lag) if desired is None else desired
        src = ["plant.q"] if body else [f"{n}.pr" for n in d.names]
        lag = PhaseLagError(src, setup.pairs, desired, 2.0, "events" if body else "states")
        m.add_metric("lag", lag)
        self.master = m

    def advance(self, duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Run ``duration`` s more; return all of ``t`` (s), ``phi`` (rad), ``q`` (rad)."""
        res = self.master.run(duration)
        t = res[f"{self.names[0]}.pr"][0]
        phi = np.column_stack([res[f"{n}.pr"][1][:, 0] for n in self.names])
        q = res["plant.q"][1] if self.body else None
        return t, phi, q

    def close(self) -> None:
        self.master.close()


def _lags(ph: PhaseData, pairs) -> np.ndarray:
    return np.array([wrap(ph.phase[:, j] - ph.phase[:, i]) for i, j in pairs]).T


def convergence_trial(
    setup: ChainSetup,
    comm_steps: int,
    policy: str,
    seed: int,
    max_duration: float = 120.0,
    body: bool = False,
    tol: float = 0.1,
    settle_cycles: float = 2.0,
) -> float:
    """Cycles to converge from a random start (``inf`` if not within ``max_duration``).

    Parameters
    ----------
    setup
        The chain.
    comm_steps
        Communication step in integration steps (a message every ``comm_steps * dt`` s).
    policy
        Between-message policy of every link.
    seed
        Random start (phases) and master seed.
    max_duration
        Longest simulated time (s).
    body
        Put the snake body in the loop: count until the oscillators have converged *and* the
        measured joint lags stay within ``tol`` of the lags the body settles to.
    tol
        Tolerance on every pair's lag error (rad), 0.1 in the paper.
    settle_cycles
        The lags must stay within ``tol`` this many cycles before the trial stops early.

    Returns
    -------
    float
        Cycles (periods of ``setup``) from t = 0 until the lags stay within ``tol`` (with the
        body: until both the oscillators' and the joints' lags do).
    """
    link = LinkSettings(period=comm_steps * setup.dt, policy=policy)
    desired = [setup.lag] * (setup.n - 1)
    trial = _Trial(setup, setup.initial_state("random", seed), link, body, seed)
    chunk = settle_cycles * setup.period
    done = 0.0
    try:
        while done < max_duration - 1e-9:
            step = min(chunk, max_duration - done)
            t, phi, q = trial.advance(step)
            done += step
            osc = _settled(phases_from_states(t, phi), setup, desired, tol, chunk)
            if osc is None:
                continue
            if not body:
                return osc
            try:
                ph = joint_phases(t, q)
            except AnalysisError:  # fewer than two joint peaks yet
                continue
            if ph.t.size < 2 or ph.t[-1] - ph.t[0] < chunk:
                continue
            final = _tail_lags(setup, ph, chunk)
            found = _settled(ph, setup, final, tol, chunk)
            if found is not None:  # both have converged: the later of the two
                return max(osc, found)
    finally:
        trial.close()
    return float("inf")


def _settled(ph: PhaseData, setup: ChainSetup, desired, tol: float, hold: float) -> float | None:
    """Cycles from t = 0 to convergence if the lags then stayed within ``tol`` for ``hold`` s."""
    conv = cycles_to_converge(ph, setup.pairs, desired, setup.frequency, tol)
    if conv.converged and ph.t[-1] - (ph.t[0] + conv.time) >= hold - 1e-9:
        return float((ph.t[0] + conv.time) * setup.frequency)
    return None


def body_reference_lags(
    setup: ChainSetup, duration: float, start: str = "random", seed: int = 0
) -> np.ndarray:
    """Joint lags (rad) of the body at the end of a run with a message every step, no delay.

    The reference for :func:`delay_trial` with the body: the same start and duration, so the
    snake's slow drift of its lags is the same in both; circular mean over the last 2 s.
    """
    x0 = setup.initial_state(start, seed)
    lag = _final_lag(setup, x0, LinkSettings(period=setup.dt), duration, True, seed, None)
    return np.asarray(lag["per_pair_lag_rad"])


def _final_lag(setup, x0, link, duration, body, seed, desired) -> dict:
    """The ``lag`` metric (:class:`cosim.metrics.PhaseLagError`) at the end of one run."""
    trial = _Trial(setup, x0, link, body, seed, desired)
    try:
        trial.master.run(duration)
        return trial.master.metric("lag").value()
    finally:
        trial.close()


def _tail_lags(setup: ChainSetup, ph: PhaseData, window: float) -> np.ndarray:
    lags = _lags(ph, setup.pairs)
    tail = ph.t >= ph.t[-1] - window
    return np.angle(np.exp(1j * lags[tail]).mean(axis=0))


def delay_trial(
    setup: ChainSetup,
    delay: float,
    policy: str = "hold",
    comm_period: float = 0.05,
    seed: int = 0,
    duration: float = 50.0,
    body: bool = False,
    body_lags: np.ndarray | None = None,
    start: str = "random",
) -> tuple[float, float]:
    """Mean and max over the pairs of the |phase-lag error| (rad) at the end of a run.

    Parameters
    ----------
    setup
        The chain.
    delay
        Fixed delay of every link (s).
    policy
        Between-message policy of every link.
    comm_period
        Communication period of every link (s), 50 ms in the paper.
    seed
        Random start (phases) and master seed.
    duration
        Simulated time (s), 50 s in the paper.
    body
        Put the snake body in the loop (phases from the measured joint angles).
    body_lags
        With ``body=True``: :func:`body_reference_lags` for the same ``duration``,
        ``start`` and ``seed`` (rad, per pair).
    start
        ``"random"`` (the paper) or ``"locked"`` (shorter runs suffice).

    Returns
    -------
    tuple of float
        Mean and max over the pairs of |circular mean lag error| over the last 2 s (rad).
    """
    if body and body_lags is None:
        raise CosimError("delay_trial(body=True) needs body_lags (see body_reference_lags)")
    link = LinkSettings(period=comm_period, delay=delay, policy=policy)
    desired = np.asarray(body_lags) if body else None
    lag = _final_lag(setup, setup.initial_state(start, seed), link, duration, body, seed, desired)
    err = np.asarray(lag["per_pair_mean_error_rad"])
    return float(err.mean()), float(err.max())
