"""Camera marker tracking (thesis 5.2.1, SPEC section 6).

The marker is three green discs in an isosceles triangle whose equal sides are the base /
sqrt(3) (apex angle 120 deg). :func:`find_marker` converts the image to HSV, keeps the pixels in
the green band (``cv2.inRange``), labels connected components, keeps the three largest, checks
the triangle (the two short distances each smaller than the base and, (R), their ratio to the
base near 1/sqrt(3)) and returns the centroid of the three discs as the position and the
direction from the base midpoint to the apex as the heading.

Pixel -> floor goes through a :class:`FloorProjection`: :class:`CameraModel` for the thesis's
camera looking straight down (ray = K^-1 [u, v, 1], scaled to the known camera-to-floor
distance) or any :class:`hardware.camera.Camera` (calibrated intrinsics and distortion, any
pose, e.g. tilted). Given a camera, :func:`find_marker` checks the triangle on the floor
(perspective changes its shape in the image) and :func:`floor_pose` maps the three disc centres
to the floor before taking the centroid and the heading; :func:`locate_marker` does both.

Frame sources: :class:`OpenCVCamera` (``cv2.VideoCapture``) and :class:`SyntheticCamera`, which
renders the marker at a given floor pose through the same camera (the stand-in for tests and
examples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Protocol

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from hardware.camera import Camera, fill_polygons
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
    """Marker pose on the floor (m, rad) in the camera's floor frame.

    For :class:`CameraModel`: origin below the camera, x along u, y along v; for a posed
    :class:`hardware.camera.Camera`: the frame of the floor points or board it was posed with.
    """

    x_m: float
    y_m: float
    heading_rad: float


class FloorProjection(Protocol):
    """Pixel <-> floor mapping of a camera (:class:`CameraModel`, :class:`hardware.camera.Camera`).

    ``plane_height_m`` is the height (m) above the floor of the plane the points lie on.
    """

    def pixel_to_floor(self, uv: ArrayLike, plane_height_m: float = 0.0) -> NDArray[np.float64]:
        """Floor point(s) (..., 2) (m) seen at pixel(s) ``uv`` (..., 2) (px)."""
        ...

    def floor_to_pixel(self, xy: ArrayLike, plane_height_m: float = 0.0) -> NDArray[np.float64]:
        """Pixel(s) (..., 2) where floor point(s) ``xy`` (..., 2) (m) appear."""
        ...


def find_marker(
    image_bgr: NDArray[np.uint8],
    config: MarkerConfig | None = None,
    camera: FloorProjection | None = None,
    plane_height_m: float = 0.0,
) -> MarkerDetection:
    """Find the three-disc marker in a BGR image.

    Parameters
    ----------
    image_bgr : ndarray
        8-bit BGR image (h, w, 3).
    config : MarkerConfig, optional
        Detection settings.
    camera : FloorProjection, optional
        If given, the triangle is checked on the floor (needed for a tilted camera, whose
        perspective changes the triangle's shape in the image); otherwise in the image.
    plane_height_m : float
        Height of the marker above the floor (m), with ``camera``.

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
    if camera is None:
        apex_index, _ = _check_triangle(pts, config)
    else:
        floor = camera.pixel_to_floor(pts, plane_height_m)
        if not np.isfinite(floor).all():
            where = pts.round(1).tolist()
            raise MarkerNotFoundError(f"disc(s) at {where} px are above the camera's horizon")
        apex_index, _ = _check_triangle(floor, config)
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
    """Pinhole camera looking straight down at the floor (the thesis's set-up).

    A shorthand for :meth:`hardware.camera.Camera.overhead` without distortion: floor origin
    below the camera centre, x along u, y along v.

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

    @cached_property
    def camera(self) -> Camera:
        """The same camera as a :class:`hardware.camera.Camera`."""
        return Camera.overhead(self.fx, self.fy, self.cx, self.cy, self.height_m)

    @property
    def K(self) -> NDArray[np.float64]:  # noqa: N802 - the usual name of the intrinsics
        """Intrinsic matrix (px)."""
        return self.camera.intrinsics.K

    def pixel_to_floor(self, uv: ArrayLike, plane_height_m: float = 0.0) -> NDArray[np.float64]:
        """Floor point(s) (m) seen at pixel(s) ``uv`` (..., 2): ray = K^-1 [u, v, 1] * depth."""
        return self.camera.pixel_to_floor(uv, plane_height_m)

    def floor_to_pixel(self, xy: ArrayLike, plane_height_m: float = 0.0) -> NDArray[np.float64]:
        """Pixel(s) (..., 2) where floor point(s) ``xy`` (m) appear."""
        return self.camera.floor_to_pixel(xy, plane_height_m)

    def floor_pose(self, detection: MarkerDetection, plane_height_m: float = 0.0) -> FloorPose:
        """The detection's pose on the floor (m, rad); see :func:`floor_pose`."""
        return floor_pose(detection, self, plane_height_m)


def floor_pose(
    detection: MarkerDetection, camera: FloorProjection, plane_height_m: float = 0.0
) -> FloorPose:
    """Pose on the floor (m, rad) of a detected marker seen by ``camera``.

    The three disc centres are mapped to the plane ``plane_height_m`` (m) above the floor;
    position = their centroid, heading = direction base midpoint -> apex in the floor frame.

    Raises
    ------
    MarkerNotFoundError
        A disc centre is above the camera's horizon.
    """
    apex = camera.pixel_to_floor(detection.apex_px, plane_height_m)
    base = camera.pixel_to_floor(detection.base_px, plane_height_m)
    if not (np.isfinite(apex).all() and np.isfinite(base).all()):
        raise MarkerNotFoundError("a marker disc is above the camera's horizon")
    centre = (apex + base.sum(axis=0)) / 3.0
    mid = base.mean(axis=0)
    heading = math.atan2(apex[1] - mid[1], apex[0] - mid[0])
    return FloorPose(float(centre[0]), float(centre[1]), heading)


def locate_marker(
    image_bgr: NDArray[np.uint8],
    camera: FloorProjection,
    config: MarkerConfig | None = None,
    plane_height_m: float = 0.0,
) -> FloorPose:
    """Find the marker in ``image_bgr`` and return its pose on the floor (m, rad).

    :func:`find_marker` with the triangle checked on the floor, then :func:`floor_pose`.
    """
    detection = find_marker(image_bgr, config, camera, plane_height_m)
    return floor_pose(detection, camera, plane_height_m)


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

    Each disc is a floor circle projected through the camera (perspective and distortion
    included) and filled anti-aliased (4 x 4 supersampling); a tilted camera sees ellipses.

    Parameters
    ----------
    camera : FloorProjection
        Projection used for rendering (:class:`CameraModel` or :class:`hardware.camera.Camera`).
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
    plane_height_m : float
        Height of the marker above the floor (m).
    """

    camera: FloorProjection
    width: int = 640
    height: int = 480
    base_m: float = 0.12
    disc_radius_m: float = 0.012
    noise_sd: float = 6.0
    seed: int = 0
    pose: FloorPose = field(default_factory=lambda: FloorPose(0.0, 0.0, 0.0))
    plane_height_m: float = 0.0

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
        angles = np.linspace(0.0, 2.0 * math.pi, 64, endpoint=False)
        circle = self.disc_radius_m * np.column_stack([np.cos(angles), np.sin(angles)])
        discs = [
            self.camera.floor_to_pixel(circle + centre, self.plane_height_m)
            for centre in self.disc_centres_m(self.pose)
        ]
        return fill_polygons(image, discs, (40, 190, 30))
