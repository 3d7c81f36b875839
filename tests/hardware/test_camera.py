"""Camera model, checkerboard corners, calibration and floor pose on rendered images.

The images are rendered through a known camera (``cv2.projectPoints`` of densely sampled
square edges, 4 x 4 supersampled coverage, Gaussian noise) and processed with the real OpenCV
chain (``findChessboardCorners``, ``cornerSubPix``, ``calibrateCamera``, ``solvePnP``).
"""

import json
import math

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hardware.camera import (
    Camera,
    Checkerboard,
    CheckerboardNotFoundError,
    Extrinsics,
    Intrinsics,
    board_floor_points,
    calibrate_intrinsics,
    camera_from_dict,
    camera_to_dict,
    estimate_floor_pose,
    find_corners,
    load_camera,
    render_checkerboard,
    render_floor_board,
    save_camera,
)
from hardware.camera._demo import (
    CALIBRATION_BOARD,
    DEMO_CAMERA,
    DEMO_INTRINSICS,
    FLOOR_BOARD,
    calibration_views,
)
from hardware.errors import ConfigError, VisionError
from hardware.vision import CameraModel

TRUE = DEMO_INTRINSICS  # fx 610, fy 605, cx 322, cy 236 px, k1 -0.12, k2 0.04, p1, p2 ~1e-3


def rotation_error_deg(a: Extrinsics, b: Extrinsics) -> float:
    return math.degrees(np.linalg.norm(cv2.Rodrigues(a.R @ b.R.T)[0]))


def ray_error_px(a: Intrinsics, b: Intrinsics, corners) -> float:
    """Largest angle (in px at focal length ``a.fx``) between the rays of one pixel in two cameras.

    Over a grid inside the convex hull of the corners seen (outside it, a calibration only
    extrapolates its distortion polynomial), after the best common rotation (Kabsch): a
    rotation of every ray is taken up by the pose and changes nothing on the floor.
    """
    hull = cv2.convexHull(np.vstack(corners).astype(np.float32))
    u, v = np.meshgrid(np.linspace(0, 639, 33), np.linspace(0, 479, 25))
    uv = np.column_stack([u.ravel(), v.ravel()])
    uv = uv[[cv2.pointPolygonTest(hull, (float(x), float(y)), False) >= 0 for x, y in uv]]
    ra, rb = (np.column_stack([c.normalize(uv), np.ones(len(uv))]) for c in (a, b))
    ra, rb = (r / np.linalg.norm(r, axis=1, keepdims=True) for r in (ra, rb))
    w, _, vt = np.linalg.svd(rb.T @ ra)
    rot = w @ np.diag([1, 1, np.linalg.det(w @ vt)]) @ vt  # rb ~ ra @ rot.T
    cos = np.clip(np.sum((ra @ rot.T) * rb, axis=1), -1, 1)
    return float(np.max(np.arccos(cos)) * a.fx)


@pytest.fixture(scope="module")
def calibration():
    poses = calibration_views(8, seed=3)
    corners = [
        find_corners(render_checkerboard(TRUE, p, CALIBRATION_BOARD, seed=k), CALIBRATION_BOARD)
        for k, p in enumerate(poses)
    ]
    return poses, corners, calibrate_intrinsics(corners, CALIBRATION_BOARD, (640, 480))


# --- camera model -------------------------------------------------------------------------


def test_overhead_camera_is_the_thesis_pinhole_model():
    cam = Camera.overhead(600.0, 590.0, 320.0, 240.0, 1.5)
    # a floor point 0.5 m along x at 1.5 m depth appears fx * 0.5 / 1.5 = 200 px right of centre
    np.testing.assert_allclose(cam.floor_to_pixel([0.5, -0.3]), [520.0, 240.0 - 118.0])
    np.testing.assert_allclose(cam.pixel_to_floor([520.0, 122.0]), [0.5, -0.3], atol=1e-12)
    # a plane 0.3 m above the floor is at depth 1.2 m
    np.testing.assert_allclose(cam.pixel_to_floor([520.0, 240.0], 0.3), [0.4, 0.0], atol=1e-12)
    assert cam.extrinsics.tilt_deg == pytest.approx(0.0, abs=1e-9)
    assert cam.extrinsics.height_m == pytest.approx(1.5)
    old = CameraModel(600.0, 590.0, 320.0, 240.0, 1.5)
    xy = np.random.default_rng(0).uniform(-0.6, 0.6, (20, 2))
    np.testing.assert_allclose(old.floor_to_pixel(xy), cam.floor_to_pixel(xy), atol=1e-9)


