"""The camera file: JSON with intrinsics, optional floor pose and the reports that made them."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from hardware.camera._calibrate import CalibrationReport, PoseEstimate
from hardware.camera._model import Camera, Extrinsics, Intrinsics
from hardware.errors import ConfigError
from loco_io import write_text

FORMAT = "loco-cosim camera"
VERSION = 1
MAX_FILE_BYTES = 1 << 20  # a camera file is a few kB; refuse anything larger than 1 MiB
_TOP = {"format", "version", "intrinsics", "extrinsics", "calibration", "pose"}
_INTRINSICS = {"fx_px", "fy_px", "cx_px", "cy_px", "distortion", "image_size_px"}
_EXTRINSICS = {"rvec_rad", "tvec_m"}


def camera_to_dict(
    intrinsics: Intrinsics,
    extrinsics: Extrinsics | None = None,
    calibration: CalibrationReport | None = None,
    pose: PoseEstimate | None = None,
) -> dict[str, Any]:
    """The JSON document of a camera (see ``docs/camera.md``, "Camera file")."""
    size = intrinsics.image_size_px
    doc: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "intrinsics": {
            "fx_px": intrinsics.fx,
            "fy_px": intrinsics.fy,
            "cx_px": intrinsics.cx,
            "cy_px": intrinsics.cy,
            "distortion": list(intrinsics.distortion),
            "image_size_px": None if size is None else list(size),
        },
        "extrinsics": None
        if extrinsics is None
        else {"rvec_rad": list(extrinsics.rvec), "tvec_m": list(extrinsics.tvec_m)},
    }
    if calibration is not None:
        b = calibration.board
        doc["calibration"] = {
            "rms_px": calibration.rms_px,
            "board": {"columns": b.columns, "rows": b.rows, "square_m": b.square_m},
            "distortion_terms": calibration.distortion_terms,
            "std": calibration.std,
            "views": [
                {"image": n, "error_px": e}
                for n, e in zip(calibration.view_names, calibration.view_errors_px, strict=True)
            ],
        }
    if pose is not None:
        ext = pose.camera.extrinsics
        doc["pose"] = {
            "rms_px": pose.rms_px,
            "points": pose.point_count,
            "centre_m": ext.centre_m.tolist(),
            "height_m": ext.height_m,
            "tilt_deg": ext.tilt_deg,
        }
    return doc


def save_camera(path: str | Path, doc: dict[str, Any]) -> Path:
    """Write a camera document atomically, mode 0644 (the one place a camera file is written)."""
    text = json.dumps(doc, indent=2, allow_nan=False) + "\n"
    return write_text(path, text)


def load_camera(path: str | Path) -> tuple[Intrinsics, Extrinsics | None]:
    """Read a camera file; every problem is a :class:`ConfigError` naming the file and field."""
    return camera_from_dict(load_camera_document(path), str(path))


def load_camera_document(path: str | Path) -> dict[str, Any]:
    """The JSON document of a camera file, validated (:func:`camera_from_dict`)."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder, not a camera file")
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise ConfigError(f"{path}: {path.stat().st_size} bytes, a camera file is < 1 MiB")
        doc = json.loads(path.read_bytes().decode("utf-8"), parse_constant=_no_constant)
    except FileNotFoundError:
        raise ConfigError(f"{path}: camera file not found") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the camera file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path}: not JSON ({exc.msg}, line {exc.lineno})") from None
    except ValueError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    camera_from_dict(doc, str(path))
    return doc


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a valid number")


def camera_from_dict(doc: Any, where: str = "camera") -> tuple[Intrinsics, Extrinsics | None]:
    """Intrinsics and (if posed) extrinsics from a camera document, validated."""
    section = _mapping(doc, where, _TOP, required={"format", "version", "intrinsics"})
    version = section["version"]
    if section["format"] != FORMAT or type(version) is not int or version != VERSION:
        raise ConfigError(
            f"{where}: format/version {section['format']!r}/{section['version']!r}, expected "
            f"{FORMAT!r}/{VERSION}"
        )
    needed = _INTRINSICS - {"image_size_px"}
    ins = _mapping(section["intrinsics"], f"{where}: intrinsics", _INTRINSICS, needed)
    fx, fy, cx, cy = (
        _number(ins[k], f"{where}: intrinsics.{k}") for k in ("fx_px", "fy_px", "cx_px", "cy_px")
    )
    dist = _numbers(ins["distortion"], f"{where}: intrinsics.distortion")
    size = ins.get("image_size_px")
    if size is not None:
        if not (isinstance(size, list) and len(size) == 2 and all(type(s) is int for s in size)):
            raise ConfigError(
                f"{where}: intrinsics.image_size_px must be [width, height], got {size}"
            )
        size = tuple(size)
    try:
        intrinsics = Intrinsics(fx, fy, cx, cy, dist, size)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    if section.get("extrinsics") is None:
        return intrinsics, None
    ext = _mapping(section["extrinsics"], f"{where}: extrinsics", _EXTRINSICS, _EXTRINSICS)
    rvec = _numbers(ext["rvec_rad"], f"{where}: extrinsics.rvec_rad", length=3)
    tvec = _numbers(ext["tvec_m"], f"{where}: extrinsics.tvec_m", length=3)
    extrinsics = Extrinsics(rvec, tvec)
    try:
        Camera(intrinsics, extrinsics)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    return intrinsics, extrinsics


def _mapping(value: Any, where: str, allowed: set[str], required: set[str]) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: expected a JSON object, got {type(value).__name__}")
    unknown = sorted(set(value) - allowed)
    if unknown:
        raise ConfigError(f"{where}: unknown field(s) {unknown}; known: {sorted(allowed)}")
    missing = sorted(required - set(value))
    if missing:
        raise ConfigError(f"{where}: missing field(s) {missing}")
    return value


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def _numbers(value: Any, where: str, length: int | None = None) -> tuple[float, ...]:
    if not isinstance(value, list) or (length is not None and len(value) != length):
        n = "a list" if length is None else f"a list of {length}"
        raise ConfigError(f"{where} must be {n} numbers, got {value!r}")
    return tuple(_number(v, f"{where}[{k}]") for k, v in enumerate(value))
