"""Repeated trials (start_spread), phase metrics and the tip-over check of the gait task."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from cosim.learning.evaluation import (
    Candidate,
    EvaluationError,
    GaitSpec,
    GaitTask,
    SerialEngine,
)
from cosim.learning.evaluation.phases import phase_statistics

WALK = (0.8, 0.6, 0.0, 0.0, 0.6, 0.0, 2.0)  # minibot sine gait: f, (A, O, phi) x 2
FLIPS = (2.507, 0.854, 1.367, 5.126, 0.004, 1.123, 0.211)  # rolls over within 0.5 s


def test_phase_statistics_of_analytic_sinusoids():
    dt, t = 0.01, np.arange(1, 801) * 0.01
    rng = np.random.default_rng(0)
    lag = np.array([0.0, 1.2, -2.5])
    angles = 0.3 + 0.5 * np.cos(2 * math.pi * 0.7 * t[:, None] + lag) + 0.02 * t[:, None]
    out = phase_statistics(angles, dt, 1.0, ("a", "b", "c"))
    assert out["pairs"]["a-b"]["mean_rad"] == pytest.approx(1.2, abs=0.01)
    assert out["pairs"]["a-c"]["mean_rad"] == pytest.approx(-2.5, abs=0.01)
    assert out["pairs"]["b-c"]["mean_rad"] == pytest.approx(-2.5 - 1.2 + 2 * math.pi, abs=0.01)
    assert all(p["sd_rad"] < 0.05 for p in out["pairs"].values())
    assert out["amplitude_rad"]["a"] == pytest.approx(0.5, rel=0.02)
    assert out["window_s"][0] >= 1.0 and out["frequency_hz"] == pytest.approx(0.7, rel=0.01)
    # an unlocked pair: b's frequency differs, so its phase difference drifts over the window
    drift = angles.copy()
    drift[:, 1] = np.cos(2 * math.pi * 1.3 * t)
    assert phase_statistics(drift, dt, 1.0, ("a", "b", "c"))["pairs"]["a-b"]["sd_rad"] > 1.0
    with pytest.raises(EvaluationError, match="at least two periods"):
        phase_statistics(angles[:300], dt, 1.0, ("a", "b", "c"))
    noisy = angles + 0.01 * rng.standard_normal(angles.shape)
    assert phase_statistics(noisy, dt, 1.0, ("a", "b", "c"))["pairs"]["a-b"]["sd_rad"] < 0.1


def test_start_spread_trials_are_seeded_and_vary():
    task = GaitTask.build(GaitSpec(morphology="minibot", duration=0.3, start_spread=0.4))
    trials = [Candidate(WALK, run_seed=3, trial=k) for k in range(3)]
    a = SerialEngine().evaluate(task, trials)
    b = SerialEngine().evaluate(task, trials[::-1])[::-1]
    assert [r.outcome() for r in a] == [r.outcome() for r in b]  # seeded by identity only
    starts = [r.metrics["start_angles_rad"] for r in a]
    assert len({tuple(s) for s in starts}) == 3
    assert all(abs(v) <= 0.4 for s in starts for v in s)
    assert len({r.fitness for r in a}) == 3  # the trials differ
    # the start angles are the candidate's stream 0 (uniform in +-spread), nothing else
    want = Candidate(WALK, run_seed=3, trial=1).stream(0).uniform(-0.4, 0.4, 2)
    assert starts[1] == want.tolist()
    # a spread beyond the servo range: the start angles are the clipped ones
    wide = GaitTask.build(GaitSpec(morphology="minibot", duration=0.1, start_spread=3.0))
    got = SerialEngine().evaluate(wide, trials)
    assert all(abs(v) <= math.pi / 2 + 1e-12 for r in got for v in r.metrics["start_angles_rad"])
    # without a spread: no draw, the built pose
    plain = GaitTask.build(GaitSpec(morphology="minibot", duration=0.3))
    r = SerialEngine().evaluate(plain, trials[:2])
    assert r[0].fitness == r[1].fitness and "start_angles_rad" not in r[0].metrics


def test_start_spread_records_equal_on_a_local_cluster(dask_engine):
    spec = GaitSpec(
        morphology="minibot", duration=1.0, start_spread=0.3, phase_metrics=True, phase_settle=0.1
    )
    task = GaitTask.build(spec)
    fast = (2.5, *WALK[1:])  # 2.5 Hz: the 0.9 s window holds two periods
    cands = [Candidate(fast, run_seed=5, index=i % 2, trial=i // 2) for i in range(4)]
    cands.append(Candidate(WALK, run_seed=5, index=2))  # 0.8 Hz: too slow for phases
    serial = SerialEngine().evaluate(task, cands)
    remote = dask_engine.evaluate(task, cands)
    assert [r.outcome() for r in remote] == [r.outcome() for r in serial]
    assert len({r.fitness for r in serial}) == 5
    assert all(r.metrics["phase"]["pairs"]["head-tail"]["sd_rad"] >= 0 for r in serial[:4])
    assert serial[4].metrics["phase"] is None and "two periods" in serial[4].metrics["phase_note"]


def test_phase_metrics_follow_the_commanded_lag():
    spec = GaitSpec(morphology="minibot", duration=4.0, phase_metrics=True, phase_settle=1.0)
    rec = SerialEngine().evaluate(GaitTask.build(spec), [Candidate(WALK)])[0]
    assert rec.ok, rec.failure
    pair = rec.metrics["phase"]["pairs"]["head-tail"]
    # theta = A sin(2 pi f t + phi): tail leads head by 2 rad; the servos lag both alike
    assert pair["mean_rad"] == pytest.approx(2.0, abs=0.15)
    assert pair["sd_rad"] < 0.2
    assert rec.metrics["phase"]["amplitude_rad"]["head"] > 0.3
    assert rec.metrics["tipped"] is False and rec.metrics["tipped_at_s"] is None


def test_tipped_at_s_on_a_robot_that_flips():
    task = GaitTask.build(GaitSpec(morphology="minibot", duration=0.5))
    fell, ok = SerialEngine().evaluate(task, [Candidate(FLIPS), Candidate(WALK, index=1)])
    assert fell.failure_kind == "fell"
    assert fell.metrics["tipped"] is True
    assert 0.0 < fell.metrics["tipped_at_s"] <= 0.5
    t = fell.metrics["tipped_at_s"]
    assert abs(t / 0.1 - round(t / 0.1)) < 1e-9  # checked every 0.1 s
    assert ok.metrics["tipped"] is False and ok.metrics["tipped_at_s"] is None
    # a coarser check never reports a time before the finer one
    coarse = GaitTask.build(dataclasses.replace(task.spec, tip_check=0.25))
    c = SerialEngine().evaluate(coarse, [Candidate(FLIPS)])[0]
    assert c.metrics["tipped_at_s"] >= t


def test_trial_spec_checks():
    with pytest.raises(EvaluationError, match="start_spread"):
        GaitSpec(start_spread=-0.1)
    with pytest.raises(EvaluationError, match="phase_settle"):
        GaitSpec(duration=1.0, phase_metrics=True, phase_settle=1.0)
    with pytest.raises(EvaluationError, match="tip_check"):
        GaitSpec(tip_check=0.0)
    assert GaitSpec(control_step=0.03, duration=0.3).tip_every == 3  # 0.1 s rounded
    assert GaitSpec(tip_check=0.001).tip_every == 1


def test_candidate_sub_streams_are_deterministic_and_independent():
    c = Candidate((0.0,), run_seed=7, generation=1, index=2, trial=3)
    a, b = c.stream(0).random(4), c.stream(1).random(4)
    assert np.array_equal(a, Candidate((1.0,), 7, 1, 2, 3).stream(0).random(4))  # not params
    assert not np.array_equal(a, b) and not np.array_equal(a, c.rng().random(4))
    assert not np.array_equal(a, Candidate((0.0,), 7, 1, 2, 4).stream(0).random(4))  # trial
