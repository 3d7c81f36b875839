"""HOAP-3 walking with the feature-based waveform (thesis ch. 4): fitting, running, evolving.

* :func:`fit_reference` fits the waveform to each of the 10 joint trajectories of the
  model-based reference walk (``multibody.plan_walk``) by least squares
  (``oscillators.controllers.fit_waveform``) over whole periods of steady walking, and
  assembles the right leg's fits into the 55-parameter reduced walking vector (the left leg
  by the symmetry map, the ankle roll on the hip roll's shape).
* :func:`waveform_trajectory` turns a 55-vector into set-points with the thesis's crescendo:
  from the standing pose the set-points grow linearly into the waveform over ``ramp`` s.
* :func:`evaluate_genome` walks HOAP-3 with a 55-vector and scores the horizontal distance
  after the crescendo (0 after a fall); the model-free evolution runs the same walk as
  :class:`cosim.learning.hoap3_task.Hoap3Task` on the evaluation engine (forward distance,
  falls as ``"fell"`` records) over the genes of :func:`gene_space`.

Joint conventions are the model's (``multibody/humanoids/hoap3.toml``): pitch joints of the
left leg equal the right leg's half a period later (sign +1), roll joints are mirrored
(sign -1).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from multibody import (
    HumanoidSim,
    ReferenceGait,
    WalkResult,
    build_humanoid,
    load_humanoid,
    run_trajectory,
)
from oscillators.controllers import (
    LEG_JOINTS,
    Features,
    WalkingController,
    WaveformFit,
    feature_waveform,
    fit_waveform,
    walking_joint_names,
)

__all__ = [
    "HOAP3_SIGNS",
    "FittedGait",
    "evaluate_genome",
    "fit_reference",
    "gene_space",
    "waveform_trajectory",
]

#: Left = sign x right (half a period later) per leg joint: hip roll, hip pitch, knee, ankle
#: pitch, ankle roll (the model's axes: rolls mirror, pitches repeat).
HOAP3_SIGNS = (-1.0, 1.0, 1.0, 1.0, -1.0)
#: Evaluation of the evolution (s): the crescendo, then the scored window.
RAMP_S = 4.0


@lru_cache(maxsize=4)
def walking_controller(features: Features = Features()) -> WalkingController:  # noqa: B008
    """The 55-parameter walking map for HOAP-3's signs (cached; no compilation needed)."""
    return WalkingController("reduced", features, signs=HOAP3_SIGNS)


@dataclass
class FittedGait:
    """Waveform fits of a reference walk.

    Attributes
    ----------
    fits : dict
        Joint name -> :class:`WaveformFit` of that joint alone (13 parameters, period held).
    vector : ndarray
        The 55-parameter reduced walking vector from the right leg's fits.
    rms_direct, rms_reduced : dict
        Joint name -> RMS (rad) of the joint's own fit, and of the 55-parameter waveform.
    window : tuple
        Fitting window (s) of the reference's time axis.
    """

    fits: dict
    vector: np.ndarray
    rms_direct: dict
    rms_reduced: dict
    window: tuple[float, float]
    period: float
    features: Features = field(default_factory=Features)

    def joint_waveforms(self, t: np.ndarray) -> np.ndarray:
        """The 55-parameter waveform of every joint at times ``t`` (s), shape (n, 10)."""
        return waveforms(self.vector, t, self.features)


def waveforms(p55: np.ndarray, t: np.ndarray, features: Features | None = None) -> np.ndarray:
    """Set-points (rad) of the 10 joints at times ``t`` (s) from a reduced 55-vector."""
    walk = walking_controller(features or Features())
    full = walk.joint_parameters(np.asarray(p55, dtype=float))  # (10, 13), D in s
    t = np.asarray(t, dtype=float)
    return np.column_stack([feature_waveform(t, full[j]) for j in range(full.shape[0])])


def fit_reference(gait: ReferenceGait, features: Features | None = None, n_periods: int = 2,
                  n_starts: int = 16, seed: int = 0) -> FittedGait:  # fmt: skip
    """Fit the waveform to each reference joint trajectory (see the module docstring)."""
    features = features or Features()
    t0, t1 = gait.steady_window(n_periods)
    sel = (gait.t >= t0) & (gait.t < t1)
    t = gait.t[sel]
    period = gait.plan.period
    names = walking_joint_names()
    fits: dict[str, WaveformFit] = {}
    for name in names:
        # the ankle roll reuses the hip roll's offset; the two mirror each other, so the one
        # offset that serves both is 0 (else a fit that moves its mean into the offset, e.g.
        # with square lobes, leaves the ankle roll off by twice that offset)
        fixed = {"B": 0.0} if name.endswith("hip_roll") else None
        fits[name] = fit_waveform(t, gait.joint(name)[sel], features, period=period,
                                  fixed=fixed, n_starts=n_starts, seed=seed)  # fmt: skip
    walk = walking_controller(features)
    values = {"T": period}
    for j in LEG_JOINTS[:4]:
        for k, v in fits[f"r_{j}"].params.items():
            values[f"{k}[r_{j}]"] = 1.0 if k == "D" else v
    a_up, a_dn = _ankle_amplitudes(fits, t, gait.joint("r_ankle_roll")[sel])
    values["A_up[r_ankle_roll]"], values["A_down[r_ankle_roll]"] = a_up, a_dn
    vector = walk.layout.to_vector(values)
    w = waveforms(vector, t, features)
    rms_reduced = {n: float(np.sqrt(np.mean((w[:, i] - gait.joint(n)[sel]) ** 2)))
                   for i, n in enumerate(names)}  # fmt: skip
    return FittedGait(fits, vector, {n: f.rms for n, f in fits.items()}, rms_reduced,
                      (t0, t1), period, features)  # fmt: skip


