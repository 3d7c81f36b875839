"""Whole robots: standing still, crawling direction, default settings vs a stiff reference."""

from __future__ import annotations

import numpy as np
import pytest

from multibody import (
    FEED_KINDS,
    ContactSettings,
    SimSettings,
    SineGait,
    build_robot,
    builtin_morphologies,
    load_morphology,
    run_gait,
    validation_gaits,
)


@pytest.mark.parametrize("name", builtin_morphologies())
def test_stands_still_at_zero_targets_for_10_s(name):
    sim = build_robot(load_morphology(name))
    s0 = sim.read_sensors()
    sim.advance(10.0)
    s = sim.read_sensors()
    assert s.time == pytest.approx(10.0)
    assert np.linalg.norm(s.marker_position[:2] - s0.marker_position[:2]) < 1e-3
    assert abs(s.marker_position[2] - s0.marker_position[2]) < 2e-3
    assert np.max(np.abs(s.q)) < np.radians(3.0)
    assert np.max(np.abs(s.qd)) < 1e-3
    assert s.upright and abs(s.heading) < 1e-3
    kin, _ = sim.energy()
    assert kin < 1e-7


def test_minibot_direction_follows_sign_of_phase_difference():
    """Thesis 3.1.1: the robot moves towards the module with the negative phase difference."""
    sim = build_robot(load_morphology("minibot"))
    # tail leads (phase > 0): the head lags -> moves towards the head (-x, head is at -x)
    phase = 2.0
    fwd = run_gait(sim, SineGait((0.7, 0.7), (0.0, phase)), 4.0)
    back = run_gait(sim, SineGait((0.7, 0.7), (0.0, -phase)), 4.0)
    assert fwd.displacement[0] < -0.03
    assert back.displacement[0] > 0.03
    # 1D gait: no sideways motion
    assert abs(fwd.displacement[1]) < 1e-3 and abs(back.displacement[1]) < 1e-3
    assert fwd.upright and back.upright


def _match_stiff_reference(name: str, settings: SimSettings, duration: float, tol: float,
                           *others: SimSettings):  # fmt: skip
    """Every validation gait's xy crawl within ``tol`` of the stiff reference of the same feed.

    ``others``: more settings of the same feed, checked against the same reference runs.
    """
    morph = load_morphology(name)
    fast = [build_robot(morph, s) for s in (settings, *others)]
    ref = build_robot(morph, SimSettings.reference(feed=settings.feed))
    gaits = validation_gaits(name)
    assert len(gaits) >= 4
    for g in gaits:
        b = run_gait(ref, g, duration)
        assert b.distance > 0.003, f"{name} {g.name}: reference barely moves"
        for sim in fast:
            a = run_gait(sim, g, duration)
            err = np.linalg.norm(a.displacement[:2] - b.displacement[:2]) / b.distance
            label = f"{sim.settings.feed}, set-point block {sim.setpoint_block}"
            assert err < tol, f"{name} {g.name} ({label}): {100 * err:.1f} % off the reference"


@pytest.mark.parametrize("name", ["minibot", "ybot", "lizard"])
def test_default_settings_match_stiff_reference(name):
    """Crawl distance at the default settings within 5 % of a 0.5 ms, tight-tolerance run.

    Both ways of feeding the set-points: blocks of 16 (``run_gait``'s default) and one per
    solver call (a co-simulation master). 5 s gaits (the first second is the amplitude ramp):
    at 3 s the Y-bot's reversed 1.05 wave crawls 28 mm and was 5.4 % off (1.5 mm); at 5 s the
    worst gaits are 4.1 % (Y-bot), 3.9 % (Lizard), 1.1 % (Minibot) one per call; at 10 s
    3.4 % (Y-bot), 1.9 % (Minibot) and 5.3 % (Lizard wave, the 0.2.0 defaults 5.2 %;
    ``docs/notes/multibody-feed.md``).
    """
    assert SimSettings().setpoint_block == 16
    _match_stiff_reference(name, SimSettings(), 5.0, 0.05, SimSettings(setpoint_block=1))


