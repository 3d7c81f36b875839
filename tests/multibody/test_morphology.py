from __future__ import annotations

import ast
import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import multibody
from multibody import MorphologyError, builtin_morphologies, load_morphology, parse_morphology

EXPECTED = {
    # name: (modules, joints, passive parts)
    "minibot": (2, 0),
    "tripod": (3, 1),
    "quadropod": (4, 1),
    "ybot": (4, 1),
    "lizard": (6, 2),
    "yamor_snake": (5, 1),
    "yamor_tripod": (6, 2),
    "yamor_quadruped": (8, 1),
}


def test_all_shipped_morphologies_are_listed():
    assert set(builtin_morphologies()) == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shipped_morphology_counts(name):
    m = load_morphology(name)
    n_mod, n_passive = EXPECTED[name]
    assert m.name == name
    assert len(m.module_names) == n_mod
    assert len(m.joint_names) == n_mod
    assert m.joint_names == tuple(f"{x}_hinge" for x in m.module_names)
    assert len(m.parts) - len(m.module_names) == n_passive


def test_connection_graphs():
    nodes, edges = load_morphology("minibot").connection_graph()
    assert nodes == ("head", "tail") and edges == (("head", "tail"),)
    # a 3-hub couples all three legs (closed loop), the tail only to the spine
    _, edges = load_morphology("ybot").connection_graph()
    assert set(edges) == {
        ("head_1", "head_2"),
        ("head_1", "spine"),
        ("head_2", "spine"),
        ("spine", "tail"),
    }
    # paper: inner nodes 1, 3, 5 of the tripod form a loop; outer ones hang on them
    _, edges = load_morphology("yamor_tripod").connection_graph()
    assert set(edges) == {
        ("m1", "m2"),
        ("m3", "m4"),
        ("m5", "m6"),
        ("m1", "m3"),
        ("m3", "m5"),
        ("m1", "m5"),
    }
    # quadruped: the shell couples neighbours around it (a 4-cycle, no diagonals)
    _, edges = load_morphology("yamor_quadruped").connection_graph()
    inner = {e for e in edges if int(e[0][1]) % 2 == 1 and int(e[1][1]) % 2 == 1}
    assert inner == {("m1", "m3"), ("m3", "m5"), ("m5", "m7"), ("m1", "m7")}
    # the passive module at the end of the snake adds no coupling
    _, edges = load_morphology("yamor_snake").connection_graph()
    assert len(edges) == 4


def test_lizard_spines_are_mirrored():
    m = load_morphology("lizard")
    poses = m.segment_poses()
    ax1 = poses[("spine_1", "a")][:3, :3] @ [0, 1, 0]
    ax2 = poses[("spine_2", "a")][:3, :3] @ [0, 1, 0]
    # +-90 deg about the roll axis: both hinge axes vertical, opposite senses
    assert abs(ax1[2]) == pytest.approx(1.0, abs=1e-9)
    assert ax1 @ ax2 == pytest.approx(-1.0, abs=1e-9)


def _base():
    return {
        "name": "t",
        "parts": [{"name": "a", "type": "y1"}, {"name": "b", "type": "y1"}],
        "connections": [{"from": "a.b_end", "to": "b.a_end", "rotation_deg": 0}],
    }


def _write(tmp_path: Path, text: str, suffix=".toml") -> Path:
    p = tmp_path / f"robot{suffix}"
    p.write_text(text)
    return p


def test_unknown_module_type_names_file_line_and_value(tmp_path):
    p = _write(tmp_path, 'name = "x"\n[[parts]]\nname = "a"\ntype = "y2"\n')
    with pytest.raises(MorphologyError, match=r"robot\.toml:2: parts\[0\]\.type.*'y2'"):
        load_morphology(p)


def test_face_used_twice(tmp_path):
    text = (
        'name = "x"\n[[parts]]\nname = "a"\ntype = "y1"\n[[parts]]\nname = "b"\ntype = "y1"\n'
        '[[parts]]\nname = "c"\ntype = "y1"\n'
        '[[connections]]\nfrom = "a.b_end"\nto = "b.a_end"\n'
        '[[connections]]\nfrom = "a.b_end"\nto = "c.a_end"\n'
    )
    with pytest.raises(MorphologyError, match=r"robot\.toml:14: connections\[1\].*'a\.b_end'"):
        load_morphology(_write(tmp_path, text))


def test_disconnected_bodies():
    d = _base()
    d["parts"].append({"name": "lonely", "type": "y1"})
    with pytest.raises(MorphologyError, match=r"disconnected.*'lonely'"):
        parse_morphology(d, "mem.toml")


def test_overlapping_modules():
    d = _base()
    d["parts"].append({"name": "c", "type": "y1"})
    # c sits centred over a's hinge (x in [-26, 26] mm), e over b's hinge side ([0, 52] mm)
    d["connections"].append({"from": "a.b_top", "to": "c.b_bottom"})
    d["parts"].append({"name": "e", "type": "y1"})
    d["connections"].append({"from": "b.a_top", "to": "e.b_bottom"})
    with pytest.raises(MorphologyError, match=r"overlapping modules: part '(c|e)'"):
        parse_morphology(d, "mem.toml")


