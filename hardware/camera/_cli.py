"""Command line: ``python -m hardware.camera {calibrate,pose,locate,synth}``.

Every input is checked before any work starts; a problem is one line on stderr (``error:
...`` naming the file or value), exit status 2, and no output file.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

import loco_io
from hardware.errors import HardwareError

DESCRIPTION = """Camera calibration from checkerboard images, the camera's pose over the floor,
and marker positions on the floor. A camera file is JSON (docs/camera.md)."""

EPILOG = """examples:
  python -m hardware.camera calibrate views/*.png --board 9x6 --square 0.025 -o camera.json
  python -m hardware.camera pose camera.json --image floor.png --board 9x6 --square 0.05 \\
      -o posed.json
  python -m hardware.camera locate posed.json frame.png --marker-height 0.03
  python -m hardware.camera synth demo/   # rendered images with a known camera, to try it"""


class UsageError(Exception):
    """A bad argument or input file (reported as one line, exit status 2)."""


_Parser = loco_io.ArgumentParser  # one-line errors (``prog: error: ...``), exit status 2


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m hardware.camera``."""
    parser = _Parser(
        prog="python -m hardware.camera",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    cal = sub.add_parser("calibrate", help="intrinsics and distortion from checkerboard images")
    cal.add_argument("images", nargs="+", metavar="IMAGE", help="views of the checkerboard")
    _board_options(cal, required=True)
    cal.add_argument(
        "--distortion", type=int, choices=(0, 2, 4, 5), default=5,
        help="distortion terms estimated: 0 none, 2 k1 k2, 4 + p1 p2, 5 + k3 (default 5)",
    )  # fmt: skip
    cal.add_argument(
        "--skip-undetected", action="store_true",
        help="leave out (and list) images without the whole board instead of failing",
    )  # fmt: skip
    cal.add_argument("-o", "--output", required=True, help="camera file to write (JSON)")
    pose = sub.add_parser("pose", help="the camera's pose over the floor -> a posed camera file")
    pose.add_argument("camera", help="camera file with the intrinsics")
    how = pose.add_mutually_exclusive_group(required=True)
    how.add_argument("--image", help="image of a checkerboard lying on the floor")
    how.add_argument("--points", help="CSV of floor points: u_px,v_px,x_m,y_m")
    how.add_argument(
        "--overhead", metavar="HEIGHT_M",
        help="camera HEIGHT_M (m) above the floor, looking straight down (x along u, y along v)",
    )  # fmt: skip
    _board_options(pose, required=False)
    pose.add_argument(
        "--origin", default="0,0", metavar="X,Y",
        help="floor position (m) of the board's origin corner, or with --overhead of the point "
        "below the camera (default 0,0)",
    )  # fmt: skip
    pose.add_argument("-o", "--output", required=True, help="posed camera file to write (JSON)")
    loc = sub.add_parser("locate", help="marker position and heading on the floor")
    loc.add_argument("camera", help="posed camera file")
    loc.add_argument("images", nargs="+", metavar="IMAGE")
    loc.add_argument("--marker-height", default="0", metavar="M", help="above the floor (m)")
    syn = sub.add_parser("synth", help="render demo images through a known, tilted camera")
    syn.add_argument("folder", help="new folder for the images and truth.json")
    syn.add_argument("--views", default="8", help="checkerboard views (default 8)")
    syn.add_argument("--seed", default="0", help="noise seed (default 0)")
    return parser


def _board_options(parser: argparse.ArgumentParser, required: bool) -> None:
    parser.add_argument("--board", required=required, metavar="CxR", help="inner corners, e.g. 9x6")
    parser.add_argument("--square", required=required, metavar="M", help="square side (m)")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on bad input)."""
    from hardware.camera import _commands

    args = build_parser().parse_args(argv)
    try:
        lines = getattr(_commands, args.command)(args)
    except (UsageError, HardwareError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for line in lines:
        print(line)
    return 0


def number(text: str, option: str, low: float = -math.inf, strict_low: bool = False) -> float:
    """A finite float from ``text`` (option value), at least ``low`` (or above it)."""
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{option} {text!r} is not a number") from None
    ok = math.isfinite(value) and (value > low if strict_low else value >= low)
    if not ok:
        bound = f"> {low:g}" if strict_low else f">= {low:g}"
        raise UsageError(f"{option} {text!r} must be a finite number {bound}")
    return value


def integer(text: str, option: str, low: int) -> int:
    """An integer >= ``low`` from ``text``."""
    try:
        value = int(text)
    except ValueError:
        raise UsageError(f"{option} {text!r} is not an integer") from None
    if value < low:
        raise UsageError(f"{option} {text!r} must be >= {low}")
    return value


def pair(text: str, option: str) -> tuple[float, float]:
    """Two finite floats ``X,Y``."""
    parts = text.split(",")
    if len(parts) != 2:
        raise UsageError(f"{option} {text!r} must be X,Y")
    x, y = (number(p, option) for p in parts)
    return x, y


def input_file(path: str, what: str) -> Path:
    """An existing, readable regular file."""
    p = Path(path)
    if p.is_dir():
        raise UsageError(f"{what} {path}: is a folder, not a file")
    if not p.exists():
        raise UsageError(f"{what} {path}: file not found")
    if not os.access(p, os.R_OK):
        raise UsageError(f"{what} {path}: not readable")
    return p


def output_file(path: str) -> Path:
    """A file that can be created or replaced: its folder exists and is writable."""
    p = Path(path)
    if p.is_dir() or path.endswith(os.sep):
        raise UsageError(f"output {path}: is a folder; give a file name")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"output {path}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"output {path}: folder {parent} is not writable")
    return p


MAX_IMAGE_BYTES = 256 << 20  # refuse image files above 256 MiB


def read_image(path: Path) -> NDArray[np.uint8]:
    """A BGR image decoded from ``path``; :class:`UsageError` if OpenCV cannot decode it."""
    size = path.stat().st_size
    if size == 0 or size > MAX_IMAGE_BYTES:
        raise UsageError(f"image {path}: {size} bytes, not an image file (0 < size <= 256 MiB)")
    data = np.frombuffer(path.read_bytes(), np.uint8)
    image = cv2.imdecode(data, cv2.IMREAD_COLOR)
    if image is None:
        raise UsageError(f"image {path}: not an image format OpenCV can decode")
    return image


def read_points(path: Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Pixels (N, 2) and floor points (N, 2) from a ``u_px,v_px,x_m,y_m`` CSV."""
    header = ["u_px", "v_px", "x_m", "y_m"]
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise UsageError(f"points {path}: not UTF-8 text (byte {exc.start})") from None
    rows = [r for r in csv.reader(text.splitlines()) if r]
    if not rows or [c.strip() for c in rows[0]] != header:
        raise UsageError(f"points {path}: the first line must be {','.join(header)}")
    values = []
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != 4:
            raise UsageError(f"points {path} line {line}: expected 4 values, got {len(row)}")
        values.append([number(c.strip(), f"points {path} line {line}:") for c in row])
    pts = np.array(values, dtype=float).reshape(-1, 4)
    return pts[:, :2], pts[:, 2:]