def test_tilted_camera_round_trip_homography_and_horizon():
    cam = DEMO_CAMERA
    assert cam.extrinsics.tilt_deg == pytest.approx(math.degrees(math.atan(0.7)), abs=1e-9)
    assert cam.extrinsics.height_m == pytest.approx(1.0)
    np.testing.assert_allclose(cam.extrinsics.centre_m, [0.2, -0.575, -1.0], atol=1e-12)
    # the optical axis meets the floor at the target, seen at the principal point (distortion
    # is zero there)
    np.testing.assert_allclose(cam.floor_to_pixel([0.2, 0.125]), [322.0, 236.0], atol=1e-9)
    xy = np.random.default_rng(1).uniform([-0.2, -0.1], [0.6, 0.5], (200, 2))
    for height in (0.0, 0.05):
        back = cam.pixel_to_floor(cam.floor_to_pixel(xy, height), height)
        np.testing.assert_allclose(back, xy, atol=1e-9)
    # without distortion, pixel = H [x, y, 1]
    plain = Camera(Intrinsics(610.0, 605.0, 322.0, 236.0), cam.extrinsics)
    h = plain.floor_homography() @ np.column_stack([xy, np.ones(len(xy))]).T
    np.testing.assert_allclose((h[:2] / h[2]).T, plain.floor_to_pixel(xy), atol=1e-9)
    # a pixel at the top of a camera tilted 80 deg sees the sky
    steep = Camera(
        Intrinsics(600.0, 600.0, 320.0, 240.0),
        Extrinsics.looking_at((0, -5.67, -1.0), (0, 0, 0), down=(0, 0, 1)),
    )
    assert steep.extrinsics.tilt_deg == pytest.approx(80.0, abs=0.01)
    assert np.isnan(steep.pixel_to_floor([320.0, 0.0])).all()
    assert np.isfinite(steep.pixel_to_floor([320.0, 470.0])).all()


def test_model_refuses_bad_values():
    with pytest.raises(ConfigError, match="fx, fy > 0"):
        Intrinsics(0.0, 600.0, 320.0, 240.0)
    with pytest.raises(ConfigError, match="finite"):
        Intrinsics(600.0, 600.0, math.nan, 240.0)
    with pytest.raises(ConfigError, match="got 3"):
        Intrinsics(600.0, 600.0, 320.0, 240.0, (0.1, 0.0, 0.0))
    with pytest.raises(ConfigError, match="image_size_px"):
        Intrinsics(600.0, 600.0, 320.0, 240.0, (), (640, 0))
    with pytest.raises(ConfigError, match="rvec must have 3"):
        Extrinsics((0.0, 0.0), (0.0, 0.0, 1.0))
    with pytest.raises(ConfigError, match="in the floor plane"):
        Camera(Intrinsics(600.0, 600.0, 320.0, 240.0), Extrinsics((0, 0, 0), (0, 0, 0)))
    with pytest.raises(ConfigError, match="parallel"):
        Extrinsics.looking_at((0, 0, -1), (0, 0, 0), down=(0, 0, 1))
    with pytest.raises(ConfigError, match="below the camera"):
        DEMO_CAMERA.pixel_to_floor([320.0, 240.0], 1.0)


# --- checkerboard corners -----------------------------------------------------------------


def test_board_geometry_and_parsing():
    board = Checkerboard.parse("9x6", 0.03)
    assert board.pattern_size == (9, 6) and board.oriented
    pts = board.object_points()
    assert pts.shape == (54, 3)
    np.testing.assert_allclose(
        pts[[0, 1, 9, 53]], [[0, 0, 0], [0.03, 0, 0], [0, 0.03, 0], [0.24, 0.15, 0]]
    )
    assert len(board.squares()) == 35  # half of the 10 x 7 squares, rounded up
    assert not Checkerboard(8, 6, 0.03).oriented and not Checkerboard(7, 7, 0.03).oriented
    for bad in ("9", "9x", "axb", "9x6x2", "1x6", "²x6", "٩x6", "9x-6", "99999x6"):
        with pytest.raises(ConfigError, match="9x6|inner corners"):
            Checkerboard.parse(bad, 0.03)
    with pytest.raises(ConfigError, match="square_m"):
        Checkerboard(9, 6, -0.03)


