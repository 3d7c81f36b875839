"""The marker seen by a tilted, distorting camera (rendered through the known camera)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hardware.camera._demo import DEMO_CAMERA
from hardware.errors import MarkerNotFoundError
from hardware.vision import FloorPose, SyntheticCamera, find_marker, floor_pose, locate_marker

CAMERA = DEMO_CAMERA  # 1.0 m above the floor, tilted 35 deg, k1 = -0.12; about 2-3 mm per pixel


def angle_diff(a, b):
    return (a - b + math.pi) % (2 * math.pi) - math.pi


@settings(max_examples=25, deadline=None)
@given(
    x=st.floats(-0.05, 0.45),
    y=st.floats(-0.05, 0.3),
    heading=st.floats(-math.pi, math.pi),
    plane_height=st.sampled_from([0.0, 0.05]),
    seed=st.integers(0, 1000),
)
def test_pose_on_the_floor_from_a_tilted_camera(x, y, heading, plane_height, seed):
    scene = SyntheticCamera(
        CAMERA, seed=seed, pose=FloorPose(x, y, heading), plane_height_m=plane_height
    )
    pose = locate_marker(scene.read(), CAMERA, plane_height_m=plane_height)
    # stated 1.5 mm and 2 deg; observed over 200 random poses: 0.32 mm and 0.86 deg
    assert math.hypot(pose.x_m - x, pose.y_m - y) < 1.5e-3
    assert abs(angle_diff(pose.heading_rad, heading)) < math.radians(2.0)


def test_the_triangle_is_checked_on_the_floor():
    """Perspective makes the image triangle fail the marker's shape; the floor one passes."""
    # foreshortening squeezes one short side: image ratios 0.52 and 0.61 against 0.577 +- 10 %
    truth = FloorPose(0.2, 0.1, math.radians(-120.0))
    image = SyntheticCamera(CAMERA, pose=truth).read()
    with pytest.raises(MarkerNotFoundError, match="short side / base"):
        find_marker(image)
    detection = find_marker(image, camera=CAMERA)
    pose = floor_pose(detection, CAMERA)
    assert math.hypot(pose.x_m - 0.2, pose.y_m - 0.1) < 1.5e-3
    assert abs(angle_diff(pose.heading_rad, truth.heading_rad)) < math.radians(2.0)


def test_marker_height_parallax():
    """A marker 5 cm up located as if on the floor is off by the parallax (P - C) h / (H - h)."""
    h = 0.05
    truth = np.array([0.35, 0.2])
    image = SyntheticCamera(CAMERA, pose=FloorPose(*truth, 1.0), plane_height_m=h).read()
    flat = locate_marker(image, CAMERA)  # wrongly on the floor
    centre = CAMERA.extrinsics.centre_m
    height = CAMERA.extrinsics.height_m
    expected = truth + (truth - centre[:2]) * h / (height - h)
    assert np.hypot(flat.x_m - expected[0], flat.y_m - expected[1]) < 1e-3
    assert np.hypot(flat.x_m - truth[0], flat.y_m - truth[1]) > 0.03  # the parallax is large
    right = locate_marker(image, CAMERA, plane_height_m=h)
    assert np.hypot(right.x_m - truth[0], right.y_m - truth[1]) < 1.5e-3


def test_marker_outside_the_view():
    scene = SyntheticCamera(CAMERA, pose=FloorPose(3.0, 0.1, 0.0))
    with pytest.raises(MarkerNotFoundError, match="found 0 disc"):
        locate_marker(scene.read(), CAMERA)
