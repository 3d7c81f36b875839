"""Reading and validating morphology files (TOML or YAML)."""

from __future__ import annotations

import math
import tomllib
from collections import deque
from functools import partial
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from loco_io import read_text
from multibody._geometry import obb_overlap
from multibody._morphology import Connection, Morphology, PartInstance
from multibody._parts import make_part_type
from multibody._registry import Registry
from multibody.errors import MorphologyError

_TOP_KEYS = {"name", "description", "marker", "types", "parts", "modules", "connections"}
_OVERLAP_TOL = 1e-3  # m; boxes are shrunk by this before the overlap test


def _shipped() -> list[str]:
    root = resources.files("multibody") / "morphologies"
    # <name>.toml; <name>.gaits.toml beside it holds the robot's gaits (multibody._gaits)
    return sorted(
        p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml") and "." not in p.name[:-5]
    )


def builtin_morphologies() -> tuple[str, ...]:
    """Names of the morphology files shipped with the package."""
    return tuple(_shipped())


def _load_builtin(name: str) -> Morphology:
    res = resources.files("multibody") / "morphologies" / f"{name}.toml"
    return _parse_text(res.read_text(encoding="utf-8"), f"multibody/morphologies/{name}.toml")


#: Morphologies by name (``load_morphology(NAME)``); every shipped file is registered.
MORPHOLOGIES: Registry[Morphology] = Registry("morphology", MorphologyError)
for _name in _shipped():
    MORPHOLOGIES.register(_name, partial(_load_builtin, _name))


def _nth_line(text: str, header: str, index: int) -> int | None:
    count = -1
    for lineno, line in enumerate(text.splitlines(), start=1):
        if line.strip().startswith(header):
            count += 1
            if count == index:
                return lineno
    return None


def load_morphology(name_or_path: str | Path) -> Morphology:
    """Load and validate a robot description.

    Parameters
    ----------
    name_or_path : str or Path
        A name registered in :data:`MORPHOLOGIES` (every built-in, e.g. ``"ybot"``) or a path
        to a ``.toml``, ``.yaml`` or ``.yml`` file.

    Returns
    -------
    Morphology

    Raises
    ------
    MorphologyError
        Unreadable file, unknown module type or face, face used twice, disconnected parts,
        overlapping parts, rotation off the allowed grid, inconsistent loop. The message names
        the file, the line or key and the offending value.
    """
    p = Path(name_or_path)
    if p.suffix.lower() in {".toml", ".yaml", ".yml"} or p.exists():
        return _parse_text(
            read_text(p, "morphology file", MorphologyError),
            str(p),
            p.suffix.lower() in {".yaml", ".yml"},
        )
    name = str(name_or_path)
    if name not in MORPHOLOGIES:
        raise MorphologyError(
            f"unknown morphology {name!r}: not a file and not a registered name; registered: "
            f"{', '.join(MORPHOLOGIES.names())}"
        )
    return MORPHOLOGIES.make(name)


def _parse_text(text: str, source: str, is_yaml: bool = False) -> Morphology:
    try:
        data = yaml.safe_load(text) if is_yaml else tomllib.loads(text)
    except (tomllib.TOMLDecodeError, yaml.YAMLError) as exc:
        raise MorphologyError(f"{source}: cannot parse: {exc}") from exc
    if not isinstance(data, dict):
        raise MorphologyError(f"{source}: top level must be a table/mapping, got {type(data)}")
    return parse_morphology(data, source, text if not is_yaml else "")


def parse_morphology(data: dict, source: str = "<memory>", text: str = "") -> Morphology:
    """Validate a parsed morphology mapping and build the :class:`Morphology`.

    Parameters
    ----------
    data : dict
        Parsed file content.
    source : str
        Where it came from, for messages.
    text : str
        Raw TOML text (used to report line numbers), may be empty.

    Returns
    -------
    Morphology
    """
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise MorphologyError(f"{source}: unknown top-level keys {sorted(unknown)}")
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise MorphologyError(f"{source}: key 'name' must be a non-empty string, got {name!r}")
    types = data.get("types", {})
    raw_parts = data.get("parts", data.get("modules"))
    if not isinstance(raw_parts, list) or not raw_parts:
        raise MorphologyError(f"{source}: needs a non-empty [[parts]] array")
    header = "[[parts]]" if "parts" in data else "[[modules]]"
    key = "parts" if "parts" in data else "modules"
    parts = _parse_parts(raw_parts, types, source, text, header, key)
    conns = _parse_connections(data.get("connections", []), parts, source, text)
    marker = data.get("marker", "")
    if marker and marker not in {p.name for p in parts}:
        raise MorphologyError(f"{source}: key 'marker' names unknown part {marker!r}")
    morph = Morphology(
        name, tuple(parts), tuple(conns), str(data.get("description", "")), marker, source
    )
    if not morph.module_names:
        raise MorphologyError(f"{source}: no active module (every part is passive)")
    _check_connected(morph)
    poses = morph.segment_poses(check_loops=True)
    _check_overlaps(morph, poses)
    return morph