def _ankle_amplitudes(fits: dict, t: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Ankle-roll amplitudes on the hip roll's shape, by linear least squares.

    The hip roll's offset, phase and lobes are kept; the waveform is linear in the two
    amplitudes, fitted to the ankle's reference samples ``y(t)``.
    """
    hip = fits["r_hip_roll"].full.copy()
    i_up, i_dn, i_b = 0, 1, 10  # A_up, A_down, B in FULL_NAMES
    basis = []
    for k in (i_up, i_dn):
        f = hip.copy()
        f[[i_up, i_dn, i_b]] = 0.0
        f[k] = 1.0
        basis.append(feature_waveform(t, f))
    a, *_ = np.linalg.lstsq(np.column_stack(basis), y - hip[i_b], rcond=None)
    return float(a[0]), float(a[1])


def waveform_trajectory(p55: np.ndarray, start: float = 0.0, ramp: float = RAMP_S,
                        q_stand: np.ndarray | None = None, features: Features | None = None,
                        time_offset: float = 0.0):  # fmt: skip
    """Set-point function ``q(t)`` of a 55-vector with the crescendo start.

    Before ``start`` (s) the standing pose ``q_stand`` (zeros); then
    ``q_stand + r(t) (w(t + time_offset) - q_stand)`` with ``r`` rising linearly from 0 to 1
    over ``ramp`` s.
    """
    walk = walking_controller(features or Features())
    full = walk.joint_parameters(np.asarray(p55, dtype=float))
    q0 = np.zeros(full.shape[0]) if q_stand is None else np.asarray(q_stand, dtype=float)

    def q_of_t(t: float) -> np.ndarray:
        if t < start:
            return q0
        r = min(1.0, (t - start) / ramp) if ramp > 0 else 1.0
        w = feature_waveform(t + time_offset, full.T)
        return q0 + r * (np.asarray(w) - q0)

    return q_of_t


@lru_cache(maxsize=1)
def _sim() -> HumanoidSim:
    return build_humanoid(load_humanoid("hoap3"))


def run_waveform(p55: np.ndarray, duration: float = 10.0, ramp: float = RAMP_S,
                 sim: HumanoidSim | None = None, record: bool = False,
                 base_velocity: np.ndarray | None = None, q_noise: np.ndarray | None = None,
                 time_offset: float = 0.0, dt: float = 0.01) -> WalkResult:  # fmt: skip
    """Walk HOAP-3 with a 55-vector: crescendo over ``ramp`` s, then the waveform.

    The speed is measured after the ramp. ``q_noise`` (rad) perturbs the start pose; ``dt``
    is the set-point interval, s.
    """
    sim = sim or _sim()
    q_of_t = waveform_trajectory(p55, 0.0, ramp, time_offset=time_offset)
    return run_trajectory(sim, q_of_t, duration, window=(ramp, duration), dt=dt, record=record,
                          q0=q_noise, base_velocity=base_velocity)  # fmt: skip


def evaluate_genome(genome: np.ndarray, duration: float = 10.0 + RAMP_S) -> float:
    """Fitness of a 55-vector: horizontal distance (m) from start to end after the crescendo.

    SPEC's distance start -> end in any direction (the forward speed is reported apart);
    0 when HOAP-3 falls or the simulation diverges, so a robot that stays up scores > 0.
    The evaluation engine's task (:class:`cosim.learning.hoap3_task.Hoap3Task`) runs the
    same walk and scores the forward distance by default.
    """
    from multibody import SimulationDiverged

    try:
        r = run_waveform(np.asarray(genome, dtype=float), duration, record=False)
    except SimulationDiverged:
        return 0.0
    return 0.0 if r.fell else float(np.hypot(*r.displacement[:2]))


#: Centre and half-width (rad) of the offset genes per joint kind: a knees-bent stance.
_OFFSETS = {"roll": (0.0, 0.03), "hip": (-0.35, 0.05), "knee": (0.8, 0.1), "ankle": (-0.45, 0.05)}


def gene_space(features: Features | None = None):
    """The 55 genes and their search ranges.

    Narrowed from the layout's bounds by the kinematics (the thesis did the same, its Table
    4.6): period 0.4-1.5 s; amplitudes +-0.06 rad on the rolls, +-0.15 rad on the pitches;
    offsets around the reference walk's knees-bent stance (knee 0.8 +- 0.1 rad, hip pitch
    -0.35 +- 0.05 rad, ankle pitch -0.45 +- 0.05 rad, rolls 0 +- 0.03 rad: with independent
    offsets over wide ranges the soles are not flat and none of 20 random candidates stayed
    up); phases 0-2 s; period ratios held at 1; the shape features on the layout's own
    bounds. 9 of 16 random candidates stayed up for 8 s (``docs/notes/hoap3-model.md``), so
    the seeded first generation is affordable.
    """
    from cosim.learning.evolution import GeneSpace

    walk = walking_controller(features or Features())
    low, high = walk.layout.bounds()
    for i, name in enumerate(walk.layout.names):
        base = name.split("[")[0]
        kind = "roll" if "roll" in name else name.split("[r_")[-1].split("_")[0]
        if name == "T":
            low[i], high[i] = 0.4, 1.5
        elif base in ("A_up", "A_down"):
            low[i], high[i] = (-0.06, 0.06) if kind == "roll" else (-0.15, 0.15)
        elif base == "B":
            c, w = _OFFSETS[kind]
            low[i], high[i] = c - w, c + w
        elif base == "D":
            low[i], high[i] = 1.0 - 1e-9, 1.0 + 1e-9
        elif base == "C":
            low[i], high[i] = 0.0, 2.0
    return GeneSpace(tuple(walk.layout.names), tuple(map(float, low)), tuple(map(float, high)))
