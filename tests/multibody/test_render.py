"""Headless rendering: recorded poses, GIF / PNG frames, the command line, the shared writer."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from multibody import (
    Recording,
    RenderSettings,
    SettingsError,
    SineGait,
    build_robot,
    load_morphology,
    render_clip,
    save_animation,
)
from multibody.render import main, parse_duration

SMALL = RenderSettings(fps=10, width=160, height=120)


def test_recording_follows_the_bodies():
    sim = build_robot(load_morphology("minibot"))
    rec = Recording(sim)
    rec.capture(sim)
    v0 = np.vstack(rec.block_vertices(0))
    # 2 modules x 2 halves, 8 vertices each; standing on the ground
    assert v0.shape == (32, 3)
    assert v0[:, 2].min() == pytest.approx(0.0, abs=1e-4)
    assert v0[:, 2].max() == pytest.approx(0.052, abs=1e-4)
    sim.set_targets([0.0, 0.6])
    sim.advance(0.5)
    rec.capture(sim)
    v1 = rec.block_vertices(1)
    # blocks stay rigid, and the tail's two halves are bent by the measured hinge angle
    for a, b in zip(rec.block_vertices(0), v1, strict=True):
        np.testing.assert_allclose(
            np.linalg.norm(b - b[0], axis=1), np.linalg.norm(a - a[0], axis=1)
        )
    ex_a, ex_b = v1[2][4] - v1[2][0], v1[3][4] - v1[3][0]  # x edges of tail.a and tail.b
    cos = ex_a @ ex_b / np.linalg.norm(ex_a) / np.linalg.norm(ex_b)
    assert np.arccos(cos) == pytest.approx(abs(sim.joint_positions()[1]), abs=1e-6)
    assert abs(sim.joint_positions()[1] - 0.6) < 0.05
    # poses agree with the simulator's own marker point
    assert len(rec) == 2 and rec.times[1] == pytest.approx(0.5)
    np.testing.assert_allclose(rec.markers[1], sim.read_sensors().marker_position)


def test_render_clip_writes_a_gif_of_the_motion(tmp_path):
    gait = SineGait((0.7, 0.7), (0.0, 2.0))
    out = tmp_path / "clip.gif"
    rec = render_clip(load_morphology("minibot"), out, 0.5, gait, render=SMALL)
    assert len(rec) == 6  # t = 0, 0.1, ..., 0.5 s
    im = Image.open(out)
    assert im.n_frames == 6 and im.size == (160, 120)
    im.seek(0)
    first = np.asarray(im.convert("RGB"), dtype=float)
    im.seek(5)
    last = np.asarray(im.convert("RGB"), dtype=float)
    assert np.abs(first - last).mean() > 0.5  # the robot moved between the frames
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_png_frames_and_bad_outputs(tmp_path):
    rec = render_clip(load_morphology("minibot"), tmp_path / "frames", 0.2, render=SMALL)
    files = sorted((tmp_path / "frames").glob("frame_*.png"))
    assert len(files) == len(rec) == 3
    with pytest.raises(SettingsError, match=r"unknown clip type '\.avi'"):
        rec.save(tmp_path / "clip.avi", SMALL)
    with pytest.raises(SettingsError, match="fps"):
        RenderSettings(fps=0)
    with pytest.raises(SettingsError, match="whole number of macro steps"):
        render_clip(
            load_morphology("minibot"), tmp_path / "x.gif", 0.1, render=RenderSettings(fps=30)
        )
    with pytest.raises(SettingsError, match="no frames"):
        Recording(build_robot(load_morphology("minibot"))).save(tmp_path / "e.gif")


def test_save_animation_serves_any_figure(tmp_path):
    fig = Figure(figsize=(1, 1), dpi=50)
    ax = fig.add_subplot()
    (line,) = ax.plot([], [])
    ax.set(xlim=(0, 3), ylim=(0, 3))
    path = save_animation(fig, lambda k: line.set_data([0, k], [0, k]), 4, tmp_path / "a.gif", 5)
    assert Image.open(path).n_frames == 4


def test_command_line_renders_a_clip(tmp_path, capsys):
    out = tmp_path / "ybot"
    assert main(["ybot", "--duration", "0.1s", "--fps", "10", "--still", "-o", str(out)]) == 0
    assert len(list(out.glob("frame_*.png"))) == 2
    assert "2 frames of ybot" in capsys.readouterr().out
    assert main(["nobot", "-o", str(tmp_path / "n.gif")]) == 2
    assert "unknown morphology 'nobot'" in capsys.readouterr().err


@pytest.mark.parametrize(("text", "value"), [("3s", 3.0), ("2.5s", 2.5), ("500ms", 0.5)])
def test_parse_duration(text, value):
    assert parse_duration(text) == pytest.approx(value)


def test_parse_duration_rejects_nonsense():
    with pytest.raises(SettingsError, match="'three'"):
        parse_duration("three")
    with pytest.raises(SettingsError, match="negative"):
        parse_duration("-1s")
    with pytest.raises(SettingsError, match="> 0"):
        parse_duration("0s")
    with pytest.raises(SettingsError, match="accepted forms"):
        parse_duration("2.5")  # a bare number: the unit is required, as in every CLI