@pytest.mark.parametrize("spin_deg", [0.0, 60.0, 150.0, 180.0, 250.0])
def test_corners_are_sub_pixel_and_in_the_board_order(spin_deg):
    """Whatever way the board is turned, corner k is the same physical corner (oriented board)."""
    board = CALIBRATION_BOARD
    centre = board.object_points().mean(axis=0)
    rot = (
        cv2.Rodrigues(np.array([0.3, -0.2, 0.0]))[0]
        @ cv2.Rodrigues(np.array([0.0, 0.0, math.radians(spin_deg)]))[0]
    )
    pose = Extrinsics.from_matrix(rot, np.array([0.01, -0.01, 0.5]) - rot @ centre)
    image = render_checkerboard(TRUE, pose, board, seed=int(spin_deg))
    found = find_corners(image, board)
    truth, _ = cv2.projectPoints(
        board.object_points(), np.array(pose.rvec), np.array(pose.tvec_m), TRUE.K, TRUE.dist
    )
    err = np.linalg.norm(found - truth.reshape(-1, 2), axis=1)
    # observed over these spins: rms 0.08-0.12 px, max 0.24 px (rendering + cornerSubPix)
    assert np.sqrt(np.mean(err**2)) < 0.15 and err.max() < 0.35


def test_no_board_in_the_image():
    blank = np.full((120, 160, 3), 120, np.uint8)
    with pytest.raises(CheckerboardNotFoundError, match="blank.png: no 9 x 6 checkerboard"):
        find_corners(blank, CALIBRATION_BOARD, "blank.png")
    with pytest.raises(VisionError, match="8-bit"):
        find_corners(blank.astype(float), CALIBRATION_BOARD)


# --- calibration --------------------------------------------------------------------------


