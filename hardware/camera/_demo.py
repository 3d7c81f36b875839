"""Demo data for ``python -m hardware.camera synth``: images through a known, tilted camera."""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from pathlib import Path

import cv2
import numpy as np

from hardware.camera._checkerboard import Checkerboard
from hardware.camera._model import Camera, Extrinsics, Intrinsics
from hardware.camera._render import render_checkerboard, render_floor_board
from loco_io import FILE_MODE

DEMO_INTRINSICS = Intrinsics(
    610.0, 605.0, 322.0, 236.0, (-0.12, 0.04, 0.0008, -0.0006, 0.0), (640, 480)
)
CALIBRATION_BOARD = Checkerboard(9, 6, 0.03)
FLOOR_BOARD = Checkerboard(9, 6, 0.05)
# 1.0 m above the floor, 0.7 m behind the board's centre: tilted by atan(0.7) = 35 deg
DEMO_CAMERA = Camera(
    DEMO_INTRINSICS,
    Extrinsics.looking_at((0.2, 0.125 - 0.7, -1.0), (0.2, 0.125, 0.0), down=(0.0, 0.0, 1.0)),
)
DEMO_MARKER = (0.25, 0.1, 0.6)  # x_m, y_m, heading_rad


def calibration_views(
    count: int, board: Checkerboard = CALIBRATION_BOARD, seed: int = 0
) -> list[Extrinsics]:
    """Board -> camera poses for ``count`` calibration views (0.45-0.6 m away, tilted 15-35 deg).

    The board centre moves over the image and the board turns about a horizontal axis in a
    different direction each view, as a person holding the board would do.
    """
    rng = np.random.default_rng(seed)
    centre = board.object_points().mean(axis=0)
    poses = []
    for k in range(count):
        direction = 2 * math.pi * k / count + rng.uniform(-0.3, 0.3)
        tilt = math.radians(rng.uniform(15.0, 35.0))
        axis = np.array([math.cos(direction), math.sin(direction), 0.0]) * tilt
        spin = np.array([0.0, 0.0, rng.uniform(-0.3, 0.3)])
        rot = cv2.Rodrigues(axis)[0] @ cv2.Rodrigues(spin)[0]
        shift = np.array([0.06 * math.sin(direction), -0.04 * math.cos(direction), 0.0])
        position = shift + np.array([0.0, 0.0, rng.uniform(0.45, 0.6)])
        poses.append(Extrinsics.from_matrix(rot, position - rot @ centre))
    return poses


def write_demo(folder: str | Path, views: int, seed: int) -> list[str]:
    """Write calibration views, a floor-board image, a marker image and ``truth.json``.

    The folder must not exist; everything is written to a temporary sibling first and renamed
    at the end, so an interrupted run leaves no half-filled folder.
    """
    from hardware.camera._cli import UsageError
    from hardware.vision import FloorPose, SyntheticCamera

    folder = Path(folder)
    parent = folder.parent if str(folder.parent) else Path(".")
    if folder.exists():
        raise UsageError(f"folder {folder}: exists; give a new folder")
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"folder {folder}: parent {parent} is missing or not writable")
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=parent))
    try:
        for k, pose in enumerate(calibration_views(views, seed=seed)):
            image = render_checkerboard(DEMO_INTRINSICS, pose, CALIBRATION_BOARD, seed=seed + k)
            cv2.imwrite(str(tmp / f"view{k + 1:02d}.png"), image)
        cv2.imwrite(str(tmp / "floor.png"), render_floor_board(DEMO_CAMERA, FLOOR_BOARD, seed=seed))
        w, h = DEMO_INTRINSICS.image_size_px
        scene = SyntheticCamera(DEMO_CAMERA, w, h, seed=seed, pose=FloorPose(*DEMO_MARKER))
        cv2.imwrite(str(tmp / "marker.png"), scene.read())
        truth = {
            "intrinsics": {"fx_px": 610.0, "fy_px": 605.0, "cx_px": 322.0, "cy_px": 236.0},
            "distortion": list(DEMO_INTRINSICS.distortion),
            "extrinsics": {
                "rvec_rad": list(DEMO_CAMERA.extrinsics.rvec),
                "tvec_m": list(DEMO_CAMERA.extrinsics.tvec_m),
                "tilt_deg": DEMO_CAMERA.extrinsics.tilt_deg,
            },
            "marker": dict(zip(("x_m", "y_m", "heading_rad"), DEMO_MARKER, strict=True)),
            "calibration_board": "9x6, 0.03 m squares",
            "floor_board": "9x6, 0.05 m squares, origin 0,0",
        }
        (tmp / "truth.json").write_text(json.dumps(truth, indent=2) + "\n")
        for written in tmp.iterdir():  # the one mode of every output file, whatever the umask
            os.chmod(written, FILE_MODE)
        os.chmod(tmp, 0o755)
        os.replace(tmp, folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return [f"wrote {views} views, floor.png, marker.png and truth.json to {folder}"]
