"""The sub-commands of ``python -m hardware.camera``: validate everything, then work, then write."""

from __future__ import annotations

import argparse
import math

from hardware.camera._calibrate import board_floor_points, calibrate_intrinsics, estimate_floor_pose
from hardware.camera._checkerboard import Checkerboard, CheckerboardNotFoundError, find_corners
from hardware.camera._cli import (
    UsageError,
    input_file,
    integer,
    number,
    output_file,
    pair,
    read_image,
    read_points,
)
from hardware.camera._file import (
    camera_from_dict,
    camera_to_dict,
    load_camera,
    load_camera_document,
    save_camera,
)
from hardware.camera._model import Camera, Extrinsics
from hardware.errors import ConfigError, MarkerNotFoundError


def _board(args: argparse.Namespace) -> Checkerboard:
    square = number(args.square, "--square", 0.0, strict_low=True)
    try:
        return Checkerboard.parse(args.board, square)
    except ConfigError as exc:
        raise UsageError(f"--board: {exc}") from None


def calibrate(args: argparse.Namespace) -> list[str]:
    """``calibrate IMAGE... --board CxR --square M -o FILE``: intrinsics + report."""
    board = _board(args)
    paths = [input_file(p, "image") for p in args.images]
    out = output_file(args.output)
    images = [read_image(p) for p in paths]
    sizes = {(im.shape[1], im.shape[0]) for im in images}
    if len(sizes) > 1:
        h, w = images[0].shape[:2]
        odd = next(p for p, im in zip(paths, images, strict=True) if im.shape[:2] != (h, w))
        raise UsageError(f"image {odd}: size differs from {paths[0]} ({w} x {h} px)")
    corners, names, skipped = [], [], []
    for path, image in zip(paths, images, strict=True):
        try:
            corners.append(find_corners(image, board, str(path)))
            names.append(str(path))
        except CheckerboardNotFoundError as exc:
            if not args.skip_undetected:
                raise UsageError(f"{exc} (--skip-undetected leaves such images out)") from None
            skipped.append(str(path))
    if len(corners) < 3:
        raise UsageError(f"calibration needs >= 3 images with the board, got {len(corners)}")
    result = calibrate_intrinsics(corners, board, sizes.pop(), names, args.distortion)
    save_camera(out, camera_to_dict(result.intrinsics, calibration=result.report))
    i = result.intrinsics
    std = result.report.std
    lines = [f"skipped (no board found): {p}" for p in skipped] + result.report.lines()
    lines += [
        f"fx {i.fx:.3f} +- {std['fx']:.3f} px, fy {i.fy:.3f} +- {std['fy']:.3f} px",
        f"cx {i.cx:.3f} +- {std['cx']:.3f} px, cy {i.cy:.3f} +- {std['cy']:.3f} px",
        f"distortion {', '.join(f'{d:.5g}' for d in i.distortion) or 'none'}",
        f"wrote {out}",
    ]
    return lines


def pose(args: argparse.Namespace) -> list[str]:
    """``pose CAMERA (--image IMG --board CxR --square M | --points CSV | --overhead H) -o F``."""
    camera_path = input_file(args.camera, "camera file")
    source = load_camera_document(camera_path)
    intrinsics, _ = camera_from_dict(source, str(camera_path))
    origin = pair(args.origin, "--origin")
    if args.image is not None:
        if args.board is None or args.square is None:
            raise UsageError("--image needs --board and --square")
        board = _board(args)
        if not board.oriented:
            raise UsageError(
                f"--board {args.board}: a floor board needs one odd and one even corner count "
                "(e.g. 9x6), or its orientation is ambiguous"
            )
        image_path = input_file(args.image, "image")
    elif args.points is not None:
        points_path = input_file(args.points, "points")
    else:
        height = number(args.overhead, "--overhead", 0.0, strict_low=True)
    out = output_file(args.output)
    if args.overhead is not None:
        camera = Camera(intrinsics, Extrinsics((0, 0, 0), (-origin[0], -origin[1], height)))
        save_camera(out, _keep_calibration(camera_to_dict(intrinsics, camera.extrinsics), source))
        return [f"camera {height:g} m above the floor, looking straight down", f"wrote {out}"]
    if args.image is not None:
        image = read_image(image_path)
        _check_size(intrinsics.image_size_px, image, image_path)
        try:
            pixels = find_corners(image, board, str(image_path))
        except CheckerboardNotFoundError as exc:
            raise UsageError(str(exc)) from None
        floor = board_floor_points(board, origin)
    else:
        pixels, floor = read_points(points_path)
    estimate = estimate_floor_pose(intrinsics, floor, pixels)
    doc = camera_to_dict(intrinsics, estimate.camera.extrinsics, pose=estimate)
    save_camera(out, _keep_calibration(doc, source))
    return [*estimate.lines(), f"wrote {out}"]


def _keep_calibration(doc: dict, source: dict) -> dict:
    """``doc`` with the calibration report of the camera file it was made from."""
    if "calibration" in source:
        doc["calibration"] = source["calibration"]
    return doc


def _check_size(size: tuple[int, int] | None, image, path) -> None:
    if size is not None and (image.shape[1], image.shape[0]) != tuple(size):
        raise UsageError(
            f"image {path}: {image.shape[1]} x {image.shape[0]} px, the camera was calibrated at "
            f"{size[0]} x {size[1]} px"
        )


def locate(args: argparse.Namespace) -> list[str]:
    """``locate CAMERA IMAGE... [--marker-height M]``: one line per image."""
    from hardware.vision import locate_marker

    path = input_file(args.camera, "camera file")
    intrinsics, extrinsics = load_camera(path)
    if extrinsics is None:
        raise UsageError(f"camera file {path}: has no floor pose; run `pose` first")
    camera = Camera(intrinsics, extrinsics)
    height = number(args.marker_height, "--marker-height", 0.0)
    if not height < extrinsics.height_m:
        raise UsageError(
            f"--marker-height {args.marker_height!r} must be below the camera "
            f"({extrinsics.height_m:.4g} m)"
        )
    paths = [input_file(p, "image") for p in args.images]
    lines = ["x_m,y_m,heading_deg,image"]
    for p in paths:
        image = read_image(p)
        _check_size(intrinsics.image_size_px, image, p)
        try:
            pose_ = locate_marker(image, camera, plane_height_m=height)
        except MarkerNotFoundError as exc:
            raise UsageError(f"image {p}: {exc}") from None
        lines.append(f"{pose_.x_m:.5f},{pose_.y_m:.5f},{math.degrees(pose_.heading_rad):.3f},{p}")
    return lines


def synth(args: argparse.Namespace) -> list[str]:
    """``synth FOLDER [--views N] [--seed S]``: demo images with a known camera."""
    from hardware.camera._demo import write_demo

    views = integer(args.views, "--views", 3)
    if views > 50:
        raise UsageError(f"--views {args.views!r} must be <= 50")
    seed = integer(args.seed, "--seed", 0)
    return write_demo(args.folder, views, seed)
