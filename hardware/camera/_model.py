"""Pinhole camera with OpenCV distortion, posed over the floor plane."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from hardware.errors import ConfigError

DISTORTION_LENGTHS = (0, 4, 5, 8, 12, 14)  # the lengths OpenCV accepts
# cv2.undistortPoints runs 5 fixed iterations by default; iterate to convergence instead
_UNDISTORT_CRITERIA = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-10)


def _finite(name: str, values: tuple[float, ...]) -> None:
    if not all(math.isfinite(v) for v in values):
        raise ConfigError(f"{name} must be finite numbers, got {values}")


@dataclass(frozen=True)
class Intrinsics:
    """Intrinsic parameters of a pinhole camera with OpenCV's distortion model.

    Parameters
    ----------
    fx, fy : float
        Focal lengths (px), > 0.
    cx, cy : float
        Principal point (px; the centre of the top-left pixel is (0, 0)).
    distortion : tuple of float
        OpenCV coefficients ``(k1, k2, p1, p2[, k3[, k4, k5, k6[, s1..s4[, tx, ty]]]])``
        (dimensionless) of length 0, 4, 5, 8, 12 or 14; empty = no distortion.
    image_size_px : tuple of int, optional
        ``(width, height)`` (px) of the images the parameters belong to.
    """

    fx: float
    fy: float
    cx: float
    cy: float
    distortion: tuple[float, ...] = ()
    image_size_px: tuple[int, int] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "distortion", tuple(float(d) for d in self.distortion))
        _finite("Intrinsics fx, fy, cx, cy", (self.fx, self.fy, self.cx, self.cy))
        if not (self.fx > 0 and self.fy > 0):
            raise ConfigError(f"Intrinsics need fx, fy > 0 px, got {self.fx}, {self.fy}")
        if len(self.distortion) not in DISTORTION_LENGTHS:
            raise ConfigError(
                f"Intrinsics.distortion must have {', '.join(map(str, DISTORTION_LENGTHS))} "
                f"coefficients, got {len(self.distortion)}"
            )
        _finite("Intrinsics.distortion", self.distortion)
        if self.image_size_px is not None:
            size = tuple(self.image_size_px)
            if len(size) != 2 or not all(isinstance(s, int) and s > 0 for s in size):
                raise ConfigError(
                    f"Intrinsics.image_size_px must be (width, height) > 0 px, got {size}"
                )
            object.__setattr__(self, "image_size_px", size)

    @property
    def K(self) -> NDArray[np.float64]:  # noqa: N802 - the usual name of the intrinsic matrix
        """Intrinsic matrix (px)."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def dist(self) -> NDArray[np.float64]:
        """Distortion coefficients as OpenCV takes them (an empty array for none)."""
        return np.array(self.distortion, dtype=float)

    def normalize(self, uv: ArrayLike) -> NDArray[np.float64]:
        """Undistorted normalised coordinates ``(x / z, y / z)`` (..., 2) of pixels ``uv`` (px)."""
        uv = np.asarray(uv, dtype=float)
        flat = uv.reshape(-1, 1, 2)
        if not self.distortion:
            out = (flat - [self.cx, self.cy]) / [self.fx, self.fy]
        else:
            out = cv2.undistortPoints(flat, self.K, self.dist, criteria=_UNDISTORT_CRITERIA)
        return out.reshape(uv.shape)


@dataclass(frozen=True)
class Extrinsics:
    """Pose of the floor frame in the camera frame: ``X_cam = R X_floor + t``.

    The camera frame is OpenCV's (x right, y down, z along the optical axis); the floor plane
    is ``z_floor = 0``.

    Parameters
    ----------
    rvec : tuple of float
        Rotation floor -> camera as a Rodrigues vector (rad).
    tvec_m : tuple of float
        Floor origin in the camera frame (m).
    """

    rvec: tuple[float, float, float]
    tvec_m: tuple[float, float, float]

    def __post_init__(self) -> None:
        for name in ("rvec", "tvec_m"):
            value = tuple(float(v) for v in np.asarray(getattr(self, name), dtype=float).ravel())
            if len(value) != 3:
                raise ConfigError(f"Extrinsics.{name} must have 3 values, got {len(value)}")
            _finite(f"Extrinsics.{name}", value)
            object.__setattr__(self, name, value)

    @classmethod
    def from_matrix(cls, rotation: ArrayLike, translation_m: ArrayLike) -> Extrinsics:
        """From a 3 x 3 rotation matrix floor -> camera and a translation (m)."""
        rvec, _ = cv2.Rodrigues(np.asarray(rotation, dtype=float))
        return cls(tuple(rvec.ravel()), tuple(np.asarray(translation_m, dtype=float).ravel()))

    @classmethod
    def looking_at(
        cls, eye_m: ArrayLike, target_m: ArrayLike, down: ArrayLike = (0.0, 1.0, 0.0)
    ) -> Extrinsics:
        """A camera at ``eye_m`` whose optical axis passes through ``target_m`` (floor frame, m).

        ``down`` is the floor-frame direction that should appear downwards in the image (it is
        made orthogonal to the optical axis and must not be parallel to it).
        """
        eye, target = np.asarray(eye_m, float), np.asarray(target_m, float)
        z = target - eye
        if not np.linalg.norm(z) > 0:
            raise ConfigError(f"looking_at: eye {eye.tolist()} equals target {target.tolist()}")
        z /= np.linalg.norm(z)
        y = np.asarray(down, float) - np.dot(down, z) * z
        if not np.linalg.norm(y) > 1e-9:
            raise ConfigError(f"looking_at: down {list(down)} is parallel to the optical axis")
        y /= np.linalg.norm(y)
        rotation = np.vstack([np.cross(y, z), y, z])  # rows: camera axes in the floor frame
        return cls.from_matrix(rotation, -rotation @ eye)

    @property
    def R(self) -> NDArray[np.float64]:  # noqa: N802 - the usual name of the rotation
        """Rotation matrix floor -> camera."""
        return cv2.Rodrigues(np.array(self.rvec))[0]

    @property
    def centre_m(self) -> NDArray[np.float64]:
        """Camera centre in the floor frame (m): ``-R^T t``."""
        return -self.R.T @ np.array(self.tvec_m)

    @property
    def height_m(self) -> float:
        """Distance of the camera centre from the floor plane (m)."""
        return abs(float(self.centre_m[2]))

    @property
    def tilt_deg(self) -> float:
        """Angle between the optical axis and the floor normal through the camera (deg).

        0 for a camera looking straight down; 90 for one looking along the floor.
        """
        axis = self.R[2]  # optical axis in the floor frame
        towards_floor = -math.copysign(1.0, self.centre_m[2])
        return math.degrees(math.acos(max(-1.0, min(1.0, towards_floor * axis[2]))))


