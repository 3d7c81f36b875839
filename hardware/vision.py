"""Overhead-camera marker tracking (thesis 5.2.1, SPEC section 6).

The marker is three green discs in an isosceles triangle whose equal sides are the base /
sqrt(3) (apex angle 120 deg). :func:`find_marker` converts the image to HSV, keeps the pixels in
the green band (``cv2.inRange``), labels connected components, keeps the three largest, checks
the triangle (the two short distances each smaller than the base and, (R), their ratio to the
base near 1/sqrt(3)) and returns the centroid of the three discs as the position and the
direction from the base midpoint to the apex as the heading. :class:`CameraModel` maps pixels
to the floor: ray = K^-1 [u, v, 1], scaled to the known camera-to-floor distance.

Frame sources: :class:`OpenCVCamera` (``cv2.VideoCapture``) and :class:`SyntheticCamera`, which
renders the marker at a given floor pose through the same camera model (the stand-in for tests
and examples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from hardware.errors import ConfigError, MarkerNotFoundError, VisionError

SIDE_RATIO = 1.0 / math.sqrt(3.0)  # equal sides / base of the marker triangle


@dataclass(frozen=True)
class MarkerConfig:
    """Detection settings.

    Parameters
    ----------
    hsv_low, hsv_high : tuple of int
        Inclusive HSV band of the disc colour (OpenCV ranges: H 0-179, S and V 0-255).
    min_blob_px : int
        Smallest accepted disc area (pixels).
    side_ratio_tolerance : float
        Accepted relative deviation of each short side / base from 1/sqrt(3).
    """

    hsv_low: tuple[int, int, int] = (40, 80, 60)
    hsv_high: tuple[int, int, int] = (85, 255, 255)
    min_blob_px: int = 12
    side_ratio_tolerance: float = 0.1

    def __post_init__(self) -> None:
        for name in ("hsv_low", "hsv_high"):
            value = getattr(self, name)
            if len(value) != 3 or not all(0 <= v <= 255 for v in value):
                raise ConfigError(f"MarkerConfig.{name} must be 3 values in 0..255: {value}")
        if any(lo > hi for lo, hi in zip(self.hsv_low, self.hsv_high, strict=True)):
            raise ConfigError(f"MarkerConfig: hsv_low {self.hsv_low} > hsv_high {self.hsv_high}")
        if self.min_blob_px < 1 or not 0 < self.side_ratio_tolerance < 1:
            raise ConfigError(
                "MarkerConfig needs min_blob_px >= 1 and 0 < side_ratio_tolerance < 1, got "
                f"{self.min_blob_px}, {self.side_ratio_tolerance}"
            )


@dataclass(frozen=True)
class MarkerDetection:
    """A marker found in one image (pixel coordinates, u right, v down).

    Attributes
    ----------
    position_px : tuple of float
        Centroid of the three disc centres (px).
    heading_px_rad : float
        Angle of base midpoint -> apex, ``atan2(dv, du)`` (rad, image axes).
    apex_px, base_px : ndarray
        Apex disc centre (2,) and the two base disc centres (2, 2) (px).
    areas_px : tuple of int
        Areas of the three discs (px).
    """

    position_px: tuple[float, float]
    heading_px_rad: float
    apex_px: NDArray[np.float64]
    base_px: NDArray[np.float64]
    areas_px: tuple[int, int, int]


@dataclass(frozen=True)
class FloorPose:
    """Marker pose on the floor (m, rad), in the camera's floor frame (x along u, y along v)."""

    x_m: float
    y_m: float
    heading_rad: float


