"""Ground contact: a dropped module settles without drift; energy and penetration checks."""

from __future__ import annotations

import numpy as np
import pytest

from multibody import (
    ContactSettings,
    SimSettings,
    SimulationDiverged,
    SineGait,
    build_robot,
    load_morphology,
    parse_morphology,
    run_gait,
)

ONE = {"name": "one", "parts": [{"name": "m", "type": "y1"}]}


@pytest.mark.parametrize("contact", ["default", "sweep"])
def test_dropped_module_comes_to_rest_without_drift(contact):
    sim = build_robot(parse_morphology(ONE, "one"), SimSettings(contact=contact))
    sim.reset(height=0.02)
    kin0, pot0 = sim.energy()
    assert kin0 == pytest.approx(0.0, abs=1e-12)
    assert pot0 == pytest.approx(0.055 * 9.81 * (0.026 + 0.02), rel=0.05)
    energies = []
    for _ in range(100):  # 1 s
        sim.advance(0.01)
        energies.append(sum(sim.energy()))
    # contact and servo only dissipate: total energy never rises above the start (+1 %)
    assert max(energies) <= (kin0 + pot0) * 1.01
    p_mid = sim.read_sensors().marker_position
    for _ in range(100):
        sim.advance(0.01)
    s = sim.read_sensors()
    kin, _ = sim.energy()
    assert kin < 1e-8
    assert np.linalg.norm(s.marker_position[:2] - p_mid[:2]) < 2e-5  # no drift, m
    assert abs(s.marker_position[2] - 0.026) < 1e-3  # resting on its face
    # static load 0.054 N per corner over the contact stiffness
    k = sim.settings.contact_settings.stiffness
    assert 0.0 < sim.max_penetration() < 3 * 0.055 * 9.81 / 4 / k
    # ground reaction carries the weight
    assert s.contact_forces[:, 2].sum() == pytest.approx(0.055 * 9.81, rel=0.02)
    assert s.upright


def test_falling_through_the_ground_is_reported_not_simulated_on():
    """A body that reaches the ground with a face without contact spheres is caught.

    The YaMoR snake at 1.5 rad amplitude tips its modules onto their sides; with contact
    spheres on the bottom corners only, one sank 1 cm into the ground at 1.29 s (and slid on
    under it, unreported, before the check existed); with every corner it stays on top.
    """
    morph = load_morphology("yamor_snake")
    gait = SineGait(tuple([1.5] * 5), tuple(0.81 * np.arange(5)), 0.5)
    sim = build_robot(morph, SimSettings(contact=ContactSettings(corners="bottom")))
    with pytest.raises(SimulationDiverged, match="fell through the ground .*corners='all'") as e:
        run_gait(sim, gait, 2.0, ramp=0.0)
    assert e.value.body in sim.body_names and 0.5 < e.value.time < 2.0
    sim = build_robot(morph, SimSettings(contact=ContactSettings(corners="all")))
    run_gait(sim, gait, 2.0, ramp=0.0)  # no error


def test_contact_damping_does_not_glue_corners_to_the_ground():
    """Hunt-Crossley damping scales with 1 / impact velocity; a corner that touched down
    slowly pulled on the ground when it lifted off (-56 N on a Y-bot corner at 44 s of a
    100 s crawl, 1.8 mm penetration elsewhere). ``minimum_impact_velocity`` bounds it: here a
    module dropped 2 mm and flexing +-0.6 rad pulls with less than a fifth of its 0.54 N weight.

    Measured (December 2026): -0.040 N with the default feed, -0.0095 N with the 0.2.0
    defaults. The contrast with the bound off that this test once pinned (-0.074 N under 0.2.0)
    is within the scatter of this scene: -0.2 to 0 N across feeds, solver settings and bounds,
    the stiff reference with zero-order hold included (``docs/notes/multibody-feed.md``); gross
    glue is checked by the 100 s crawls (energy, penetration)."""

    def least_normal_force(v0: float, settings: SimSettings) -> float:
        contact = ContactSettings(minimum_impact_velocity=v0)
        sim = build_robot(parse_morphology(ONE, "one"), settings.with_(contact=contact))
        sim.reset(height=0.002)
        for _ in range(50):
            sim.advance(0.01)
        least = 0.0
        for target in (0.6, -0.6, 0.6):
            sim.set_targets(np.array([target]))
            for _ in range(400):
                sim.advance(0.001)
                least = min(least, float(sim.read_sensors().contact_forces[:, 2].min()))
        return least

    assert ContactSettings().minimum_impact_velocity == 0.01
    weight = 0.055 * 9.81
    assert least_normal_force(0.01, SimSettings()) > -0.2 * weight
    assert least_normal_force(0.01, SimSettings.v0_2()) > -0.2 * weight
