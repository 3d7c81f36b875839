"""Intrinsic calibration from checkerboard views; the floor pose of a calibrated camera."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from hardware.camera._checkerboard import Checkerboard
from hardware.camera._model import Camera, Extrinsics, Intrinsics
from hardware.errors import ConfigError, VisionError

MIN_VIEWS = 3
# distortion terms estimated -> calibrateCamera flags that fix the others at zero
DISTORTION_MODELS = {
    0: cv2.CALIB_FIX_K1 | cv2.CALIB_FIX_K2 | cv2.CALIB_FIX_K3 | cv2.CALIB_ZERO_TANGENT_DIST,
    2: cv2.CALIB_FIX_K3 | cv2.CALIB_ZERO_TANGENT_DIST,
    4: cv2.CALIB_FIX_K3,
    5: 0,
}
INTRINSIC_NAMES = ("fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3")


@dataclass(frozen=True)
class CalibrationReport:
    """How well the calibration fits its views.

    Attributes
    ----------
    rms_px : float
        RMS reprojection error over every corner of every view (px).
    view_errors_px : tuple of float
        RMS reprojection error of each view (px).
    view_names : tuple of str
        Name (file) of each view.
    std : dict of str to float
        Standard deviation of each estimated intrinsic (``fx`` .. ``k3``; px for the first
        four), from OpenCV's covariance estimate; fixed terms are left out.
    board : Checkerboard
        The target.
    distortion_terms : int
        Distortion coefficients estimated (0, 2, 4 or 5).
    """

    rms_px: float
    view_errors_px: tuple[float, ...]
    view_names: tuple[str, ...]
    std: dict[str, float]
    board: Checkerboard
    distortion_terms: int

    def lines(self) -> list[str]:
        """Human-readable summary, one string per line."""
        b = self.board
        out = [
            f"views: {len(self.view_names)}, board {b.columns} x {b.rows} inner corners, "
            f"{b.square_m * 1e3:g} mm squares, {self.distortion_terms} distortion terms",
            f"rms reprojection error: {self.rms_px:.4f} px",
            "view  error_px  image",
        ]
        width = len(str(len(self.view_names)))
        for k, (name, err) in enumerate(zip(self.view_names, self.view_errors_px, strict=True)):
            out.append(f"{k + 1:>{width}}     {err:.4f}    {name}")
        return out


@dataclass(frozen=True)
class IntrinsicCalibration:
    """Result of :func:`calibrate_intrinsics`.

    Attributes
    ----------
    intrinsics : Intrinsics
        The estimate.
    report : CalibrationReport
        Errors and uncertainties.
    view_poses : tuple of Extrinsics
        Board -> camera pose of each view.
    """

    intrinsics: Intrinsics
    report: CalibrationReport
    view_poses: tuple[Extrinsics, ...]


def calibrate_intrinsics(
    corners: Sequence[ArrayLike],
    board: Checkerboard,
    image_size_px: tuple[int, int],
    names: Sequence[str] | None = None,
    distortion_terms: int = 5,
) -> IntrinsicCalibration:
    """Intrinsics and distortion from the board's corners in several views (``calibrateCamera``).

    Parameters
    ----------
    corners : sequence of array_like
        Per view, the (N, 2) inner corners (px) in the board's order (:func:`find_corners`).
    board : Checkerboard
        The target (its square size sets the scale of the view poses).
    image_size_px : tuple of int
        ``(width, height)`` (px).
    names : sequence of str, optional
        View names for the report (default ``view 1``, ...).
    distortion_terms : int
        0 (none), 2 (k1, k2), 4 (k1, k2, p1, p2) or 5 (+ k3, OpenCV's default).

    Raises
    ------
    ConfigError
        Fewer than 3 views, corner arrays of the wrong shape or a bad ``distortion_terms``.
    """
    if distortion_terms not in DISTORTION_MODELS:
        raise ConfigError(
            f"distortion_terms must be one of {sorted(DISTORTION_MODELS)}, got {distortion_terms}"
        )
    if names is None:
        names = [f"view {k + 1}" for k in range(len(corners))]
    names = tuple(names)
    if len(corners) < MIN_VIEWS or len(names) != len(corners):
        raise ConfigError(
            f"calibration needs >= {MIN_VIEWS} views with one name each, got {len(corners)} "
            f"views and {len(names)} names"
        )
    obj = board.object_points().astype(np.float32)
    img = []
    for name, c in zip(names, corners, strict=True):
        c = np.asarray(c, dtype=np.float32).reshape(-1, 2)
        if c.shape[0] != obj.shape[0] or not np.isfinite(c).all():
            raise ConfigError(f"{name}: expected {obj.shape[0]} finite corners, got {c.shape}")
        img.append(c.reshape(-1, 1, 2))
    criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-12)
    rms, K, dist, rvecs, tvecs, std_in, _, per_view = cv2.calibrateCameraExtended(
        [obj] * len(img), img, tuple(image_size_px), None, None,
        flags=DISTORTION_MODELS[distortion_terms], criteria=criteria,
    )  # fmt: skip
    dist = dist.ravel()[: 5 if distortion_terms else 0]
    intrinsics = Intrinsics(
        float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]),
        tuple(dist), tuple(int(s) for s in image_size_px),
    )  # fmt: skip
    estimated = ["fx", "fy", "cx", "cy", *_DIST_ESTIMATED[distortion_terms]]
    std = {n: float(std_in.ravel()[INTRINSIC_NAMES.index(n)]) for n in estimated}
    report = CalibrationReport(
        float(rms), tuple(float(e) for e in per_view.ravel()), names, std, board, distortion_terms
    )
    pairs = zip(rvecs, tvecs, strict=True)
    poses = tuple(Extrinsics(tuple(r.ravel()), tuple(t.ravel())) for r, t in pairs)
    return IntrinsicCalibration(intrinsics, report, poses)


_DIST_ESTIMATED = {n: ["k1", "k2", "p1", "p2", "k3"][: n] for n in DISTORTION_MODELS}


@dataclass(frozen=True)
class PoseEstimate:
    """Result of :func:`estimate_floor_pose`.

    Attributes
    ----------
    camera : Camera
        The posed camera (floor frame = the points' frame).
    rms_px : float
        RMS reprojection error of the floor points (px).
    point_count : int
        Floor points used.
    """

    camera: Camera
    rms_px: float
    point_count: int

    def lines(self) -> list[str]:
        """Human-readable summary, one string per line."""
        ext = self.camera.extrinsics
        c = ext.centre_m
        return [
            f"floor points: {self.point_count}, rms reprojection error: {self.rms_px:.4f} px",
            f"camera centre: ({c[0]:.4f}, {c[1]:.4f}, {c[2]:.4f}) m, height {ext.height_m:.4f} m, "
            f"tilt {ext.tilt_deg:.2f} deg",
        ]


def estimate_floor_pose(
    intrinsics: Intrinsics, floor_xy_m: ArrayLike, pixels: ArrayLike
) -> PoseEstimate:
    """Camera pose over the floor from floor points and their pixels (``solvePnP``).

    IPPE (planar pose, the better of its two solutions) refined by Levenberg-Marquardt
    (``solvePnPRefineLM``) on the distorted pixels.

    Parameters
    ----------
    intrinsics : Intrinsics
        Calibrated intrinsics.
    floor_xy_m : array_like
        (N, 2) floor coordinates (m), N >= 4, not all on one line.
    pixels : array_like
        (N, 2) pixels (px) where they appear.

    Raises
    ------
    ConfigError
        Too few, non-finite or collinear points.
    VisionError
        OpenCV finds no pose.
    """
    xy = np.ascontiguousarray(floor_xy_m, dtype=float)  # OpenCV needs contiguous rows
    uv = np.ascontiguousarray(pixels, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2 or uv.shape != xy.shape:
        raise ConfigError(f"floor points {xy.shape} and pixels {uv.shape} must both be (N, 2)")
    if len(xy) < 4 or not (np.isfinite(xy).all() and np.isfinite(uv).all()):
        raise ConfigError(f"the floor pose needs >= 4 finite points, got {len(xy)}")
    spread = np.linalg.svd(xy - xy.mean(axis=0), compute_uv=False)
    if not spread[1] > 1e-6 * max(spread[0], 1e-12):
        raise ConfigError("the floor points lie on one line; the pose needs them spread in 2-D")
    obj = np.column_stack([xy, np.zeros(len(xy))])
    K, dist = intrinsics.K, intrinsics.dist
    ok, rvec, tvec = cv2.solvePnP(obj, uv, K, dist, flags=cv2.SOLVEPNP_IPPE)
    if not ok:
        raise VisionError("solvePnP found no camera pose for the floor points")
    rvec, tvec = cv2.solvePnPRefineLM(obj, uv, K, dist, rvec, tvec)
    proj, _ = cv2.projectPoints(obj, rvec, tvec, K, dist)
    rms = math.sqrt(float(np.mean(np.sum((proj.reshape(-1, 2) - uv) ** 2, axis=1))))
    camera = Camera(intrinsics, Extrinsics(tuple(rvec.ravel()), tuple(tvec.ravel())))
    return PoseEstimate(camera, rms, len(xy))


def board_floor_points(
    board: Checkerboard, origin_m: tuple[float, float] = (0.0, 0.0)
) -> NDArray[np.float64]:
    """Floor coordinates (N, 2) (m) of ``board``'s inner corners, its origin at ``origin_m``.

    The board lies with its axes along the floor's.
    """
    return board.object_points()[:, :2] + np.asarray(origin_m, dtype=float)
