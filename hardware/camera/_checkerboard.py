"""Checkerboard target: geometry, corner detection with sub-pixel refinement."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from hardware.errors import ConfigError, VisionError


class CheckerboardNotFoundError(VisionError):
    """The checkerboard's inner corners are not all found in an image."""


@dataclass(frozen=True)
class Checkerboard:
    """A planar checkerboard target.

    The board frame (the floor frame when the board lies on the floor): origin at the inner
    corner of a black corner square, x along the ``columns`` inner corners, y along the ``rows``
    ones, z = x cross y pointing away from the side the pattern is seen from. Seen from the
    camera, the board's axes look like the image's: x to the right, y down, origin at the
    top-left inner corner, whose outer corner square is black.

    Parameters
    ----------
    columns, rows : int
        Inner corners along x and along y (OpenCV's ``patternSize``), each >= 2.
    square_m : float
        Side of one square (m).
    """

    columns: int
    rows: int
    square_m: float

    def __post_init__(self) -> None:
        if not all(isinstance(n, int) and n >= 2 for n in (self.columns, self.rows)):
            raise ConfigError(
                f"Checkerboard needs >= 2 inner corners each way, got {self.columns} x {self.rows}"
            )
        if not (math.isfinite(self.square_m) and self.square_m > 0):
            raise ConfigError(f"Checkerboard.square_m must be > 0 m, got {self.square_m}")

    @classmethod
    def parse(cls, pattern: str, square_m: float) -> Checkerboard:
        """From ``"COLUMNSxROWS"`` inner corners (e.g. ``"9x6"``) and the square side (m)."""
        match = re.fullmatch(r"\s*([0-9]{1,4})\s*[xX]\s*([0-9]{1,4})\s*", pattern)
        if match is None:
            raise ConfigError(f"board {pattern!r} must be COLUMNSxROWS inner corners, e.g. 9x6")
        return cls(int(match[1]), int(match[2]), square_m)

    @property
    def pattern_size(self) -> tuple[int, int]:
        """``(columns, rows)``, OpenCV's ``patternSize``."""
        return self.columns, self.rows

    @property
    def oriented(self) -> bool:
        """True if the colours fix the corner order (columns + rows odd: no 180 deg symmetry)."""
        return self.columns != self.rows and (self.columns + self.rows) % 2 == 1

    def object_points(self) -> NDArray[np.float64]:
        """Inner corners (N, 3) in the board frame (m), row by row (OpenCV's order)."""
        j, i = np.mgrid[0 : self.rows, 0 : self.columns]
        pts = np.column_stack([i.ravel(), j.ravel(), np.zeros(i.size)])
        return pts * self.square_m

    def squares(self) -> list[NDArray[np.float64]]:
        """Corners (4, 2) (m) of every black square, the outer ring included."""
        out = []
        for j in range(-1, self.rows):
            for i in range(-1, self.columns):
                if (i + j) % 2 == 0:
                    out.append(np.array([[i, j], [i + 1, j], [i + 1, j + 1], [i, j + 1]]))
        return [s * self.square_m for s in out]


def find_corners(
    image: NDArray[np.uint8], board: Checkerboard, name: str = "image"
) -> NDArray[np.float64]:
    """Inner corners (N, 2) (px) of ``board`` in ``image``, sub-pixel, in the board's order.

    ``cv2.findChessboardCorners`` finds them, ``cv2.cornerSubPix`` refines them (half-window
    a third of the smallest corner spacing, 2 to 11 px). The order is made to follow the board
    frame of :class:`Checkerboard`: x then y clockwise on the image and, for an oriented board,
    the first square black.

    Raises
    ------
    CheckerboardNotFoundError
        Not every inner corner was found (the message names ``name``).
    VisionError
        The image is not 8-bit grey or BGR.
    """
    gray = _gray(image, name)
    flags = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
    found, corners = cv2.findChessboardCorners(gray, board.pattern_size, flags=flags)
    if not found:
        raise CheckerboardNotFoundError(
            f"{name}: no {board.columns} x {board.rows} checkerboard (inner corners) found"
        )
    grid = corners.reshape(board.rows, board.columns, 2).astype(np.float64)
    spacing = min(
        np.linalg.norm(np.diff(grid, axis=0), axis=-1).min(),
        np.linalg.norm(np.diff(grid, axis=1), axis=-1).min(),
    )
    half = int(max(2, min(11, spacing // 3)))
    criteria = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 100, 1e-4)
    refined = cv2.cornerSubPix(gray, corners.astype(np.float32), (half, half), (-1, -1), criteria)
    grid = _orient(refined.reshape(board.rows, board.columns, 2).astype(np.float64), gray, board)
    return grid.reshape(-1, 2)


def _gray(image: NDArray[np.uint8], name: str) -> NDArray[np.uint8]:
    image = np.asarray(image)
    if image.dtype != np.uint8 or image.ndim not in (2, 3):
        raise VisionError(f"{name}: expected an 8-bit grey or BGR image, got {image.dtype}")
    if image.ndim == 3:
        if image.shape[2] != 3:
            raise VisionError(f"{name}: expected 1 or 3 channels, got {image.shape[2]}")
        return cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    return image


def _orient(
    grid: NDArray[np.float64], gray: NDArray[np.uint8], board: Checkerboard
) -> NDArray[np.float64]:
    """Reorder a (rows, columns, 2) corner grid to the board frame's convention."""
    ex, ey = grid[0, 1] - grid[0, 0], grid[1, 0] - grid[0, 0]
    if ex[0] * ey[1] - ex[1] * ey[0] < 0:  # y counter-clockwise from x on the image: mirrored
        grid = grid[:, ::-1]
    if board.oriented and _mean_level(gray, grid, 0, 0) > _mean_level(gray, grid, 0, 1):
        grid = grid[::-1, ::-1]  # the first square is white: turned by 180 deg
    return grid


def _mean_level(gray: NDArray[np.uint8], grid: NDArray[np.float64], j: int, i: int) -> float:
    """Mean grey level inside the square whose top-left inner corner is ``grid[j, i]``."""
    quad = np.array([grid[j, i], grid[j, i + 1], grid[j + 1, i + 1], grid[j + 1, i]])
    centre = quad.mean(axis=0)
    inner = (centre + 0.5 * (quad - centre)).round().astype(np.int32)  # away from the edges
    mask = np.zeros(gray.shape, np.uint8)
    cv2.fillConvexPoly(mask, inner, 255)
    return float(cv2.mean(gray, mask)[0])
