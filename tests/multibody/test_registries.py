"""Registries of morphologies, gait sets and contact models: every name builds, unknown names
are refused with the valid ones listed, and adding an entry is one file plus one registration."""

from __future__ import annotations

from functools import partial
from pathlib import Path

import numpy as np
import pytest

import multibody
from multibody import (
    CONTACT_MODELS,
    CONTACT_PRESETS,
    GAITS,
    MORPHOLOGIES,
    ContactSettings,
    MorphologyError,
    Registry,
    SettingsError,
    SimSettings,
    build_robot,
    builtin_morphologies,
    demo_gait,
    load_gait_set,
    load_morphology,
    run_gait,
    validation_gaits,
)


def test_registry_register_make_names_and_errors():
    reg = Registry("widget", ValueError)
    reg.register("b", partial(dict, kind="b"))
    reg.register("a", dict)
    assert reg.names() == ("a", "b") and list(reg) == ["a", "b"] and len(reg) == 2
    assert "a" in reg and "c" not in reg
    assert reg.make("b", size=2) == {"kind": "b", "size": 2}
    with pytest.raises(ValueError, match=r"unknown widget 'c'; registered: a, b"):
        reg.make("c")
    with pytest.raises(ValueError, match="already registered"):
        reg.register("a", list)
    reg.register("a", list, replace=True)
    assert reg.make("a") == []
    reg.unregister("a")
    assert reg.names() == ("b",)
    with pytest.raises(ValueError, match="non-empty"):
        reg.register("", dict)


@pytest.mark.parametrize("name", MORPHOLOGIES.names())
def test_every_registered_morphology_builds(name):
    morph = MORPHOLOGIES.make(name)
    assert morph.name == name
    sim = build_robot(morph)
    assert sim.n_joints == len(morph.module_names) and sim.n_contacts > 0


def test_shipped_files_are_the_registered_morphologies():
    assert set(builtin_morphologies()) <= set(MORPHOLOGIES.names())
    assert not any("." in n for n in builtin_morphologies())  # gait files are not robots


@pytest.mark.parametrize("name", GAITS.names())
def test_every_registered_gait_set_drives_its_robot(name):
    gs = GAITS.make(name)
    sim = build_robot(load_morphology(gs.morphology))
    # the validation robots carry four validation crawls; the others a [cpg] default only
    assert len(gs.validation) >= 4 or (not gs.validation and gs.cpg is not None)
    for g in gs.validation:
        assert len(g.amplitude) == len(g.phase) == sim.n_joints, g.name
    if gs.validation:
        r = run_gait(sim, gs.validation[0], 0.3)
        assert r.upright and np.isfinite(r.distance)
    if gs.cpg is not None:
        for key in ("amplitude", "offset", "phase"):
            assert len(gs.cpg[key]) == sim.n_joints, key


def test_validation_gaits_are_the_thesis_phases():
    """The data files hold what the former if-chain computed (exact floats)."""
    q = np.pi / 2
    ybot = validation_gaits("ybot")
    assert [g.phase for g in ybot] == [
        (0.0, 0.0, ph, 2 * ph) for ph in (np.pi / 3, -np.pi / 3, q, -q)
    ]
    assert [g.name for g in ybot] == ["wave +1.05", "wave -1.05", "wave +1.57", "wave -1.57"]
    lizard = validation_gaits("lizard")
    assert lizard[2].phase == (0.0, q, np.pi, 3 * q, 0.0, q)
    assert [g.phase[1] for g in validation_gaits("minibot")] == [2.0, -2.0, 2.5, -2.5]


@pytest.mark.parametrize("name", CONTACT_MODELS.names())
def test_every_registered_contact_model_builds_and_steps(name):
    settings = SimSettings(contact=name)
    assert settings.contact_settings == CONTACT_MODELS.make(name) == CONTACT_PRESETS[name]
    sim = build_robot(load_morphology("minibot"), settings)
    sim.advance(0.1)
    assert sim.read_sensors().upright


def test_unknown_names_list_the_valid_ones():
    with pytest.raises(MorphologyError, match=r"unknown morphology 'nobot'.*lizard, minibot"):
        load_morphology("nobot")
    with pytest.raises(SettingsError, match=r"unknown gait set 'nobot'; registered: liz"):
        validation_gaits("nobot")
    with pytest.raises(SettingsError, match=r"unknown preset 'soft'.*'default', 'sweep'"):
        SimSettings(contact="soft")
    with pytest.raises(SettingsError, match=r"registered: default, sweep"):
        CONTACT_MODELS.make("soft")
    with pytest.raises(KeyError):
        CONTACT_PRESETS["soft"]


def test_a_new_robot_with_gaits_is_files_plus_registrations(tmp_path):
    """One morphology file, one gait file beside it, one registration each."""
    src = Path(multibody.__file__).parent / "morphologies" / "minibot.toml"
    text = src.read_text().replace('name = "minibot"', 'name = "minibot2"', 1)
    (tmp_path / "minibot2.toml").write_text(text)
    (tmp_path / "minibot2.gaits.toml").write_text(
        '[[validation]]\nname = "slow"\nfrequency = 0.5\namplitude = [0.5, 0.5]\n'
        "phase = [0.0, 2.0]\n"
    )
    MORPHOLOGIES.register("minibot2", partial(load_morphology, tmp_path / "minibot2.toml"))
    GAITS.register("minibot2", partial(load_gait_set, tmp_path / "minibot2.gaits.toml"))
    try:
        morph = load_morphology("minibot2")
        (gait,) = validation_gaits("minibot2")
        assert gait.frequency == 0.5 and demo_gait(morph) == gait
        CONTACT_MODELS.register("soft", partial(ContactSettings, stiffness=5e3))
        assert SimSettings(contact="soft").contact_settings.stiffness == 5e3
    finally:
        added = ((MORPHOLOGIES, "minibot2"), (GAITS, "minibot2"), (CONTACT_MODELS, "soft"))
        for reg, name in added:
            if name in reg:
                reg.unregister(name)
    assert "minibot2" not in MORPHOLOGIES


def test_bad_gait_files_are_refused_with_file_and_key(tmp_path):
    p = tmp_path / "x.gaits.toml"
    p.write_text('[[validation]]\namplitude = [0.5]\nphase = [0.0, 1.0]\n')
    with pytest.raises(SettingsError, match=r"x.gaits.toml: validation\[0\]: .*equal lengths"):
        load_gait_set(p)
    p.write_text('[walk]\nfrequency = 1.0\n')
    with pytest.raises(SettingsError, match=r"unknown keys \['walk'\]"):
        load_gait_set(p)
    p.write_text('[[validation]]\namplitude = ["a"]\nphase = [0.0]\n')
    with pytest.raises(SettingsError, match="need numbers"):
        load_gait_set(p)
    with pytest.raises(SettingsError, match="cannot read"):
        load_gait_set(tmp_path / "missing.gaits.toml")