@pytest.mark.parametrize("feed", [f for f in FEED_KINDS if f != SimSettings().feed])
def test_every_feed_matches_its_stiff_reference_short(feed):
    """The other feeds on the cheapest robot, 2 s, in set-point blocks and one per call (the
    full set is the slow test below)."""
    one = SimSettings(feed=feed, setpoint_block=1)
    _match_stiff_reference("minibot", SimSettings(feed=feed), 2.0, 0.05, one)


#: Run length of the slow per-feed test: where each robot's crawl is long enough to measure and
#: not yet dominated by its sensitivity (docs/notes/multibody-feed.md).
SLOW_FEED_DURATION = {"minibot": 10.0, "ybot": 10.0, "lizard": 5.0}


@pytest.mark.slow  # ~15 min on 2 cores
@pytest.mark.parametrize("feed", FEED_KINDS)
@pytest.mark.parametrize("name", ["minibot", "ybot", "lizard"])
def test_every_feed_matches_its_stiff_reference(name, feed):
    """Every feed on every robot, four gaits.

    Minibot and Y-bot over 10 s: measured at most 1.9 % and 4.2 % (the extrapolating feed on the
    Y-bot's reversed 1.05 wave, which at 5 s is 5.9 % off a 52 mm crawl). The Lizard over 5 s:
    over 10 s its wave gaits end 4.9-6.1 % from their references with every feed, the 0.2.0
    defaults included (5.2 %): its sensitivity over a long run, not a feed effect.

    One set-point per solver call, the way a co-simulation master feeds them: the feeds are
    physics, validated here on the path they were measured on. In set-point blocks the
    Lizard's two wave gaits land 2-7 % from their references whatever the feed and the
    block's recovery steps (filter feed, reversed wave: 7.1 %; one per call 2.1 %): the
    gaits' sensitivity to the step pattern (``docs/notes/multibody-feed.md``); the default
    feed in blocks is checked by ``test_default_settings_match_stiff_reference``.
    """
    settings = SimSettings(feed=feed, setpoint_block=1)
    _match_stiff_reference(name, settings, SLOW_FEED_DURATION[name], 0.05)


def _bottom_vs_every_corner(name: str, corners: str) -> list[tuple[np.ndarray, np.ndarray]]:
    morph = load_morphology(name)
    bottom = build_robot(morph, SimSettings(contact=ContactSettings(corners=corners)))
    every = build_robot(morph, SimSettings(contact=ContactSettings(corners="all")))
    return [
        (run_gait(bottom, g, 3.0).displacement[:2], run_gait(every, g, 3.0).displacement[:2])
        for g in validation_gaits(name)[:2]
    ]


@pytest.mark.parametrize("name", ["minibot", "ybot", "lizard"])
def test_default_contact_crawls_like_contact_on_every_corner(name):
    """The default bottom-face corners give the physics of contact on every vertex.

    The reference test above shares the contact geometry of the default, so it cannot see
    what leaving corners out does. Here the crawls agree to 1 %; without the hinge-plane
    corners (``"bottom_outer"``, the default before 0.2) they differed by up to 45 %.
    """
    for a, b in _bottom_vs_every_corner(name, "bottom"):
        assert np.linalg.norm(a - b) < 0.01 * np.linalg.norm(b), f"{name}: {a} vs {b}"


def test_outer_bottom_corners_miss_the_hinge_plane_contacts():
    """``"bottom_outer"`` keeps the pre-0.2 geometry: fewer contacts and a different crawl."""
    morph = load_morphology("lizard")
    outer = build_robot(morph, SimSettings(contact=ContactSettings(corners="bottom_outer")))
    bottom = build_robot(morph, SimSettings())
    assert outer.n_contacts < bottom.n_contacts
    ((a, b),) = _bottom_vs_every_corner("lizard", "bottom_outer")[:1]
    assert np.linalg.norm(a - b) > 0.05 * np.linalg.norm(b)
