from __future__ import annotations

import numpy as np
import pytest

from multibody import SimSettings, build_robot, load_morphology


def run_sine(name, amp, phase, T, settings=None, freq=1.0, ramp=1.0, offset=None):
    """Drive every joint with amp sin(2 pi f t + phase); return (sim, start, end marker)."""
    sim = build_robot(load_morphology(name), settings or SimSettings())
    n = sim.n_joints
    amp = np.broadcast_to(np.asarray(amp, float), (n,))
    phase = np.broadcast_to(np.asarray(phase, float), (n,))
    off = np.zeros(n) if offset is None else np.asarray(offset, float)
    p0 = sim.read_sensors().marker_position
    for k in range(int(round(T / 0.01))):
        t = k * 0.01
        sim.set_targets(off + min(1.0, t / ramp) * amp * np.sin(2 * np.pi * freq * t + phase))
        sim.advance(0.01)
    return sim, p0, sim.read_sensors().marker_position


@pytest.fixture
def sine():
    return run_sine


def sim_state(sim) -> np.ndarray:
    """Every ODE2 coordinate and velocity of a RobotSim, one array (bit-for-bit comparisons)."""
    sd = sim._sys.mbs.systemData
    return np.concatenate([sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t()])


@pytest.fixture
def state():
    return sim_state