def test_calibration_recovers_the_known_intrinsics(calibration):
    poses, corners, result = calibration
    est, report = result.intrinsics, result.report
    # stated tolerances: fx, fy within 0.5 %, cx, cy within 3 px (0.5 % of the width), every
    # ray where the board was seen within 1 px; observed (8 views, seed 3) in docs/camera.md
    assert est.fx == pytest.approx(TRUE.fx, rel=5e-3)
    assert est.fy == pytest.approx(TRUE.fy, rel=5e-3)
    assert abs(est.cx - TRUE.cx) < 3.0 and abs(est.cy - TRUE.cy) < 3.0
    assert ray_error_px(TRUE, est, corners) < 1.0
    assert report.rms_px < 0.15 and len(report.view_errors_px) == 8
    assert max(report.view_errors_px) < 0.2
    assert set(report.std) == {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"}
    assert 0 < report.std["fx"] < 3.0
    for truth, view in zip(poses, result.view_poses, strict=True):
        assert rotation_error_deg(truth, view) < 0.5
        assert np.linalg.norm(np.subtract(truth.tvec_m, view.tvec_m)) < 3e-3
    lines = result.report.lines()
    assert lines[1].startswith("rms reprojection error: ") and len(lines) == 3 + 8


def test_a_model_without_distortion_does_not_fit(calibration):
    """The checks can fail: ignoring the lens distortion bends the focal length.

    The focal length takes up most of the barrel distortion, so the RMS error stays small
    (observed 0.30 px against 0.10 px) while fx is 6.5 % off.
    """
    *_, corners, full = calibration
    plain = calibrate_intrinsics(corners, CALIBRATION_BOARD, (640, 480), distortion_terms=0)
    assert plain.intrinsics.distortion == () and set(plain.report.std) == {"fx", "fy", "cx", "cy"}
    assert plain.report.rms_px > 2 * full.report.rms_px
    assert abs(plain.intrinsics.fx / TRUE.fx - 1) > 0.03


def test_calibration_refuses_bad_input():
    corners = [np.zeros((54, 2))] * 2
    with pytest.raises(ConfigError, match=">= 3 views"):
        calibrate_intrinsics(corners, CALIBRATION_BOARD, (640, 480))
    with pytest.raises(ConfigError, match="view 2: expected 54 finite corners"):
        calibrate_intrinsics(
            [np.zeros((54, 2)), np.zeros((50, 2)), np.zeros((54, 2))], CALIBRATION_BOARD, (640, 480)
        )
    with pytest.raises(ConfigError, match="distortion_terms"):
        calibrate_intrinsics(corners * 2, CALIBRATION_BOARD, (640, 480), distortion_terms=3)


# --- floor pose ---------------------------------------------------------------------------


def test_tilted_pose_from_a_floor_checkerboard(calibration):
    *_, result = calibration
    truth = DEMO_CAMERA.extrinsics
    image = render_floor_board(DEMO_CAMERA, FLOOR_BOARD, (0.0, 0.0), seed=5)
    pixels = find_corners(image, FLOOR_BOARD)
    floor = board_floor_points(FLOOR_BOARD)
    # with the true intrinsics: the pose error comes from the corners alone
    exact = estimate_floor_pose(TRUE, floor, pixels)
    assert rotation_error_deg(exact.camera.extrinsics, truth) < 0.2
    assert np.linalg.norm(exact.camera.extrinsics.centre_m - truth.centre_m) < 3e-3
    # with the calibrated intrinsics (the whole chain): stated 0.5 deg and 5 mm
    posed = estimate_floor_pose(result.intrinsics, floor, pixels)
    ext = posed.camera.extrinsics
    assert rotation_error_deg(ext, truth) < 0.5
    assert np.linalg.norm(np.subtract(ext.tvec_m, truth.tvec_m)) < 5e-3
    assert np.linalg.norm(ext.centre_m - truth.centre_m) < 5e-3
    assert ext.tilt_deg == pytest.approx(truth.tilt_deg, abs=0.5)
    assert posed.rms_px < 0.3 and posed.point_count == 54
    # a board laid elsewhere gives the same camera in the same floor frame
    moved = render_floor_board(DEMO_CAMERA, FLOOR_BOARD, (-0.1, 0.08), seed=6)
    again = estimate_floor_pose(
        TRUE, board_floor_points(FLOOR_BOARD, (-0.1, 0.08)), find_corners(moved, FLOOR_BOARD)
    )
    assert np.linalg.norm(again.camera.extrinsics.centre_m - truth.centre_m) < 3e-3


def test_pose_from_known_floor_points():
    rng = np.random.default_rng(7)
    floor = rng.uniform([-0.2, -0.1], [0.6, 0.4], (6, 2))
    pixels = DEMO_CAMERA.floor_to_pixel(floor) + rng.normal(0.0, 0.1, (6, 2))
    est = estimate_floor_pose(TRUE, floor, pixels)
    assert rotation_error_deg(est.camera.extrinsics, DEMO_CAMERA.extrinsics) < 0.3
    assert np.linalg.norm(est.camera.extrinsics.centre_m - DEMO_CAMERA.extrinsics.centre_m) < 5e-3
    # a floor frame with z up (camera at positive z) works the same
    flipped = floor * [1.0, -1.0]
    up = estimate_floor_pose(TRUE, flipped, pixels)
    assert up.camera.extrinsics.centre_m[2] == pytest.approx(1.0, abs=5e-3)
    np.testing.assert_allclose(up.camera.pixel_to_floor(pixels), flipped, atol=5e-3)
    with pytest.raises(ConfigError, match=">= 4 finite points"):
        estimate_floor_pose(TRUE, floor[:3], pixels[:3])
    line = np.column_stack([np.linspace(0, 1, 5), np.zeros(5)])
    with pytest.raises(ConfigError, match="one line"):
        estimate_floor_pose(TRUE, line, DEMO_CAMERA.floor_to_pixel(line))


# --- camera file --------------------------------------------------------------------------


def test_camera_file_round_trip(tmp_path, calibration):
    *_, result = calibration
    path = tmp_path / "camera.json"
    save_camera(path, camera_to_dict(result.intrinsics, DEMO_CAMERA.extrinsics, result.report))
    intrinsics, extrinsics = load_camera(path)
    assert intrinsics == result.intrinsics and extrinsics == DEMO_CAMERA.extrinsics
    doc = json.loads(path.read_text())
    assert doc["format"] == "loco-cosim camera" and doc["version"] == 1
    assert len(doc["calibration"]["views"]) == 8
    assert [p.name for p in tmp_path.iterdir()] == ["camera.json"]  # no temporary file left
    assert path.stat().st_mode & 0o777 == 0o644
    save_camera(path, camera_to_dict(result.intrinsics))
    assert load_camera(path)[1] is None


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"\xff\xfe{}", "not UTF-8"),
        (b"{", "not JSON"),
        (b"[]", "expected a JSON object"),
        (b'{"format": "x", "version": 1, "intrinsics": {}}', "format/version"),
        (b'{"format": "loco-cosim camera", "version": 1}', r"missing field\(s\) \['intrinsics'\]"),
        (
            b'{"format": "loco-cosim camera", "version": 1, "intrinsics": {}, "extra": 1}',
            "unknown field",
        ),
        (
            b'{"format": "loco-cosim camera", "version": 1, "intrinsics": {"fx_px": NaN, '
            b'"fy_px": 1, "cx_px": 1, "cy_px": 1, "distortion": []}}',
            "NaN is not a valid number",
        ),
        (
            b'{"format": "loco-cosim camera", "version": 1, "intrinsics": {"fx_px": -1, '
            b'"fy_px": 1, "cx_px": 1, "cy_px": 1, "distortion": []}}',
            "fx, fy > 0",
        ),
        (
            b'{"format": "loco-cosim camera", "version": 1, "intrinsics": {"fx_px": 1, '
            b'"fy_px": 1, "cx_px": 1, "cy_px": 1, "distortion": [0, "a"]}}',
            r"distortion\[1\] must be a finite number",
        ),
        (
            b'{"format": "loco-cosim camera", "version": 1, "intrinsics": {"fx_px": 1, '
            b'"fy_px": 1, "cx_px": 1, "cy_px": 1, "distortion": []}, '
            b'"extrinsics": {"rvec_rad": [0, 0, 0], "tvec_m": [0, 0]}}',
            "tvec_m must be a list of 3",
        ),
    ],
)
def test_camera_file_errors_name_the_file_and_field(tmp_path, content, message):
    path = tmp_path / "bad.json"
    path.write_bytes(content)
    with pytest.raises(ConfigError, match=message) as info:
        load_camera(path)
    assert str(path) in str(info.value)