def find_marker(
    image_bgr: NDArray[np.uint8], config: MarkerConfig | None = None
) -> MarkerDetection:
    """Find the three-disc marker in a BGR image.

    Raises
    ------
    VisionError
        The image is not an 8-bit 3-channel array.
    MarkerNotFoundError
        Fewer than three discs, or the three largest are not the marker's triangle.
    """
    config = config or MarkerConfig()
    image = np.asarray(image_bgr)
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
        raise VisionError(
            f"expected an 8-bit BGR image of shape (h, w, 3), got {image.dtype} {image.shape}"
        )
    hsv = cv2.cvtColor(image, cv2.COLOR_BGR2HSV)
    mask = cv2.inRange(hsv, np.array(config.hsv_low), np.array(config.hsv_high))
    count, _, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
    areas = stats[1:, cv2.CC_STAT_AREA]
    order = np.argsort(areas)[::-1]
    keep = [i for i in order[:3] if areas[i] >= config.min_blob_px]
    if len(keep) < 3:
        raise MarkerNotFoundError(
            f"found {len(keep)} disc(s) of >= {config.min_blob_px} px in the HSV band "
            f"{config.hsv_low}..{config.hsv_high}; the marker needs 3"
        )
    pts = centroids[1:][keep].astype(float)
    apex_index, base = _check_triangle(pts, config)
    apex = pts[apex_index]
    base_pts = pts[[i for i in range(3) if i != apex_index]]
    mid = base_pts.mean(axis=0)
    centre = pts.mean(axis=0)
    heading = math.atan2(apex[1] - mid[1], apex[0] - mid[0])
    return MarkerDetection(
        (float(centre[0]), float(centre[1])),
        heading,
        apex,
        base_pts,
        tuple(int(areas[i]) for i in keep),
    )


def _check_triangle(pts: NDArray[np.float64], config: MarkerConfig) -> tuple[int, float]:
    """Index of the apex and the base length; raise if not the marker's triangle."""
    sides = {k: float(np.linalg.norm(pts[(k + 1) % 3] - pts[(k + 2) % 3])) for k in range(3)}
    apex = max(sides, key=sides.get)  # the vertex opposite the longest side (the base)
    base = sides[apex]
    short = [sides[k] for k in range(3) if k != apex]
    if base <= 0 or not all(s < base for s in short):
        raise MarkerNotFoundError(f"the three discs are not a triangle with a base: sides {sides}")
    ratios = [s / base for s in short]
    if any(abs(r / SIDE_RATIO - 1.0) > config.side_ratio_tolerance for r in ratios):
        raise MarkerNotFoundError(
            f"disc triangle has short side / base = {ratios[0]:.3f}, {ratios[1]:.3f}; the marker "
            f"has {SIDE_RATIO:.3f} (tolerance {config.side_ratio_tolerance:.0%})"
        )
    return apex, base


@dataclass(frozen=True)
class CameraModel:
    """Pinhole camera looking straight down at the floor.

    Parameters
    ----------
    fx, fy : float
        Focal lengths (px).
    cx, cy : float
        Principal point (px).
    height_m : float
        Distance from the camera centre to the floor plane (m).
    """

    fx: float
    fy: float
    cx: float
    cy: float
    height_m: float

    def __post_init__(self) -> None:
        if not (self.fx > 0 and self.fy > 0 and self.height_m > 0):
            raise ConfigError(
                f"CameraModel needs fx, fy > 0 px and height_m > 0 m, got {self.fx}, "
                f"{self.fy}, {self.height_m}"
            )

    @property
    def K(self) -> NDArray[np.float64]:  # noqa: N802 - the usual name of the intrinsics
        """Intrinsic matrix (px)."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def pixel_to_floor(self, uv: ArrayLike) -> NDArray[np.float64]:
        """Floor point(s) (m) seen at pixel(s) ``uv`` (..., 2): ray = K^-1 [u, v, 1] * height."""
        uv = np.asarray(uv, dtype=float)
        ones = np.ones((*uv.shape[:-1], 1))
        # ray = K^-1 [u, v, 1]; the floor is at depth height_m along the optical axis
        rays = np.concatenate([uv, ones], axis=-1) @ np.linalg.inv(self.K).T
        return (rays * (self.height_m / rays[..., 2:3]))[..., :2]

    def floor_to_pixel(self, xy: ArrayLike) -> NDArray[np.float64]:
        """Pixel(s) (..., 2) where floor point(s) ``xy`` (m) appear."""
        xy = np.asarray(xy, dtype=float)
        pts = np.concatenate([xy, np.full((*xy.shape[:-1], 1), self.height_m)], axis=-1)
        proj = pts @ self.K.T
        return proj[..., :2] / proj[..., 2:3]

    def floor_pose(self, detection: MarkerDetection) -> FloorPose:
        """The detection's pose on the floor (m, rad)."""
        centre = self.pixel_to_floor(detection.position_px)
        apex = self.pixel_to_floor(detection.apex_px)
        mid = self.pixel_to_floor(detection.base_px).mean(axis=0)
        heading = math.atan2(apex[1] - mid[1], apex[0] - mid[0])
        return FloorPose(float(centre[0]), float(centre[1]), heading)