def _where(source: str, text: str, header: str, i: int, key: str) -> str:
    line = _nth_line(text, header, i) if text else None
    return f"{source}:{line}: {key}" if line else f"{source}: {key}"


def _parse_parts(raw, types, source, text, header, key) -> list[PartInstance]:
    cache: dict = {}
    parts: list[PartInstance] = []
    names: set[str] = set()
    for i, entry in enumerate(raw):
        where = _where(source, text, header, i, f"{key}[{i}]")
        if not isinstance(entry, dict) or "name" not in entry or "type" not in entry:
            raise MorphologyError(f"{where}: each part needs 'name' and 'type', got {entry!r}")
        pname, ptype = str(entry["name"]), str(entry["type"])
        if pname in names:
            raise MorphologyError(f"{where}.name: part name {pname!r} used twice")
        if "." in pname:
            raise MorphologyError(f"{where}.name: part name {pname!r} must not contain '.'")
        names.add(pname)
        if ptype not in cache:
            over = types.get(ptype, {})
            cache[ptype] = make_part_type(ptype, over, f"{where}.type")
        parts.append(PartInstance(pname, cache[ptype]))
    return parts


def _split(ref: object, where: str, parts: dict) -> tuple[str, str]:
    if not isinstance(ref, str) or ref.count(".") != 1:
        raise MorphologyError(f"{where}: expected '<part>.<face>', got {ref!r}")
    pname, face = ref.split(".")
    if pname not in parts:
        raise MorphologyError(f"{where}: unknown part {pname!r} in {ref!r}")
    faces = parts[pname].part_type.faces
    if face not in faces:
        raise MorphologyError(
            f"{where}: part {pname!r} (type {parts[pname].part_type.name!r}) has no face "
            f"{face!r}; faces: {sorted(faces)}"
        )
    return pname, face


def _parse_connections(raw, parts_list, source, text) -> list[Connection]:
    parts = {p.name: p for p in parts_list}
    used: dict[tuple[str, str], str] = {}
    conns: list[Connection] = []
    if not isinstance(raw, list):
        raise MorphologyError(f"{source}: 'connections' must be an array of tables")
    for i, entry in enumerate(raw):
        where = _where(source, text, "[[connections]]", i, f"connections[{i}]")
        if not isinstance(entry, dict):
            raise MorphologyError(f"{where}: expected a table, got {entry!r}")
        pa, fa = _split(entry.get("from"), f"{where}.from", parts)
        pb, fb = _split(entry.get("to"), f"{where}.to", parts)
        if pa == pb:
            raise MorphologyError(f"{where}: connects part {pa!r} to itself")
        for ref in ((pa, fa), (pb, fb)):
            if ref in used:
                raise MorphologyError(
                    f"{where}: face '{ref[0]}.{ref[1]}' is already used by {used[ref]}; "
                    "each face takes one connection"
                )
            used[ref] = where
        rot = entry.get("rotation_deg", 0.0)
        if not isinstance(rot, int | float) or isinstance(rot, bool) or not math.isfinite(rot):
            raise MorphologyError(f"{where}.rotation_deg: must be a number, got {rot!r}")
        step = max(parts[pa].part_type.rotation_step_deg, parts[pb].part_type.rotation_step_deg)
        k = rot / step
        if abs(k - round(k)) > 1e-9:
            raise MorphologyError(
                f"{where}.rotation_deg: {rot} deg is off the allowed grid of {step:g} deg "
                f"for {parts[pa].part_type.name!r} to {parts[pb].part_type.name!r} connections"
            )
        conns.append(Connection(pa, fa, pb, fb, float(rot), where))
    return conns


def _check_connected(morph: Morphology) -> None:
    adj: dict[str, set[str]] = {p.name: set() for p in morph.parts}
    for c in morph.connections:
        adj[c.part_a].add(c.part_b)
        adj[c.part_b].add(c.part_a)
    first = morph.parts[0].name
    seen = {first}
    queue = deque([first])
    while queue:
        for n in adj[queue.popleft()]:
            if n not in seen:
                seen.add(n)
                queue.append(n)
    missing = [p.name for p in morph.parts if p.name not in seen]
    if missing:
        raise MorphologyError(
            f"{morph.source}: disconnected bodies: parts {missing} are not connected to "
            f"{first!r}; add [[connections]] for them"
        )


def _check_overlaps(morph: Morphology, poses: dict) -> None:
    boxes = []
    for p in morph.parts:
        for seg, blocks in p.part_type.blocks.items():
            t = poses[(p.name, seg)]
            for b in blocks:
                c = t[:3, :3] @ np.asarray(b.center) + t[:3, 3]
                h = np.maximum(b.half_extents() - _OVERLAP_TOL, 1e-6)
                boxes.append((p.name, seg, c, t[:3, :3], h))
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, b = boxes[i], boxes[j]
            if a[0] == b[0]:
                continue
            if obb_overlap(a[2], a[3], a[4], b[2], b[3], b[4]):
                raise MorphologyError(
                    f"{morph.source}: overlapping modules: part {a[0]!r} (segment {a[1]}) "
                    f"intersects part {b[0]!r} (segment {b[1]}) at zero joint angles; "
                    "connect them through other faces or add a spacer"
                )
