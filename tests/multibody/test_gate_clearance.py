"""The contact gate's margin holds: a switched-off sphere never comes near the ground.

The gate is exact only if no sphere touches the ground while it is switched off. Checked
directly, at every solver step start, on fast random gaits (up to 1.4 rad, 2.5 Hz, offsets:
harsher than the validation gaits), one set-point per call and in blocks, every corner and the
bottom corners. At the default 3 mm margin the lowest switched-off sphere seen over 10 s of
such gaits on the three Y1 robots was 2.9 mm above the ground
(``docs/notes/multibody-feed.md``); the test asks for half the margin.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import multibody._contact as _contact
from multibody import (
    ContactSettings,
    SimSettings,
    SineGait,
    build_robot,
    load_morphology,
    run_gait,
)


def _random_gaits(n_joints: int, n: int, seed: int) -> list[SineGait]:
    rng = np.random.default_rng(seed)
    return [
        SineGait(
            tuple(rng.uniform(0.5, 1.4, n_joints)),
            tuple(rng.uniform(-np.pi, np.pi, n_joints)),
            float(rng.uniform(0.5, 2.5)),
            tuple(rng.uniform(-0.4, 0.4, n_joints)),
            name=f"random {k}",
        )
        for k in range(n)
    ]


@pytest.mark.parametrize(
    ("robot", "corners", "block"),
    [("ybot", "all", 1), ("ybot", "bottom", 16), ("lizard", "bottom", 16), ("lizard", "all", 1)],
)
def test_no_switched_off_sphere_comes_within_half_the_margin(robot, corners, block, monkeypatch):
    morph = load_morphology(robot)
    settings = SimSettings(setpoint_block=block, contact=ContactSettings(corners=corners))
    margin = settings.contact_settings.activation_margin
    assert margin == pytest.approx(0.003)
    lowest = [np.inf]
    checks = [0]

    def check(gate) -> None:
        off = ~gate.active
        if off.any():
            lowest[0] = min(lowest[0], float(gate.heights()[off].min()))
            checks[0] += 1

    inner = _contact.BlockGate.__call__

    def block_gate_then_check(self, mbs, t):
        done = inner(self, mbs, t)
        check(self.gate)
        return done

    monkeypatch.setattr(_contact.BlockGate, "__call__", block_gate_then_check)
    for gait in _random_gaits(len(morph.joint_names), 2, seed=7):
        gated = build_robot(morph, settings)
        if block == 1:  # calls of one set-point: check at every step start

            def at_step(mbs, t, gate=gated._gate):
                check(gate)
                return True

            gated._sys.mbs.SetPreStepUserFunction(at_step)
        plain = build_robot(
            morph,
            replace(settings, contact=replace(settings.contact_settings, activation_margin=None)),
        )
        a, b = run_gait(gated, gait, 3.0), run_gait(plain, gait, 3.0)
        np.testing.assert_array_equal(a.displacement, b.displacement)
    assert checks[0] > 500  # spheres were switched off at hundreds of step starts
    assert lowest[0] > 0.5 * margin