def distance_travelled(start: FloorPose, end: FloorPose) -> float:
    """Euclidean distance between two floor positions (m), the thesis's fitness distance."""
    return math.hypot(end.x_m - start.x_m, end.y_m - start.y_m)


class FrameSource(Protocol):
    """Where images come from."""

    def read(self) -> NDArray[np.uint8]:
        """The next BGR image."""
        ...


class OpenCVCamera:
    """A camera through ``cv2.VideoCapture`` (device index or video file/URL)."""

    def __init__(self, source: int | str = 0) -> None:
        self.source = source
        self.capture = cv2.VideoCapture(source)
        if not self.capture.isOpened():
            raise VisionError(f"cannot open camera/video {source!r} with OpenCV")

    def read(self) -> NDArray[np.uint8]:
        """The next frame; :class:`VisionError` when none can be read."""
        ok, frame = self.capture.read()
        if not ok:
            raise VisionError(f"camera/video {self.source!r} returned no frame")
        return frame

    def close(self) -> None:
        """Release the device."""
        self.capture.release()


@dataclass
class SyntheticCamera:
    """Renders the marker at :attr:`pose` through ``camera`` (a stand-in frame source).

    Parameters
    ----------
    camera : CameraModel
        Projection used for rendering.
    width, height : int
        Image size (px).
    base_m : float
        Marker base length (m); the equal sides are ``base_m / sqrt(3)``.
    disc_radius_m : float
        Disc radius (m).
    noise_sd : float
        SD of Gaussian pixel noise on the grey floor (8-bit levels).
    seed : int
        Noise seed.
    pose : FloorPose
        Marker pose rendered by :meth:`read`; change it to move the robot.
    """

    camera: CameraModel
    width: int = 640
    height: int = 480
    base_m: float = 0.12
    disc_radius_m: float = 0.012
    noise_sd: float = 6.0
    seed: int = 0
    pose: FloorPose = field(default_factory=lambda: FloorPose(0.0, 0.0, 0.0))

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng(self.seed)

    def disc_centres_m(self, pose: FloorPose) -> NDArray[np.float64]:
        """Floor positions (3, 2) (m) of apex and base discs for ``pose``, centroid at the pose."""
        apex_height = 0.5 * self.base_m * math.tan(math.radians(30.0))  # apex angle 120 deg
        local = np.array([[apex_height, 0.0], [0.0, -0.5 * self.base_m], [0.0, 0.5 * self.base_m]])
        local -= local.mean(axis=0)
        c, s = math.cos(pose.heading_rad), math.sin(pose.heading_rad)
        rot = np.array([[c, -s], [s, c]])
        return local @ rot.T + np.array([pose.x_m, pose.y_m])

    def read(self) -> NDArray[np.uint8]:
        """Grey noisy floor with the three green discs (anti-aliased)."""
        floor = 110.0 + self._rng.normal(0.0, self.noise_sd, (self.height, self.width, 3))
        image = np.clip(floor, 0, 255).astype(np.uint8)
        radius = self.disc_radius_m * self.camera.fx / self.camera.height_m
        shift = 4  # sub-pixel centres: cv2 draws with 2**shift fixed-point coordinates
        for uv in self.camera.floor_to_pixel(self.disc_centres_m(self.pose)):
            centre = tuple(int(round(c * 2**shift)) for c in uv)
            cv2.circle(
                image, centre, int(round(radius * 2**shift)), (40, 190, 30), -1, cv2.LINE_AA, shift
            )
        return image
