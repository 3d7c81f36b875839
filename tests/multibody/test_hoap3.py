"""HOAP-3: the model against the manual's figures, kinematics, standing, falls, bad files."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from multibody import (
    HUMANOIDS,
    LegGeometry,
    MorphologyError,
    build_humanoid,
    leg_fk,
    leg_ik,
    load_humanoid,
    parse_humanoid,
)

FILE = Path(__file__).resolve().parents[2] / "multibody" / "humanoids" / "hoap3.toml"

# The manual's link masses (kg), pp. 6-4/6-5 as transcribed in miguelgfierro/hoap3_dynamics:
# per arm 4 links, per leg 6 links, body 2, head 2.
MANUAL_ARM = (0.210, 0.234, 0.1965, 0.216)
MANUAL_LEG = (0.0587, 0.210, 0.519, 0.328, 0.195, 0.154)
MANUAL_BODY = (3.26, 0.417)
MANUAL_HEAD = (0.071, 0.412)


@pytest.fixture(scope="module")
def model():
    return load_humanoid("hoap3")


@pytest.fixture(scope="module")
def sim(model):
    return build_humanoid(model)


def test_total_mass_is_the_manuals_sum_and_the_datasheets_8_8_kg(model):
    manual = 2 * sum(MANUAL_ARM) + 2 * sum(MANUAL_LEG) + sum(MANUAL_BODY) + sum(MANUAL_HEAD)
    assert model.mass == pytest.approx(manual, abs=1e-9)
    assert model.mass == pytest.approx(8.8, abs=0.05)  # public datasheet: about 8.8 kg
    assert model.n_dof == 28  # thesis: 28 DOF
    assert len(model.joints) == 10


def test_centre_of_mass_of_the_exudyn_model_matches_the_file_and_stands_over_the_soles(sim):
    # independent of the loader: sum the file's pieces with the body origins at zero angles
    data = tomllib.loads(FILE.read_text())
    origin = {data["bodies"][0]["name"]: np.zeros(3)}
    for j in data["joints"]:
        origin[j["child"]] = origin[j["parent"]] + np.asarray(j["position"])
    m_tot, mc = 0.0, np.zeros(3)
    for b in data["bodies"]:
        for p in b["pieces"]:
            m_tot += p["mass"]
            mc += p["mass"] * (origin[b["name"]] + np.asarray(p["com"]))
    com_file = mc / m_tot
    sim.reset()
    _, pelvis = sim.trunk_pose()
    com_sim = sim.com() - pelvis
    np.testing.assert_allclose(com_sim, com_file, atol=1e-9)
    # the manual's trunk dominates: CoM ~5 cm above the hip line, within 1 cm of the mid-plane
    assert 0.03 < com_file[2] < 0.07
    assert abs(com_file[1]) < 1e-3
    # standing height about 0.6 m: pelvis 0.25 m above the ground, head top ~0.35 m above it
    assert pelvis[2] == pytest.approx(0.25, abs=2e-3)
    # the CoM projects inside both soles' hull
    x_min = min(sim.sole_centre(s)[0] for s in "rl") - sim.model.foot.length / 2
    x_max = max(sim.sole_centre(s)[0] for s in "rl") + sim.model.foot.length / 2
    assert x_min + 0.02 < sim.com()[0] < x_max - 0.02


def test_leg_inverse_then_forward_kinematics_round_trip(model):
    geo = LegGeometry.of(model)
    rng = np.random.default_rng(3)
    for side in "rl":
        for _ in range(50):
            target = geo.hip[side] + [rng.uniform(-0.05, 0.05), rng.uniform(-0.03, 0.03),
                                      -rng.uniform(0.13, 0.19)]  # fmt: skip
            q = leg_ik(geo, side, target)
            ankle, rot = leg_fk(geo, side, q)
            np.testing.assert_allclose(ankle, target, atol=1e-12)
            np.testing.assert_allclose(rot, np.eye(3), atol=1e-12)  # sole parallel to the trunk
            # forward then inverse: the knee-forward branch is recovered
            np.testing.assert_allclose(leg_ik(geo, side, ankle), q, atol=1e-9)


def test_leg_kinematics_agree_with_the_model_and_the_exudyn_joints(model, sim):
    geo = LegGeometry.of(model)
    q = np.concatenate([leg_ik(geo, "r", geo.hip["r"] + [0.03, 0.01, -0.19]),
                        leg_ik(geo, "l", geo.hip["l"] + [-0.02, -0.01, -0.18])])  # fmt: skip
    poses = model.body_poses(q)
    np.testing.assert_allclose(poses["r_foot"][:3, 3], geo.hip["r"] + [0.03, 0.01, -0.19],
                               atol=1e-12)  # fmt: skip
    sim.reset(q, height=0.05)
    np.testing.assert_allclose(sim.joint_positions(), q, atol=1e-12)
    base = sim.body_pose("trunk")
    for name, t in model.body_poses(q, base=base).items():
        np.testing.assert_allclose(sim.body_pose(name), t, atol=1e-9)


def test_out_of_reach_ankle_is_a_clear_error(model):
    geo = LegGeometry.of(model)
    with pytest.raises(Exception, match="out of reach"):
        leg_ik(geo, "r", geo.hip["r"] + [0.0, 0.0, -0.3])


def _stand(sim, seconds):
    sim.reset()
    _, p0 = sim.trunk_pose()
    feet0 = [sim.sole_centre(s) for s in "rl"]
    for _ in range(int(round(seconds / 0.01))):
        sim.set_targets(np.zeros(10))
        assert not sim.advance(0.01)
    _, p1 = sim.trunk_pose()
    return p0, p1, feet0, [sim.sole_centre(s) for s in "rl"]


def test_stands_still_for_10_s_at_zero_targets(sim):
    p0, p1, feet0, feet1 = _stand(sim, 10.0)
    assert np.linalg.norm(p1[:2] - p0[:2]) < 5e-3  # m: the trunk sways in, does not walk off
    assert abs(p1[2] - p0[2]) < 2e-3
    for a, b in zip(feet0, feet1, strict=True):
        assert np.linalg.norm(b[:2] - a[:2]) < 1e-3  # the soles do not slide
    assert math.degrees(sim.tilt()) < 3.0
    assert sim.max_penetration() < 1e-3


def test_fall_is_detected_when_pushed_over_and_not_when_standing(sim):
    sim.reset()
    for _ in range(50):
        assert not sim.advance(0.01)
    sim.push([0.0, 40.0, 0.0])  # N sideways at the trunk's centre of mass
    for _ in range(30):
        sim.advance(0.01)
    sim.push([0.0, 0.0, 0.0])
    for _ in range(150):
        if sim.advance(0.01):
            break
    assert sim.fallen
    assert sim.fall_time is not None and 0.5 < sim.fall_time < 2.3
    assert sim.is_fallen()
    sim.reset()
    assert not sim.fallen and not sim.is_fallen()


def test_registry_lists_hoap3_and_unknown_names_are_clear():
    assert "hoap3" in HUMANOIDS.names()
    with pytest.raises(MorphologyError, match="unknown humanoid 'hoap4'.*hoap3"):
        load_humanoid("hoap4")


def _mutate(old: str, new: str) -> str:
    text = FILE.read_text()
    assert old in text
    return text.replace(old, new, 1)


def _line_of(text: str, needle: str) -> int:
    return next(i for i, ln in enumerate(text.splitlines(), start=1) if needle in ln)


@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        ("mass = 3.26", "mass = -3.26", r"bodies\.pieces|pieces\[0\]\.mass must be > 0"),
        ('axis = "y"\nposition = [0.0, 0.0, -0.105]', 'axis = "w"\nposition = [0.0, 0.0, -0.105]',
         r"joints\[2\]\.axis: axis must be 'x', 'y' or 'z', got 'w'"),
        ('child = "r_shank"', 'child = "r_shin"', r"joints\[2\]\.child: unknown body 'r_shin'"),
        ("range_deg = [0.0, 130.0]", "range_deg = [10.0, 130.0]", r"range_deg: need min <= 0"),
        ("points_x = 2", "points_x = 1", r"foot\.points_x must be an integer >= 2"),
        ("stiffness = 150.0", "stifness = 150.0", r"servos\.leg: unknown key 'stifness'"),
        ("inertia = [715.4, 669.7, 333.4]", "inertia = [715.4, 669.7]", r"inertia.*3 numbers"),
        ('name = "r_ankle_roll"', 'name = "r_ankle_twist"', r"missing leg joint 'r_ankle_roll'"),
    ],
)
def test_bad_files_name_the_file_line_and_key(old, new, match):
    text = _mutate(old, new)
    with pytest.raises(MorphologyError, match=match) as err:
        parse_humanoid(text, "bad.toml")
    msg = str(err.value)
    assert msg.startswith("bad.toml")
    if "missing leg joint" not in msg:  # that error names the table, the rest the line
        bad_line = new.split("\n")[0] if "axis" not in new else 'axis = "w"'
        assert int(msg.split(":")[1]) == _line_of(text, bad_line)


def test_not_toml_and_missing_files_are_clear(tmp_path):
    with pytest.raises(MorphologyError, match="bad.toml: not valid TOML"):
        parse_humanoid("name = ", "bad.toml")
    with pytest.raises(MorphologyError, match="cannot read humanoid file"):
        load_humanoid(tmp_path / "none.toml")