def test_camera_file_not_found_or_a_folder(tmp_path):
    with pytest.raises(ConfigError, match="camera file not found"):
        load_camera(tmp_path / "missing.json")
    with pytest.raises(ConfigError, match="is a folder"):
        load_camera(tmp_path)


finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(max_examples=50, deadline=None)
@given(
    f=st.tuples(st.floats(1.0, 1e4), st.floats(1.0, 1e4)),
    c=st.tuples(finite, finite),
    dist=st.sampled_from([0, 4, 5, 8, 12, 14]).flatmap(
        lambda n: st.lists(st.floats(-2, 2, allow_nan=False), min_size=n, max_size=n)
    ),
    rvec=st.tuples(*[st.floats(-3, 3)] * 3),
    t=st.tuples(finite, finite, st.floats(0.1, 10.0)),
)
def test_camera_document_round_trips_through_json(f, c, dist, rvec, t):
    intrinsics = Intrinsics(*f, *c, tuple(dist), (640, 480))
    extrinsics = Extrinsics(rvec, t)
    doc = json.loads(json.dumps(camera_to_dict(intrinsics, extrinsics)))
    assert camera_from_dict(doc) == (intrinsics, extrinsics)


@settings(max_examples=100, deadline=None)
@given(
    text=st.text(max_size=12)
    | st.from_regex(r"\s*[0-9]{1,3}\s*[xX]\s*[0-9]{1,3}\s*", fullmatch=True)
)
def test_board_parser_accepts_only_columns_x_rows(text):
    try:
        board = Checkerboard.parse(text, 0.03)
    except ConfigError:
        return
    columns, rows = "".join(text.split()).lower().split("x")
    assert (board.columns, board.rows) == (int(columns), int(rows))


def test_corner_order_is_repaired_when_mirrored_or_turned():
    """OpenCV's order may start at another corner; _orient maps every variant to the board's."""
    from hardware.camera._checkerboard import _orient

    board = CALIBRATION_BOARD
    image = render_checkerboard(TRUE, calibration_views(1)[0], board)
    gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    grid = find_corners(image, board).reshape(board.rows, board.columns, 2)
    for variant in (grid[:, ::-1], grid[::-1, ::-1], grid[::-1, :], grid):
        np.testing.assert_array_equal(_orient(variant.copy(), gray, board), grid)