@dataclass(frozen=True)
class Camera:
    """A calibrated camera posed over the floor: pixel <-> floor point for any pose.

    Parameters
    ----------
    intrinsics : Intrinsics
        Focal lengths, principal point, distortion.
    extrinsics : Extrinsics
        Floor -> camera pose.

    Notes
    -----
    ``plane_height_m`` arguments place points on the plane parallel to the floor at that height
    on the camera's side (a marker on top of the robot), whatever the sign convention of the
    floor frame's z axis.
    """

    intrinsics: Intrinsics
    extrinsics: Extrinsics

    def __post_init__(self) -> None:
        centre = self.extrinsics.centre_m
        if not abs(centre[2]) > 0:
            raise ConfigError(f"Camera centre {centre.tolist()} m lies in the floor plane")

    @classmethod
    def overhead(
        cls, fx: float, fy: float, cx: float, cy: float, height_m: float, **kwargs
    ) -> Camera:
        """A camera ``height_m`` above the floor looking straight down.

        The floor frame has its origin below the camera centre, x along the image's u axis and
        y along v (z points into the floor); ``kwargs`` go to :class:`Intrinsics`.
        """
        if not height_m > 0:
            raise ConfigError(f"Camera.overhead needs height_m > 0 m, got {height_m}")
        return cls(Intrinsics(fx, fy, cx, cy, **kwargs), Extrinsics((0, 0, 0), (0, 0, height_m)))

    def _plane_z(self, plane_height_m: float) -> float:
        """Floor-frame z of the plane ``plane_height_m`` above the floor on the camera's side."""
        centre_z = float(self.extrinsics.centre_m[2])
        if not (math.isfinite(plane_height_m) and 0 <= plane_height_m < abs(centre_z)):
            raise ConfigError(
                f"plane_height_m must be >= 0 m and below the camera ({abs(centre_z):.4g} m), "
                f"got {plane_height_m}"
            )
        return math.copysign(plane_height_m, centre_z)

    def pixel_to_floor(self, uv: ArrayLike, plane_height_m: float = 0.0) -> NDArray[np.float64]:
        """Floor point(s) (..., 2) (m) seen at pixel(s) ``uv`` (..., 2) (px).

        The ray through the undistorted pixel is intersected with the plane ``plane_height_m``
        (m) above the floor; pixels whose ray does not reach it (above the horizon) give NaN.
        """
        z0 = self._plane_z(plane_height_m)
        uv = np.asarray(uv, dtype=float)
        xy = self.intrinsics.normalize(uv)
        rays_cam = np.concatenate([xy, np.ones((*xy.shape[:-1], 1))], axis=-1)
        rays = rays_cam @ self.extrinsics.R  # R^T d for each ray: floor-frame directions
        centre = self.extrinsics.centre_m
        with np.errstate(divide="ignore", invalid="ignore"):
            # centre + s * ray reaches z = z0 at s = (z0 - C_z) / ray_z; behind the camera if s <= 0
            s = (z0 - centre[2]) / rays[..., 2]
        s = np.where(s > 0, s, np.nan)
        return centre[:2] + s[..., None] * rays[..., :2]

    def floor_to_pixel(self, xy: ArrayLike, plane_height_m: float = 0.0) -> NDArray[np.float64]:
        """Pixel(s) (..., 2) where floor point(s) ``xy`` (..., 2) (m) appear (NaN if behind).

        The points lie on the plane ``plane_height_m`` (m) above the floor.
        """
        z0 = self._plane_z(plane_height_m)
        xy = np.asarray(xy, dtype=float)
        pts = np.concatenate([xy, np.full((*xy.shape[:-1], 1), z0)], axis=-1).reshape(-1, 3)
        ext = self.extrinsics
        uv, _ = cv2.projectPoints(
            pts, np.array(ext.rvec), np.array(ext.tvec_m), self.intrinsics.K, self.intrinsics.dist
        )
        depth = pts @ ext.R[2] + ext.tvec_m[2]
        uv = np.where(depth[:, None] > 0, uv.reshape(-1, 2), np.nan)
        return uv.reshape(xy.shape)

    def floor_homography(self) -> NDArray[np.float64]:
        """Homography floor (x, y, 1) (m) -> undistorted pixel (px): ``K [r1 r2 t]``."""
        ext = self.extrinsics
        h = self.intrinsics.K @ np.column_stack([ext.R[:, 0], ext.R[:, 1], ext.tvec_m])
        return h / h[2, 2]
