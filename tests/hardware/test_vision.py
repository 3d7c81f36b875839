"""Marker tracking on images rendered through a known camera (real OpenCV processing)."""

import math

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hardware.errors import ConfigError, MarkerNotFoundError, VisionError
from hardware.vision import (
    SIDE_RATIO,
    CameraModel,
    FloorPose,
    MarkerConfig,
    OpenCVCamera,
    SyntheticCamera,
    distance_travelled,
    find_marker,
)

CAMERA = CameraModel(fx=600.0, fy=600.0, cx=320.0, cy=240.0, height_m=1.5)


def angle_diff(a, b):
    return (a - b + math.pi) % (2 * math.pi) - math.pi


def test_pixel_floor_round_trip_and_the_principal_ray():
    np.testing.assert_allclose(CAMERA.pixel_to_floor([320.0, 240.0]), [0.0, 0.0], atol=1e-12)
    # a floor point 0.5 m along x at 1.5 m depth appears fx * 0.5 / 1.5 = 200 px right of centre
    np.testing.assert_allclose(CAMERA.floor_to_pixel([0.5, 0.0]), [520.0, 240.0])
    xy = np.random.default_rng(0).uniform(-0.6, 0.6, (50, 2))
    np.testing.assert_allclose(CAMERA.pixel_to_floor(CAMERA.floor_to_pixel(xy)), xy, atol=1e-12)


def test_rendered_marker_has_the_specified_triangle():
    scene = SyntheticCamera(CAMERA)
    pts = scene.disc_centres_m(FloorPose(0.1, -0.2, 0.7))
    d = sorted(np.linalg.norm(pts[i] - pts[j]) for i, j in ((0, 1), (1, 2), (0, 2)))
    assert d[2] == pytest.approx(scene.base_m)
    assert d[0] == pytest.approx(scene.base_m * SIDE_RATIO) == d[1]
    np.testing.assert_allclose(pts.mean(axis=0), [0.1, -0.2], atol=1e-15)


@settings(max_examples=25, deadline=None)
@given(
    x=st.floats(-0.5, 0.5),
    y=st.floats(-0.35, 0.35),
    heading=st.floats(-math.pi, math.pi),
    seed=st.integers(0, 1000),
)
def test_pose_recovered_from_rendered_images(x, y, heading, seed):
    scene = SyntheticCamera(CAMERA, seed=seed, pose=FloorPose(x, y, heading))
    detection = find_marker(scene.read())
    pose = CAMERA.floor_pose(detection)
    # 1 px = 2.5 mm on the floor; anti-aliased disc centroids are good to ~0.1 px, and the apex
    # is only ~14 px from the base midpoint, so the heading is good to ~1 deg (200 poses: 1.02)
    assert math.hypot(pose.x_m - x, pose.y_m - y) < 1.5e-3
    assert abs(angle_diff(pose.heading_rad, heading)) < math.radians(2.0)
    assert abs(angle_diff(detection.heading_px_rad, heading)) < math.radians(2.0)


def test_distance_travelled_between_two_frames():
    scene = SyntheticCamera(CAMERA, pose=FloorPose(-0.3, 0.1, 0.2))
    start = CAMERA.floor_pose(find_marker(scene.read()))
    scene.pose = FloorPose(0.25, -0.15, 2.0)
    end = CAMERA.floor_pose(find_marker(scene.read()))
    assert distance_travelled(start, end) == pytest.approx(math.hypot(0.55, 0.25), abs=2e-3)


def test_small_green_clutter_is_ignored_and_other_colours_too():
    scene = SyntheticCamera(CAMERA, pose=FloorPose(0.0, 0.0, 1.0))
    image = scene.read()
    for u, v in ((50, 50), (600, 400), (100, 420)):
        cv2.circle(image, (u, v), 3, (40, 190, 30), -1)  # specks smaller than the discs
    cv2.circle(image, (500, 100), 20, (30, 30, 200), -1)  # a large red blob
    pose = CAMERA.floor_pose(find_marker(image))
    assert math.hypot(pose.x_m, pose.y_m) < 1.5e-3 and abs(pose.heading_rad - 1.0) < 0.03


def test_marker_not_found():
    blank = SyntheticCamera(CAMERA).read()
    blank[:] = 110
    with pytest.raises(MarkerNotFoundError, match="found 0 disc"):
        find_marker(blank)
    wrong = blank.copy()
    for u in (200, 300, 400):  # three discs on a line: no triangle
        cv2.circle(wrong, (u, 240), 8, (40, 190, 30), -1)
    with pytest.raises(MarkerNotFoundError, match="short side / base = 0.500, 0.500"):
        find_marker(wrong)
    equilateral = blank.copy()
    for u, v in ((300, 200), (340, 200), (320, 235)):
        cv2.circle(equilateral, (u, v), 6, (40, 190, 30), -1)
    with pytest.raises(MarkerNotFoundError, match="short side / base|not a triangle"):
        find_marker(equilateral)
    # the same wrong triangle passes with a tolerance that admits it
    assert find_marker(wrong, MarkerConfig(side_ratio_tolerance=0.2)).areas_px[0] > 100


def test_bad_inputs():
    with pytest.raises(VisionError, match="8-bit BGR"):
        find_marker(np.zeros((10, 10), np.uint8))
    with pytest.raises(ConfigError, match="hsv_low"):
        MarkerConfig(hsv_low=(90, 0, 0), hsv_high=(80, 255, 255))
    with pytest.raises(ConfigError, match="height_m"):
        CameraModel(600.0, 600.0, 320.0, 240.0, 0.0)
    with pytest.raises(VisionError, match="no-such-video"):
        OpenCVCamera("/nonexistent/no-such-video.avi")
