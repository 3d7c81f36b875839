"""The contact gate inside set-point blocks (``BlockGate``): exact, and it switches spheres.

A robot dropped onto gated spheres in blocks: ``test_yamor.py``; a failed block solved again
with the gate running: ``test_recovery.py``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from multibody import (
    ContactSettings,
    SettingsError,
    SimSettings,
    build_robot,
    load_morphology,
    run_gait,
    validation_gaits,
)
from multibody._contact import BlockGate


@pytest.mark.parametrize(("corners", "min_off"), [("bottom", 0), ("all", 16)])
def test_gating_in_blocks_changes_nothing_but_the_cost(corners, min_off, state):
    """Y-bot in blocks of 16: the same run to the last bit as ungated, fewer contacts."""
    morph = load_morphology("ybot")
    gait = validation_gaits("ybot")[0]
    cs = ContactSettings(corners=corners, block_gate_min_off=min_off)
    gated = build_robot(morph, SimSettings(contact=cs))
    plain = build_robot(morph, SimSettings(contact=replace(cs, activation_margin=None)))
    a, b = run_gait(gated, gait, 2.0), run_gait(plain, gait, 2.0)
    np.testing.assert_array_equal(state(gated), state(plain))
    np.testing.assert_array_equal(a.displacement, b.displacement)
    sa, sb = gated.solver_statistics(), plain.solver_statistics()
    for k in ("steps", "newton_iterations", "jacobians", "discontinuous_iterations"):
        assert sa[k] == sb[k], k
    assert sb["contact_switches"] == 0
    assert sa["contact_switches"] > 50
    # over these 2 s (the standing start included) about 22 of 35 bottom spheres are active
    # at a time, under 28 of 70 with every corner (10 s: 16 of 35)
    assert sa["active_contacts"] < (0.7 if corners == "bottom" else 0.4) * gated.n_contacts


def test_blocks_keep_every_sphere_active_where_few_are_off_the_ground():
    """Minibot at its bottom corners (16 spheres, ~6 off): the gate does not run in blocks."""
    sim = build_robot(load_morphology("minibot"), SimSettings())
    run_gait(sim, validation_gaits("minibot")[0], 1.0)
    st = sim.solver_statistics()
    assert st["contact_switches"] == 0 and st["active_contacts"] == sim.n_contacts
    # the same robot with a lower bar runs the gate in its blocks
    cs = ContactSettings(block_gate_min_off=4)
    sim = build_robot(load_morphology("minibot"), SimSettings(contact=cs))
    run_gait(sim, validation_gaits("minibot")[0], 1.0)
    assert sim.solver_statistics()["contact_switches"] > 0


@pytest.mark.parametrize("bad", [-1, 1.5, math.nan, "half", True])
def test_bad_block_gate_min_off_is_refused(bad):
    with pytest.raises(SettingsError, match="block_gate_min_off must be an integer >= 0"):
        SimSettings(contact=ContactSettings(block_gate_min_off=bad))


def test_the_block_gate_updates_once_a_period_and_forgets_on_a_re_solve():
    """Called at every step start: an update per period; a re-solve from an earlier time
    (a block's recovery) updates at once with every sphere active."""
    sim = build_robot(load_morphology("ybot"), SimSettings())
    run_gait(sim, validation_gaits("ybot")[0], 1.5)  # legs lifted: some spheres off the ground
    gate = sim._gate
    it = SimpleNamespace(currentTime=0.0, currentStepSize=0.002)
    integ = SimpleNamespace(solver=SimpleNamespace(it=it))
    t0 = sim.time
    bg = BlockGate(gate, integ, period=0.01, max_step=0.002)
    assert bg.horizon == pytest.approx(0.012)
    n0 = gate.intervals

    def step(start, h=0.002):
        it.currentTime, it.currentStepSize = start + h, h
        assert bg(None, start + h) is True

    step(t0)  # first step of the call: an update, continuing the gate's history
    assert gate.intervals == n0 + 1
    for k in range(1, 5):
        step(t0 + 0.002 * k)  # within the period: nothing
    step(t0 + 0.008, h=0.001)  # a cut step retried smaller from the same start: nothing
    assert gate.intervals == n0 + 1
    step(t0 + 0.0101)  # the first step starting a period later
    assert gate.intervals == n0 + 2
    assert not gate.active.all()  # the lifted legs' spheres are off
    step(t0)  # solved again from the block's start: no motion history, all active
    assert gate.intervals == n0 + 3 and gate.active.all()
    step(t0 + 0.002)
    assert gate.intervals == n0 + 3


def test_short_blocks_and_long_periods_keep_the_one_shot_gate():
    """A block within the gate's horizon is gated once, before the call, as one interval;
    with set-points too far apart for the horizon every sphere stays active."""
    morph = load_morphology("ybot")
    gait = validation_gaits("ybot")[0]
    sim = build_robot(morph, SimSettings(setpoint_block=2))
    run_gait(sim, gait, 1.0)
    st = sim.solver_statistics()
    assert st["contact_switches"] > 0
    slow = build_robot(morph, SimSettings())
    slow.advance_setpoints(np.zeros((4, slow.n_joints)), 0.02)  # 20 ms apart: 22 ms > 20 ms
    st = slow.solver_statistics()
    assert st["contact_switches"] == 0 and st["active_contacts"] == slow.n_contacts
