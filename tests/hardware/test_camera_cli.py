"""``python -m hardware.camera`` in a subprocess: the whole chain on rendered images, bad input."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args, cwd):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "hardware.camera", *map(str, args)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """Demo images (8 views, a floor board, a marker) and a calibrated, posed camera."""
    root = tmp_path_factory.mktemp("camera")
    done = run("synth", "demo", cwd=root)
    assert done.returncode == 0, done.stderr
    views = sorted(str(p.relative_to(root)) for p in (root / "demo").glob("view*.png"))
    cal = run("calibrate", *views, "--board", "9x6", "--square", "0.03", "-o", "cam.json", cwd=root)
    assert cal.returncode == 0, cal.stderr
    pose = run(
        "pose", "cam.json", "--image", "demo/floor.png", "--board", "9x6", "--square", "0.05",
        "-o", "posed.json", cwd=root,
    )  # fmt: skip
    assert pose.returncode == 0, pose.stderr
    return root, cal.stdout, pose.stdout


def test_the_chain_recovers_the_known_camera_and_marker(demo):
    root, cal_out, pose_out = demo
    truth = json.loads((root / "demo" / "truth.json").read_text())
    cam = json.loads((root / "posed.json").read_text())
    for k in ("fx_px", "fy_px"):
        assert cam["intrinsics"][k] == pytest.approx(truth["intrinsics"][k], rel=5e-3)
    for k in ("cx_px", "cy_px"):
        assert cam["intrinsics"][k] == pytest.approx(truth["intrinsics"][k], abs=3.0)
    assert cam["pose"]["tilt_deg"] == pytest.approx(truth["extrinsics"]["tilt_deg"], abs=0.5)
    assert cam["pose"]["centre_m"] == pytest.approx([0.2, -0.575, -1.0], abs=5e-3)
    calibrated = json.loads((root / "cam.json").read_text())
    assert calibrated["extrinsics"] is None and len(calibrated["calibration"]["views"]) == 8
    assert cam["calibration"] == calibrated["calibration"]  # the report travels with the camera
    assert "rms reprojection error:" in cal_out and "demo/view08.png" in cal_out
    assert "tilt 35.0" in pose_out or "tilt 34.9" in pose_out
    located = run("locate", "posed.json", "demo/marker.png", cwd=root)
    assert located.returncode == 0, located.stderr
    header, row = located.stdout.splitlines()
    assert header == "x_m,y_m,heading_deg,image"
    x, y, heading = map(float, row.split(",")[:3])
    marker = truth["marker"]
    # stated 3 mm and 2 deg through the whole chain (observed 0.06 mm and 0.4 deg)
    assert math.hypot(x - marker["x_m"], y - marker["y_m"]) < 3e-3
    assert abs(heading - math.degrees(marker["heading_rad"])) < 2.0


def test_pose_from_points_and_overhead(demo, tmp_path):
    root, _, _ = demo
    sys.path.insert(0, str(ROOT))
    from hardware.camera._demo import DEMO_CAMERA

    floor = [(-0.1, -0.05), (0.5, -0.05), (0.5, 0.3), (-0.1, 0.3), (0.2, 0.1)]
    rows = ["u_px,v_px,x_m,y_m"]
    for xy in floor:
        u, v = DEMO_CAMERA.floor_to_pixel(xy)
        rows.append(f"{u},{v},{xy[0]},{xy[1]}")
    (tmp_path / "points.csv").write_text("\n".join(rows) + "\n")
    done = run("pose", root / "cam.json", "--points", "points.csv", "-o", "p.json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "p.json").read_text())["pose"]["tilt_deg"] == pytest.approx(
        35.0, abs=0.5
    )
    done = run("pose", root / "cam.json", "--overhead", "1.5", "-o", "o.json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "o.json").read_text())["extrinsics"]["tvec_m"] == [0, 0, 1.5]


def test_help_on_every_command(tmp_path):
    for args in ((), ("calibrate",), ("pose",), ("locate",), ("synth",)):
        done = run(*args, "--help", cwd=tmp_path)
        assert done.returncode == 0 and "usage: python -m hardware.camera" in done.stdout


BAD = [
    # (arguments, text the one-line message must contain)
    (
        ["calibrate", "missing.png", "--board", "9x6", "--square", "0.03", "-o", "o.json"],
        "image missing.png: file not found",
    ),
    (
        ["calibrate", "sub", "--board", "9x6", "--square", "0.03", "-o", "o.json"],
        "image sub: is a folder",
    ),
    (
        ["calibrate", "text.png", "--board", "9x6", "--square", "0.03", "-o", "o.json"],
        "image text.png: not an image format",
    ),
    (["calibrate", "{v1}", "--board", "9by6", "--square", "0.03", "-o", "o.json"], "'9by6'"),
    (
        ["calibrate", "{v1}", "--board", "9x6", "--square", "nan", "-o", "o.json"],
        "--square 'nan' must be a finite number > 0",
    ),
    (["calibrate", "{v1}", "--board", "9x6", "--square", "-0.03", "-o", "o.json"], "'-0.03'"),
    (
        ["calibrate", "{v1}", "--board", "9x6", "--square", "0.03", "-o", "nowhere/o.json"],
        "folder nowhere does not exist",
    ),
    (
        ["calibrate", "{v1}", "--board", "9x6", "--square", "0.03", "-o", "sub"],
        "output sub: is a folder",
    ),
    (
        ["calibrate", "{v1}", "blank.png", "--board", "9x6", "--square", "0.03", "-o", "o.json"],
        "blank.png: no 9 x 6 checkerboard",
    ),
    (
        ["calibrate", "{v1}", "{v2}", "--board", "9x6", "--square", "0.03", "-o", "o.json"],
        "needs >= 3 images",
    ),
    (
        ["calibrate", "{v1}", "small.png", "--board", "9x6", "--square", "0.03", "-o", "o.json"],
        "image small.png: size differs",
    ),
    (["calibrate", "{v1}", "--board", "9x6", "--square", "0.03"], "-o/--output"),
    (
        [
            "calibrate",
            "{v1}",
            "--board",
            "9x6",
            "--square",
            "0.03",
            "-o",
            "o.json",
            "--distortion",
            "3",
        ],
        "invalid choice: 3",
    ),
    (["pose", "latin1.json", "--overhead", "1", "-o", "o.json"], "latin1.json: not UTF-8"),
    (
        [
            "pose",
            "{cam}",
            "--image",
            "{floor}",
            "--board",
            "8x6",
            "--square",
            "0.05",
            "-o",
            "o.json",
        ],
        "--board 8x6: a floor board needs one odd and one even",
    ),
    (
        [
            "pose",
            "{cam}",
            "--image",
            "{floor}",
            "--board",
            "9x6",
            "--square",
            "0.05",
            "--origin",
            "1,x",
            "-o",
            "o.json",
        ],
        "--origin 'x' is not a number",
    ),
    (["pose", "{cam}", "--points", "bad.csv", "-o", "o.json"], "points bad.csv line 3: 'abc'"),
    (["pose", "{cam}", "--overhead", "-1", "-o", "o.json"], "--overhead '-1'"),
    (["locate", "{cam}", "{marker}"], "has no floor pose; run `pose` first"),
    (
        ["locate", "{posed}", "{marker}", "--marker-height", "2"],
        "--marker-height '2' must be below",
    ),
    (["locate", "{posed}", "blank.png"], "image blank.png: found 0 disc"),
    (["synth", "sub"], "folder sub: exists"),
    (["synth", "new", "--views", "0"], "--views '0' must be >= 3"),
]


@pytest.mark.parametrize(("args", "message"), BAD, ids=[f"{a[0]}-{m[:24]}" for a, m in BAD])
def test_bad_input_is_one_line_exit_2_and_no_output(demo, tmp_path, args, message):
    import cv2
    import numpy as np

    root, _, _ = demo
    (tmp_path / "sub").mkdir()
    (tmp_path / "text.png").write_text("not an image\n")
    (tmp_path / "latin1.json").write_bytes('{"format": "caméra"}'.encode("latin-1"))
    (tmp_path / "bad.csv").write_text("u_px,v_px,x_m,y_m\n1,2,3,4\n1,2,abc,4\n")
    cv2.imwrite(str(tmp_path / "blank.png"), np.full((480, 640, 3), 120, np.uint8))
    cv2.imwrite(str(tmp_path / "small.png"), np.full((240, 320, 3), 120, np.uint8))
    places = {
        "v1": root / "demo" / "view01.png",
        "v2": root / "demo" / "view02.png",
        "cam": root / "cam.json",
        "posed": root / "posed.json",
        "floor": root / "demo" / "floor.png",
        "marker": root / "demo" / "marker.png",
    }
    before = sorted(p.name for p in tmp_path.iterdir())
    done = run(*(a.format(**places) for a in args), cwd=tmp_path)
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and "error: " in lines[0] and "Traceback" not in done.stderr
    assert message in lines[0]
    assert done.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written, no temp file


def test_skip_undetected_lists_the_images_left_out(demo, tmp_path):
    import cv2
    import numpy as np

    root, _, _ = demo
    cv2.imwrite(str(tmp_path / "blank.png"), np.full((480, 640, 3), 120, np.uint8))
    views = [root / "demo" / f"view0{k}.png" for k in (1, 2, 3)]
    args = ["calibrate", *views, "blank.png", "--board", "9x6", "--square", "0.03"]
    done = run(*args, "--skip-undetected", "-o", "c.json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == "skipped (no board found): blank.png"
    assert len(json.loads((tmp_path / "c.json").read_text())["calibration"]["views"]) == 3
