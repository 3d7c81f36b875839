"""The YaMoR robots: contact gating (exact) and their settings against the stiff reference."""

from __future__ import annotations

import math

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
from multibody._exudyn import exu

ALL = ContactSettings(corners="all")
ALL_UNGATED = ContactSettings(corners="all", activation_margin=None)


def test_gate_heights_are_the_contact_spheres_heights():
    """The gate's vectorised heights equal Exudyn's marker positions minus the radius."""
    sim = build_robot(load_morphology("yamor_tripod"), SimSettings(contact=ALL, setpoint_block=1))
    run_gait(sim, validation_gaits("yamor_tripod")[0], 1.5)
    mbs = sim._sys.mbs
    z = [
        mbs.GetMarkerOutput(mbs.GetObject(c)["markerNumbers"][1], exu.OutputVariableType.Position)[
            2
        ]
        for c in sim._sys.contacts
    ]
    r = ALL.sphere_radius
    # 5e-9 m apart: the Euler parameters' unit length holds to the solver's tolerance only
    np.testing.assert_allclose(sim._gate.heights(), np.array(z) - r, rtol=0, atol=1e-7)
    # the robot moved: some spheres are well above the ground, some on it
    assert sim._gate.heights().max() > 0.04 and sim._gate.heights().min() < 1e-3


@pytest.mark.parametrize("name", ["yamor_tripod", "yamor_snake"])
def test_gating_changes_nothing_but_the_cost(name, state):
    """Spheres above the margin switched off: the same run to the last bit, fewer contacts."""
    morph = load_morphology(name)
    gait = validation_gaits(name)[0]
    gated = build_robot(morph, SimSettings(contact=ALL, setpoint_block=1))
    plain = build_robot(morph, SimSettings(contact=ALL_UNGATED, setpoint_block=1))
    a = run_gait(gated, gait, 1.5)
    b = run_gait(plain, gait, 1.5)
    np.testing.assert_array_equal(state(gated), state(plain))
    np.testing.assert_array_equal(a.displacement, b.displacement)
    sa, sb = gated.solver_statistics(), plain.solver_statistics()
    for k in ("steps", "newton_iterations", "jacobians", "discontinuous_iterations"):
        assert sa[k] == sb[k], k
    assert sb["contact_switches"] == 0 and sb["active_contacts"] == plain.n_contacts
    assert sa["contact_switches"] > 0
    assert sa["active_contacts"] < 0.4 * gated.n_contacts


@pytest.mark.parametrize("blocks", [False, True])
def test_a_dropped_robot_lands_on_gated_spheres(blocks, state):
    """Dropped from 3 cm: the falling spheres are switched on in time (same run as ungated),
    between calls of one interval and inside blocks of 16 held set-points (``BlockGate``)."""
    morph = load_morphology("yamor_quadruped")
    runs = []
    for cs in (ALL, ALL_UNGATED):
        sim = build_robot(morph, SimSettings(contact=cs))
        sim.reset(height=0.03)
        for _ in range(4 if blocks else 60):
            if blocks:
                sim.advance_setpoints(np.zeros((16, sim.n_joints)), 0.01)
            else:
                sim.advance(0.01)
        runs.append(sim)
    gated, plain = runs
    np.testing.assert_array_equal(state(gated), state(plain))
    assert gated.max_penetration() < 1e-3 and gated.upright()
    assert gated.solver_statistics()["contact_switches"] > 0


def test_long_intervals_keep_every_sphere_active():
    """An advance longer than ContactGate.MAX_INTERVAL has no motion to extrapolate from."""
    sim = build_robot(load_morphology("yamor_snake"), SimSettings(contact=ALL, setpoint_block=1))
    sim.reset(height=0.02)
    sim.advance(0.5)
    st = sim.solver_statistics()
    assert st["active_contacts"] == sim.n_contacts and st["contact_switches"] == 0
    assert sim.max_penetration() < 1e-3


@pytest.mark.parametrize("margin", [0.0, -0.01, math.nan, math.inf, "1cm"])
def test_bad_activation_margin_is_refused(margin):
    with pytest.raises(SettingsError, match="activation_margin must be None or a finite"):
        SimSettings(contact=ContactSettings(activation_margin=margin))


def _reference() -> SimSettings:
    return SimSettings.reference(contact=ALL).with_(max_speed=2.0, max_angular_speed=60.0)


@pytest.mark.parametrize("name", ["yamor_snake", "yamor_tripod", "yamor_quadruped"])
def test_online_settings_match_the_stiff_reference(name):
    """SimSettings.online() (every corner, gated, 5 ms) within 5 % on the four gaits, 5 s.

    5 s: the 1 s amplitude ramp and at least one period of the 0.3 Hz gaits; at 10 s the
    worst gaits were within the figures of ``docs/notes/multibody-yamor-speed.md``.
    """
    morph = load_morphology(name)
    fast = build_robot(morph, SimSettings.online())
    ref = build_robot(morph, _reference())
    gaits = validation_gaits(name)
    assert len(gaits) >= 4
    for g in gaits:
        a = run_gait(fast, g, 5.0)
        b = run_gait(ref, g, 5.0)
        assert b.distance > 0.02, f"{name} {g.name}: reference barely moves"
        err = np.linalg.norm(a.displacement[:2] - b.displacement[:2]) / b.distance
        assert err < 0.05, f"{name} {g.name}: {100 * err:.1f} % off the stiff reference"
        assert a.upright and b.upright
