"""Camera calibration and pose: checkerboard intrinsics, tilted cameras, pixel <-> floor.

- :class:`Intrinsics`, :class:`Extrinsics`, :class:`Camera`: a pinhole camera with OpenCV's
  distortion model posed over the floor plane; :meth:`Camera.pixel_to_floor` and
  :meth:`Camera.floor_to_pixel` work for any pose (straight down: :meth:`Camera.overhead`).
- :class:`Checkerboard`, :func:`find_corners`: the target and its sub-pixel corners
  (``cv2.findChessboardCorners`` + ``cv2.cornerSubPix``).
- :func:`calibrate_intrinsics`: intrinsics and distortion from several views
  (``cv2.calibrateCamera``) with a report (RMS and per-view reprojection error).
- :func:`estimate_floor_pose`: the camera's pose from floor points or a checkerboard on the
  floor (``cv2.solvePnP``).
- :func:`camera_to_dict`, :func:`save_camera`, :func:`load_camera`,
  :func:`load_camera_document`, :func:`camera_from_dict`: the JSON camera file.
- :func:`render_checkerboard`, :func:`render_floor_board`: synthetic images through a known
  camera.

Command line: ``python -m hardware.camera {calibrate,pose,locate,synth} --help``. The marker
tracker (:mod:`hardware.vision`) takes any :class:`Camera`. See ``docs/camera.md``.
"""

from hardware.camera._calibrate import (
    CalibrationReport,
    IntrinsicCalibration,
    PoseEstimate,
    board_floor_points,
    calibrate_intrinsics,
    estimate_floor_pose,
)
from hardware.camera._checkerboard import Checkerboard, CheckerboardNotFoundError, find_corners
from hardware.camera._file import (
    camera_from_dict,
    camera_to_dict,
    load_camera,
    load_camera_document,
    save_camera,
)
from hardware.camera._model import Camera, Extrinsics, Intrinsics
from hardware.camera._render import fill_polygons, render_checkerboard, render_floor_board

__all__ = [
    "CalibrationReport",
    "Camera",
    "Checkerboard",
    "CheckerboardNotFoundError",
    "Extrinsics",
    "IntrinsicCalibration",
    "Intrinsics",
    "PoseEstimate",
    "board_floor_points",
    "calibrate_intrinsics",
    "camera_from_dict",
    "camera_to_dict",
    "estimate_floor_pose",
    "fill_polygons",
    "find_corners",
    "load_camera",
    "load_camera_document",
    "render_checkerboard",
    "render_floor_board",
    "save_camera",
]
