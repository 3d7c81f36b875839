"""The feature waveform fitted to HOAP-3's reference walk, and walking with it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.studies.hoap3 import (
    HOAP3_SIGNS,
    evaluate_genome,
    fit_reference,
    gene_space,
    run_waveform,
)
from multibody import WalkPlan, load_humanoid, plan_walk
from oscillators.controllers import walking_joint_names


@pytest.fixture(scope="module")
def fitted():
    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8))
    return gait, fit_reference(gait, n_periods=1, n_starts=4)


def test_fit_of_every_joint_within_2_deg_rms(fitted):
    _, fit = fitted
    assert set(fit.rms_direct) == set(walking_joint_names())
    for name, rms in fit.rms_direct.items():  # 4 starts here; 16 give <= 0.8 deg
        assert math.degrees(rms) < 2.0, name
    # the 55-parameter waveform (left leg by symmetry, ankle roll on the hip's shape)
    for name, rms in fit.rms_reduced.items():
        assert math.degrees(rms) < 2.0, name
    assert fit.vector.size == 55
    assert fit.vector[0] == pytest.approx(fit.period)


def test_symmetry_signs_mirror_rolls_and_repeat_pitches(fitted):
    gait, _ = fitted
    t0, t1 = gait.steady_window(2)
    half = int(round(gait.plan.period / 2 / gait.plan.dt))
    sel = np.flatnonzero((gait.t >= t0) & (gait.t < t1 - gait.plan.period / 2))
    for j, sign in zip(("hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll"),
                       HOAP3_SIGNS, strict=True):  # fmt: skip
        right, left = gait.joint(f"r_{j}"), gait.joint(f"l_{j}")
        err = np.abs(left[sel + half] - sign * right[sel]).max()
        assert err < math.radians(1.0), j


def test_fitted_waveform_walks_a_few_steps_without_falling(fitted):
    _, fit = fitted
    r = run_waveform(fit.vector, duration=7.0, record=True)
    assert not r.fell
    # after the 4 s crescendo: forward at about the reference's speed (0.04 m / 0.6 s step)
    assert 0.02 < r.speed < 0.1
    assert r.distance > 0.06  # more than a stride


def test_fitness_is_zero_when_the_robot_falls(fitted):
    _, fit = fitted
    bad = fit.vector.copy()
    space = gene_space()
    bad[space.names.index("B[r_ankle_pitch]")] = 0.5  # feet tipped toes-down: falls
    assert evaluate_genome(bad, duration=5.0) == 0.0
    assert evaluate_genome(fit.vector, duration=5.0) > 0.0


def test_gene_space_holds_the_55_genes_around_a_standing_crouch(fitted):
    _, fit = fitted
    space = gene_space()
    assert space.size == 55 and space.names[0] == "T"
    lo, hi = np.array(space.low), np.array(space.high)
    assert lo[0] <= fit.period <= hi[0]
    # the fitted offsets of the knee and the hip pitch lie in their gene ranges
    for name in ("B[r_knee_pitch]", "B[r_hip_pitch]"):
        i = space.names.index(name)
        assert lo[i] <= fit.vector[i] <= hi[i], name
