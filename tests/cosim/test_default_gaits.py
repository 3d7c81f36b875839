"""Per-morphology CPG default gaits come from the gait files beside the morphologies."""

import math

import pytest

from cosim.gait import Gait, default_gait

multibody = pytest.importorskip("multibody")


def test_default_gaits_are_the_gait_files_cpg_tables():
    from cosim.gait import DEFAULT_GAITS

    with_cpg = [n for n in multibody.GAITS.names() if multibody.GAITS.make(n).cpg is not None]
    assert set(DEFAULT_GAITS) == set(with_cpg) and "ybot" in with_cpg
    for name, g in DEFAULT_GAITS.items():
        n = len(multibody.load_morphology(name).module_names)
        assert default_gait(name, n) == g
    # the straight, mirror-symmetric Y-bot gait of examples/53_search_straight_ybot.py
    assert DEFAULT_GAITS["ybot"] == Gait(
        frequency=2.0,
        amplitude=(0.488, 0.488, 0.817, 0.313),
        offset=(-0.213, -0.213, 0.5, -0.5),
        phase=(0.0, 0.0, -1.316, -2.795),
    )


def test_robots_without_a_cpg_gait_get_the_travelling_wave():
    g = default_gait("tripod", 3)
    assert g.frequency == 0.5 and g.amplitude == (0.5,) * 3
    assert g.phase == pytest.approx((0.0, 2 * math.pi / 3, 4 * math.pi / 3))
    assert default_gait("ybot", 3) == g  # a gait of the wrong length is not used
