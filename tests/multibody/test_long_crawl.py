"""Long crawling runs at the default settings: no divergence, bounded energy and penetration."""

from __future__ import annotations

import json

import numpy as np
import pytest

from multibody import SettingsError, SineGait, build_robot, load_morphology, monitored_crawl

EXAMPLE = "22_multibody_long_crawl.py"


def _assert_stable(summary: dict) -> None:
    for name, run in summary["runs"].items():
        assert run["checks"] == dict.fromkeys(run["checks"], True), f"{name}: {run}"
        assert run["distance_m"] > 0.01 * run["duration_s"], f"{name} barely crawls"
        assert run["max_penetration_m"] > 1e-6  # it does stand on its contacts


def test_long_crawl_example_short(tmp_path, load_example):
    # the short mode runs 8 s: the first half holds the 1 s amplitude ramp, so at 6 s the
    # halves differed by ~26 % even for the stiff reference (limit 30 %); at 8 s ~15 %
    s = load_example(EXAMPLE).run(tmp_path, short=True)
    _assert_stable(s)
    assert s["all_ok"] and s["duration_s"] == 8.0
    for f in ("long_crawl_minibot.csv", "long_crawl.png", "long_crawl_summary.json"):
        assert (tmp_path / f).stat().st_size > 100
    table = np.loadtxt(tmp_path / "long_crawl_minibot.csv", delimiter=",", skiprows=1)
    assert table.shape == (81, 8)
    assert json.loads((tmp_path / "long_crawl_summary.json").read_text())["all_ok"]


@pytest.mark.slow  # ~5 min on 2 cores: python -m pytest -m slow
def test_100_s_crawls_are_stable(tmp_path, load_example):
    """Deliver 4: Minibot, Y-bot and Lizard crawl 100 s at the default step without tuning."""
    s = load_example(EXAMPLE).run(tmp_path)
    assert s["duration_s"] == 100.0 and set(s["runs"]) == {"minibot", "ybot", "lizard"}
    _assert_stable(s)


def test_monitor_samples_energy_at_rest():
    sim = build_robot(load_morphology("minibot"))
    tr = monitored_crawl(sim, SineGait((0.0, 0.0), (0.0, 0.0), name="still"), 1.0, sample=0.5)
    assert tr.table.shape == (3, 8)
    # at rest: no kinetic energy, potential = m g z_com = 0.11 kg * 9.81 * 26 mm
    np.testing.assert_allclose(tr.column("kinetic_J"), 0.0, atol=1e-9)
    np.testing.assert_allclose(tr.column("potential_J"), 0.11 * 9.81 * 0.026, rtol=1e-2)
    # static penetration: about the weight shared by the corners over the stiffness
    k = sim.settings.contact_settings.stiffness
    assert tr.column("penetration_m")[-1] < 3 * 0.11 * 9.81 / 4 / k
    with pytest.raises(SettingsError, match="multiple of"):
        monitored_crawl(sim, SineGait((0.0, 0.0), (0.0, 0.0)), 1.0, sample=0.015)
