"""Intra-Configuration Force (ICF) experiments (thesis 3.3.1).

Oscillate some modules, hold the others at 0 and measure how much the held modules move (the
thesis's measure) and the torque their servos exert (the force itself, which the simulation
can read and the thesis's robot could not).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from multibody._gaits import SineGait
from multibody._sim import RobotSim
from multibody.errors import SettingsError


@dataclass(frozen=True)
class IcfResult:
    """Statistics of the held modules' measured positions and servo torques.

    Attributes
    ----------
    held : tuple of str
        Names of the modules commanded to 0.
    mean_deg, sd_deg : ndarray
        Mean and standard deviation of each held module's hinge angle, deg.
    torque_mean, torque_sd : ndarray
        Mean and standard deviation of each held servo's torque, N m.
    torque_peak : ndarray
        Median over the oscillation cycles of each cycle's largest |torque| of each held
        servo, N m (the force peaks that the thesis explains by coinciding pushes).
    """

    held: tuple[str, ...]
    mean_deg: np.ndarray
    sd_deg: np.ndarray
    torque_mean: np.ndarray
    torque_sd: np.ndarray
    torque_peak: np.ndarray


def icf_experiment(
    sim: RobotSim,
    amplitude: dict[str, float],
    phase: dict[str, float] | None = None,
    frequency: float = 1.0,
    duration: float = 10.0,
    settle: float = 2.0,
    macro_step: float = 0.01,
) -> IcfResult:
    """Oscillate the modules in ``amplitude`` and hold every other module at 0.

    Parameters
    ----------
    sim : RobotSim
        The robot (it is reset first).
    amplitude : dict
        Module name -> oscillation amplitude, rad.
    phase : dict, optional
        Module name -> phase, rad (0 by default).
    frequency : float
        Oscillation frequency, Hz.
    duration : float
        Simulated time, s.
    settle : float
        Initial time excluded from the statistics (amplitudes ramp in over 1 s), s.
    macro_step : float
        Set-point and sampling interval, s.

    Returns
    -------
    IcfResult
    """
    names = sim.morphology.module_names
    unknown = set(amplitude) | set(phase or {})
    unknown -= set(names)
    if unknown:
        raise SettingsError(f"icf_experiment: unknown modules {sorted(unknown)}; have {names}")
    if not duration > settle:
        raise SettingsError(f"duration ({duration} s) must exceed settle ({settle} s)")
    amp = tuple(float(amplitude.get(n, 0.0)) for n in names)
    ph = tuple(float((phase or {}).get(n, 0.0)) for n in names)
    held = tuple(n for n in names if n not in amplitude)
    idx = [names.index(n) for n in held]
    gait = SineGait(amp, ph, frequency)
    sim.reset()
    samples, torques = [], []
    for k in range(int(round(duration / macro_step))):
        t = k * macro_step
        sim.set_targets(gait.targets(t))
        sim.advance(macro_step)
        if t >= settle:
            samples.append(sim.joint_positions()[idx])
            torques.append(sim.joint_torques()[idx])
    q = np.degrees(np.asarray(samples))
    tq = np.asarray(torques).reshape(len(torques), len(idx))
    per_cycle = max(1, int(round(1.0 / (frequency * macro_step))))
    n_cycles = max(1, len(tq) // per_cycle)
    cycles = np.abs(tq[: n_cycles * per_cycle]).reshape(n_cycles, -1, len(idx))
    return IcfResult(
        held,
        q.mean(axis=0),
        q.std(axis=0),
        tq.mean(axis=0),
        tq.std(axis=0),
        np.median(cycles.max(axis=1), axis=0),
    )
