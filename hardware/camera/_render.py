"""Synthetic images of a checkerboard through a known camera (tests, examples, ``synth``)."""

from __future__ import annotations

import cv2
import numpy as np
from numpy.typing import NDArray

from hardware.camera._checkerboard import Checkerboard
from hardware.camera._model import Camera, Extrinsics, Intrinsics
from hardware.errors import ConfigError

EDGE_SAMPLES = 8  # points per square edge, so that distortion bends the edges


def fill_polygons(
    image: NDArray[np.uint8],
    polygons_px: list[NDArray[np.float64]],
    colour: tuple[int, int, int],
    supersample: int = 4,
) -> NDArray[np.uint8]:
    """Fill pixel polygons (each (n, 2), px) into a copy of ``image``, anti-aliased.

    Every polygon is filled at ``supersample`` x the resolution into one coverage mask that is
    averaged down (a box filter: the grey level is the covered fraction of the pixel) and
    blended into ``image``. Polygons with a NaN vertex are skipped.
    """
    if not (isinstance(supersample, int) and 1 <= supersample <= 8):
        raise ConfigError(f"supersample must be an integer 1..8, got {supersample}")
    out = image.copy()
    polys = [np.asarray(p, dtype=float) for p in polygons_px if np.isfinite(p).all()]
    if not polys:
        return out
    # work only on the pixels the polygons can touch
    h, w = image.shape[:2]
    lo = np.floor(np.min([p.min(axis=0) for p in polys], axis=0)).astype(int) - 1
    hi = np.ceil(np.max([p.max(axis=0) for p in polys], axis=0)).astype(int) + 2
    u0, v0 = max(lo[0], 0), max(lo[1], 0)
    u1, v1 = min(hi[0], w), min(hi[1], h)
    if u1 <= u0 or v1 <= v0:
        return out
    s = supersample
    mask = np.zeros(((v1 - v0) * s, (u1 - u0) * s), np.uint8)
    shift = 4  # cv2 takes 2**shift fixed-point vertex coordinates
    for poly in polys:
        # the centre of pixel u is at s u + (s - 1) / 2 in the supersampled image
        fine = ((poly - [u0, v0]) * s + 0.5 * (s - 1)) * 2**shift
        cv2.fillPoly(mask, [np.round(fine).astype(np.int32)], 255, cv2.LINE_8, shift)
    cover = cv2.resize(mask, (u1 - u0, v1 - v0), interpolation=cv2.INTER_AREA) / 255.0
    cover = cover.reshape(*cover.shape, *([1] * (image.ndim - 2)))
    roi = out[v0:v1, u0:u1].astype(float)
    roi = roi * (1 - cover) + np.array(colour, float) * cover
    out[v0:v1, u0:u1] = np.clip(np.round(roi), 0, 255).astype(np.uint8)
    return out


def densify(polygon: NDArray[np.float64], samples: int = EDGE_SAMPLES) -> NDArray[np.float64]:
    """``polygon`` (n, 2) with ``samples`` points per edge (so that distortion bends edges)."""
    t = np.linspace(0.0, 1.0, samples, endpoint=False)[:, None]
    ends = zip(polygon, np.roll(polygon, -1, axis=0), strict=True)
    return np.vstack([a + t * (b - a) for a, b in ends])


def _project_planar(
    intrinsics: Intrinsics, pose: Extrinsics, polygons: list[NDArray[np.float64]]
) -> list[NDArray[np.float64]]:
    """Polygons on z = 0 of ``pose``'s frame (m) -> pixel polygons (edges densified)."""
    out = []
    for poly in polygons:
        pts = densify(poly)
        obj = np.column_stack([pts, np.zeros(len(pts))])
        uv, _ = cv2.projectPoints(
            obj, np.array(pose.rvec), np.array(pose.tvec_m), intrinsics.K, intrinsics.dist
        )
        out.append(uv.reshape(-1, 2))
    return out


def render_checkerboard(
    intrinsics: Intrinsics,
    pose: Extrinsics,
    board: Checkerboard,
    *,
    noise_sd: float = 2.0,
    seed: int = 0,
    background: NDArray[np.uint8] | None = None,
) -> NDArray[np.uint8]:
    """A BGR image of ``board`` at ``pose`` (board frame -> camera) seen through ``intrinsics``.

    A white sheet with a one-square margin carries the black squares (outer ring included, so
    the board frame of :class:`Checkerboard` holds); grey ``background`` elsewhere (a flat
    grey 8-bit image by default); Gaussian noise of ``noise_sd`` grey levels (seeded).
    """
    if intrinsics.image_size_px is None:
        raise ConfigError("render_checkerboard needs intrinsics.image_size_px")
    w, h = intrinsics.image_size_px
    image = np.full((h, w, 3), 120, np.uint8) if background is None else background.copy()
    s = board.square_m
    sheet = np.array(
        [[-2 * s, -2 * s], [(board.columns + 1) * s, -2 * s]]
        + [[(board.columns + 1) * s, (board.rows + 1) * s], [-2 * s, (board.rows + 1) * s]]
    )
    image = fill_polygons(image, _project_planar(intrinsics, pose, [sheet]), (235, 235, 235))
    image = fill_polygons(image, _project_planar(intrinsics, pose, board.squares()), (20, 20, 20))
    noise = np.random.default_rng(seed).normal(0.0, noise_sd, image.shape)
    return np.clip(np.round(image + noise), 0, 255).astype(np.uint8)


def render_floor_board(
    camera: Camera,
    board: Checkerboard,
    origin_m: tuple[float, float] = (0.0, 0.0),
    **kwargs,
) -> NDArray[np.uint8]:
    """The image ``camera`` takes of ``board`` lying on the floor, its origin at ``origin_m``.

    The board's axes are the floor's; ``kwargs`` go to :func:`render_checkerboard`.
    """
    ext = camera.extrinsics
    shift = np.array([origin_m[0], origin_m[1], 0.0])
    pose = Extrinsics(ext.rvec, tuple(ext.R @ shift + np.array(ext.tvec_m)))
    return render_checkerboard(camera.intrinsics, pose, board, **kwargs)