def test_rotation_off_grid():
    d = _base()
    d["connections"][0]["rotation_deg"] = 45
    with pytest.raises(MorphologyError, match=r"connections\[0\]\.rotation_deg: 45 deg.*90 deg"):
        parse_morphology(d, "mem.toml")


def test_unknown_face_and_part():
    d = _base()
    d["connections"][0]["to"] = "b.c_end"
    with pytest.raises(MorphologyError, match=r"connections\[0\]\.to.*no face 'c_end'"):
        parse_morphology(d, "mem.toml")
    d = _base()
    d["connections"][0]["to"] = "zz.a_end"
    with pytest.raises(MorphologyError, match=r"unknown part 'zz'"):
        parse_morphology(d, "mem.toml")


def test_yaml_file_and_type_overrides(tmp_path):
    text = (
        "name: y\ntypes:\n  y1:\n    mass: 0.06\n    servo: {max_torque: 0.4}\n"
        "parts:\n  - {name: a, type: y1}\n  - {name: b, type: y1}\n"
        "connections:\n  - {from: a.b_end, to: b.a_end, rotation_deg: 90}\n"
    )
    m = load_morphology(_write(tmp_path, text, ".yaml"))
    assert m.part("a").part_type.mass == pytest.approx(0.06)
    assert m.part("a").part_type.servo.max_torque == pytest.approx(0.4)


def test_bad_override_and_unknown_name():
    d = _base()
    d["types"] = {"y1": {"colour": 3}}
    with pytest.raises(MorphologyError, match="invalid parameters"):
        parse_morphology(d, "mem.toml")
    with pytest.raises(MorphologyError, match="unknown morphology 'nobot'"):
        load_morphology("nobot")


def test_inconsistent_loop():
    # a Y1 ring cannot close: four modules at 0 deg in a row never come back
    d = {
        "name": "ring",
        "parts": [{"name": n, "type": "y1"} for n in "abc"],
        "connections": [
            {"from": "a.b_end", "to": "b.a_end"},
            {"from": "b.b_end", "to": "c.a_end"},
            {"from": "c.b_end", "to": "a.a_end"},
        ],
    }
    with pytest.raises(MorphologyError, match="loop inconsistently"):
        parse_morphology(d, "mem.toml")


@settings(max_examples=40, deadline=None)
@given(st.floats(min_value=-720, max_value=720, allow_nan=False))
def test_rotation_grid_property(rot):
    d = _base()
    d["connections"][0]["rotation_deg"] = rot
    on_grid = abs(rot / 90 - round(rot / 90)) <= 1e-9
    if on_grid:
        parse_morphology(d, "mem.toml")
    else:
        with pytest.raises(MorphologyError, match="off the allowed grid"):
            parse_morphology(d, "mem.toml")


def test_yamor_allows_15_degree_grid():
    d = _base()
    for p in d["parts"]:
        p["type"] = "yamor"
    d["connections"][0]["rotation_deg"] = 15
    m = parse_morphology(d, "mem.toml")
    t = m.segment_poses()[("b", "a")]
    # rotation about the connection axis x by 15 deg
    assert math.degrees(math.atan2(t[2, 1], t[1, 1])) == pytest.approx(15.0, abs=1e-9)


def test_package_imports_no_other_project_package():
    root = Path(multibody.__file__).parent
    forbidden = {"oscillators", "cosim", "identification", "hardware"}
    for f in root.rglob("*.py"):
        tree = ast.parse(f.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for n in names:
                assert n.split(".")[0] not in forbidden, f"{f.name} imports {n}"


@pytest.mark.parametrize(
    ("types", "needle"),
    [
        ("[types.y1]\nmass = -0.05", "[types.y1] mass = -0.05 must be > 0 kg"),
        ("[types.y1]\nmass = nan", "[types.y1] mass = nan must be a finite number"),
        ("[types.y1]\nservo_side_fraction = 1.5", "must be below 1"),
        ("[types.y1.servo]\nmax_torque = 0.0", "max_torque = 0.0 must be > 0 N m"),
        ("[types.y1.servo]\nmax_torque = 'strong'", "must be a finite number"),
        ("[types.y1.servo]\nq_min = 2.0", "q_min < q_max"),
        ("[types.y1.servo]\ndamping = -1.0", "damping = -1.0 must be >= 0"),
    ],
)
def test_type_overrides_are_validated_before_exudyn(types, needle):
    text = (
        f'name = "bad"\n{types}\n[[parts]]\nname = "a"\ntype = "y1"\n[[parts]]\nname = "b"\n'
        'type = "y1"\n[[connections]]\nfrom = "a.b_end"\nto = "b.a_end"\n'
    )
    with pytest.raises(MorphologyError) as info:
        parse_morphology(tomllib.loads(text), "bad.toml", text)
    assert needle in str(info.value) and "bad.toml" in str(info.value)
