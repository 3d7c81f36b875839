"""Humanoid models as data: bodies of mass pieces, driven joints, soles, servo; the loader.

A humanoid file (``multibody/humanoids/<name>.toml``, e.g. ``hoap3``) lists rigid bodies, each
made of mass pieces (a mass at a centre of mass with an inertia diagonal, in the body frame),
the driven revolute joints between them and the sole geometry. Every body frame sits at the
joint that carries it with the world's orientation at zero joint angles, so the standing pose
is a set of translations and the forward kinematics is a chain of axis rotations
(:meth:`HumanoidModel.body_poses`). Bad files raise :class:`MorphologyError` naming the file,
the line and the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from multibody._parts import ServoSpec
from multibody._registry import Registry
from multibody.errors import MorphologyError

_DIR = Path(__file__).with_name("humanoids")
_AXES = {"x": 0, "y": 1, "z": 2}
_TOP_KEYS = {"name", "description", "marker", "dimensions", "foot", "contact", "servos",
             "bodies", "joints", "held"}  # fmt: skip
_FOOT_KEYS = {"length", "width", "forward", "points_x", "points_y", "sphere_radius"}
_SERVO_KEYS = {"max_torque", "no_load_speed", "stiffness", "damping", "dead_band_deg"}
_CONTACT_KEYS = {"stiffness", "damping", "friction_regularization", "restitution",
                 "minimum_impact_velocity", "impact_model"}  # fmt: skip
#: Leg joints every humanoid file must drive, per side ``r``/``l`` (the walking layout).
LEG_ROLES = ("hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")


@dataclass(frozen=True)
class MassPiece:
    """A link of the manual merged into a body.

    Mass (kg), centre of mass (m, body frame) and inertia diagonal about it (kg m^2, body axes).
    """

    name: str
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float]


@dataclass(frozen=True)
class HumanoidBody:
    """One rigid body; ``parent`` is the body its joint hangs from (``""`` for the root)."""

    name: str
    parent: str
    pieces: tuple[MassPiece, ...]

    @property
    def mass(self) -> float:
        """Total mass, kg."""
        return float(sum(p.mass for p in self.pieces))

    @property
    def com(self) -> np.ndarray:
        """Centre of mass in the body frame, m."""
        return sum(p.mass * np.asarray(p.com) for p in self.pieces) / self.mass

    def inertia(self) -> np.ndarray:
        """Inertia tensor about :attr:`com` on the body axes, kg m^2 (parallel-axis sum)."""
        c = self.com
        j = np.zeros((3, 3))
        for p in self.pieces:
            d = np.asarray(p.com) - c
            j += np.diag(p.inertia) + p.mass * (d @ d * np.eye(3) - np.outer(d, d))
        return j


@dataclass(frozen=True)
class HumanoidJoint:
    """A driven revolute joint.

    Axis index (0 x roll, 1 y pitch, 2 z yaw), position in the parent frame (m), range (rad).
    """

    name: str
    parent: str
    child: str
    axis: int
    position: tuple[float, float, float]
    q_min: float
    q_max: float


@dataclass(frozen=True)
class FootSpec:
    """The sole of each foot.

    A ``length`` x ``width`` rectangle (m) ``forward`` of the ankle (m) at the bottom of the
    foot body, with ``points_x`` x ``points_y`` contact spheres of radius ``sphere_radius`` (m).
    """

    length: float
    width: float
    forward: float
    points_x: int
    points_y: int
    sphere_radius: float


@dataclass(frozen=True)
class HumanoidModel:
    """A humanoid robot (see the module docstring).

    Attributes
    ----------
    dimensions : dict
        Named link lengths, m (``leg_link2`` thigh, ``leg_link3`` shank, ``leg_link4`` ankle
        to sole, ...).
    servo : ServoSpec
        The servo of every driven joint (its range is replaced per joint).
    contact : dict
        Overrides of :class:`multibody.ContactSettings` fields for the soles.
    held : dict
        The held (locked) joints and their default angles, rad.
    """

    name: str
    description: str
    source: str
    marker: str
    dimensions: dict
    bodies: tuple[HumanoidBody, ...]
    joints: tuple[HumanoidJoint, ...]
    foot: FootSpec
    servo: ServoSpec
    contact: dict
    held: dict

    # ------------------------------------------------------------ lookup
    @property
    def joint_names(self) -> tuple[str, ...]:
        """Driven joints, in file order."""
        return tuple(j.name for j in self.joints)

    @property
    def body_names(self) -> tuple[str, ...]:
        """Bodies, in file order (the root first)."""
        return tuple(b.name for b in self.bodies)

    def body(self, name: str) -> HumanoidBody:
        """The body called ``name``."""
        return self.bodies[self.body_names.index(name)]

    @property
    def mass(self) -> float:
        """Total mass, kg."""
        return float(sum(b.mass for b in self.bodies))

    @property
    def n_dof(self) -> int:
        """Driven plus held joints."""
        return len(self.joints) + len(self.held)

    def servo_for(self, joint: HumanoidJoint) -> ServoSpec:
        """The servo of ``joint`` with the joint's range."""
        s = self.servo
        return ServoSpec(s.name, s.max_torque, s.no_load_speed, s.stiffness, s.damping,
                         s.dead_band, joint.q_min, joint.q_max)  # fmt: skip

    # ------------------------------------------------------------ kinematics
    def body_poses(self, q: np.ndarray | None = None, base: np.ndarray | None = None) -> dict:
        """4x4 pose of every body frame for joint angles ``q`` (rad, joint order).

        ``base`` is the root's pose (identity: the pelvis at the origin).
        """
        q = np.zeros(len(self.joints)) if q is None else np.asarray(q, dtype=float)
        poses = {self.bodies[0].name: np.eye(4) if base is None else np.asarray(base)}
        by_child = {j.child: (k, j) for k, j in enumerate(self.joints)}
        for b in self.bodies[1:]:
            k, j = by_child[b.name]
            t = np.eye(4)
            t[:3, 3] = j.position
            t[:3, :3] = axis_rotation(j.axis, q[k])
            poses[b.name] = poses[j.parent] @ t
        return poses

    def com(self, q: np.ndarray | None = None, base: np.ndarray | None = None) -> np.ndarray:
        """Whole-body centre of mass for joint angles ``q``, m (frame of ``base``'s parent)."""
        poses = self.body_poses(q, base)
        total = np.zeros(3)
        for b in self.bodies:
            t = poses[b.name]
            total += b.mass * (t[:3, :3] @ b.com + t[:3, 3])
        return total / self.mass

    def sole_points(self) -> np.ndarray:
        """Centres of the contact spheres in the foot frame, m, shape (n, 3)."""
        f = self.foot
        xs = np.linspace(-f.length / 2 + f.sphere_radius, f.length / 2 - f.sphere_radius,
                         f.points_x) + f.forward  # fmt: skip
        ys = np.linspace(-f.width / 2 + f.sphere_radius, f.width / 2 - f.sphere_radius, f.points_y)
        z = -self.dimensions["leg_link4"] + f.sphere_radius
        return np.array([[x, y, z] for x in xs for y in ys])

    def standing_height(self) -> float:
        """Height of the root frame above the ground when standing straight, m."""
        poses = self.body_poses()
        pts = self.sole_points()
        z = min(float((poses[f"{s}_foot"][:3, 3] + pts)[:, 2].min()) for s in "rl")
        return self.foot.sphere_radius - z


def axis_rotation(axis: int, angle: float) -> np.ndarray:
    """Rotation matrix about the x (0), y (1) or z (2) axis by ``angle`` rad."""
    c, s = math.cos(angle), math.sin(angle)
    if axis == 0:
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 1:
        return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


# ---------------------------------------------------------------------- loading
def builtin_humanoids() -> tuple[str, ...]:
    """Names of the shipped humanoid files."""
    return tuple(sorted(p.stem for p in _DIR.glob("*.toml")))


#: Humanoid models by name: every ``humanoids/<name>.toml`` (``"hoap3"``); register more with
#: ``HUMANOIDS.register(name, partial(load_humanoid, path))``.
HUMANOIDS: Registry[HumanoidModel] = Registry("humanoid", MorphologyError)


def load_humanoid(name_or_path: str | Path = "hoap3") -> HumanoidModel:
    """Read a humanoid file: a shipped name (``"hoap3"``) or a path to a TOML file.

    Raises
    ------
    MorphologyError
        Unknown name, unreadable file, or a bad entry (the message names the file, the line
        and the key).
    """
    p = Path(name_or_path)
    if p.suffix != ".toml":
        name = str(name_or_path)
        if name not in HUMANOIDS:
            raise MorphologyError(
                f"unknown humanoid {name!r}; registered: {list(HUMANOIDS.names())} "
                "(or give a path to a .toml file)"
            )
        return HUMANOIDS.make(name)
    return _load_file(p)


class _Where:
    """Builds ``file:line: key`` prefixes of error messages."""

    def __init__(self, text: str, source: str) -> None:
        self.lines = text.splitlines()
        self.source = source

    def line(self, header: str, index: int, key: str | None = None) -> int | None:
        """Line of ``key`` in the ``index``-th ``[[header]]`` (or ``[header]``) table."""
        n, start = -1, None
        for k, raw in enumerate(self.lines):
            s = raw.split("#")[0].strip()
            if s in (f"[[{header}]]", f"[{header}]"):
                n += 1
                if n == index:
                    start = k
                    break
        if start is None:
            return None
        if key is None:
            return start + 1
        for k in range(start + 1, len(self.lines)):
            s = self.lines[k].split("#")[0].strip()
            if s.startswith("[") and not s.startswith(f"[[{header}."):
                break
            if s.split("=")[0].strip() == key:
                return k + 1
        return start + 1

    def __call__(self, header: str, index: int, key: str, label: str | None = None) -> str:
        ln = self.line(header, index, key)
        label = label or f"{header}[{index}].{key}"
        return f"{self.source}:{ln}: {label}" if ln else f"{self.source}: {label}"


def _num(value, where: str, positive: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise MorphologyError(f"{where} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise MorphologyError(f"{where} must be > 0, got {value!r}")
    return float(value)


def _vec3(value, where: str, positive: bool = False) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise MorphologyError(f"{where} must be a list of 3 numbers, got {value!r}")
    return tuple(_num(v, where, positive) for v in value)  # type: ignore[return-value]


def _unknown(table: dict, allowed: set, where) -> None:
    """Raise for a key not in ``allowed``; ``where(key)`` is the message prefix."""
    extra = sorted(set(table) - allowed)
    if extra:
        key = extra[0]
        raise MorphologyError(f"{where(key)}: unknown key {key!r}; allowed: {sorted(allowed)}")


def parse_humanoid(text: str, source: str = "<memory>") -> HumanoidModel:
    """Parse the TOML ``text`` of a humanoid file (``source`` names it in errors)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise MorphologyError(f"{source}: not valid TOML ({exc})") from None
    w = _Where(text, source)
    _unknown(data, _TOP_KEYS, lambda k: f"{source}: top level")
    for key in ("name", "bodies", "joints", "foot", "servos", "dimensions"):
        if key not in data:
            raise MorphologyError(f"{source}: missing required key {key!r}")
    dims = {k: _num(v, w("dimensions", 0, k, f"dimensions.{k}")) for k, v in
            data["dimensions"].items()}  # fmt: skip
    for k in ("leg_link1", "leg_link2", "leg_link3", "leg_link4"):
        if k not in dims:
            raise MorphologyError(f"{source}: dimensions.{k} is required (m)")
    bodies = _parse_bodies(data["bodies"], w)
    names = [b.name for b in bodies]
    joints = _parse_joints(data["joints"], names, w)
    _check_tree(bodies, joints, w)
    foot = _parse_foot(data["foot"], w)
    servo = _parse_servo(data["servos"], w)
    contact = dict(data.get("contact", {}))
    _unknown(contact, _CONTACT_KEYS, lambda k: w("contact", 0, k, "contact"))
    for k, v in contact.items():
        if k != "impact_model":
            _num(v, w("contact", 0, k, f"contact.{k}"), positive=k == "stiffness")
    held = {k: math.radians(_num(v, w("held", 0, k, f"held.{k}"), positive=False))
            for k, v in data.get("held", {}).items()}  # fmt: skip
    marker = data.get("marker", names[0])
    if marker not in names:
        raise MorphologyError(f"{source}: marker: unknown body {marker!r}; bodies: {names}")
    return HumanoidModel(
        name=str(data["name"]),
        description=str(data.get("description", "")),
        source=source,
        marker=marker,
        dimensions=dims,
        bodies=tuple(bodies),
        joints=tuple(joints),
        foot=foot,
        servo=servo,
        contact=contact,
        held=held,
    )


def _parse_bodies(raw, w: _Where) -> list[HumanoidBody]:
    if not isinstance(raw, list) or not raw:
        raise MorphologyError(f"{w.source}: bodies must be a non-empty array of tables")
    out, seen = [], set()
    for i, b in enumerate(raw):
        _unknown(b, {"name", "parent", "pieces"}, lambda k: w("bodies", i, k, f"bodies[{i}]"))  # noqa: B023
        name = b.get("name")
        if not isinstance(name, str) or not name:
            raise MorphologyError(f"{w('bodies', i, 'name')}: a body needs a name")
        if name in seen:
            raise MorphologyError(f"{w('bodies', i, 'name')}: body {name!r} defined twice")
        seen.add(name)
        pieces = []
        for k, p in enumerate(b.get("pieces", [])):
            # the pieces' lines: the k-th [[bodies.pieces]] after this body's header
            idx = sum(len(x.get("pieces", [])) for x in raw[:i]) + k
            loc = f"bodies[{i}].pieces[{k}]"
            _unknown(p, {"name", "mass", "com", "inertia"},
                     lambda k: w("bodies.pieces", idx, k, loc))  # noqa: B023
            pieces.append(MassPiece(
                name=str(p.get("name", f"piece{k}")),
                mass=_num(p.get("mass"), w("bodies.pieces", idx, "mass", f"{loc}.mass")),
                com=_vec3(p.get("com"), w("bodies.pieces", idx, "com", f"{loc}.com")),
                inertia=tuple(1e-6 * v for v in _vec3(
                    p.get("inertia"),
                    w("bodies.pieces", idx, "inertia", f"{loc}.inertia (kg mm^2)"),
                    positive=True)),
            ))  # fmt: skip
        if not pieces:
            raise MorphologyError(f"{w('bodies', i, 'name')}: body {name!r} has no mass pieces")
        out.append(HumanoidBody(name, str(b.get("parent", "")), tuple(pieces)))
    if out[0].parent:
        raise MorphologyError(f"{w('bodies', 0, 'parent')}: the first body is the root: no parent")
    return out


def _parse_joints(raw, bodies: list[str], w: _Where) -> list[HumanoidJoint]:
    out = []
    for i, j in enumerate(raw):
        keys = {"name", "parent", "child", "axis", "position", "range_deg"}
        _unknown(j, keys, lambda k: w("joints", i, k, f"joints[{i}]"))  # noqa: B023
        for k in sorted(keys):
            if k not in j:
                raise MorphologyError(f"{w('joints', i, 'name')}: missing key {k!r}")
        for k in ("parent", "child"):
            if j[k] not in bodies:
                raise MorphologyError(
                    f"{w('joints', i, k)}: unknown body {j[k]!r}; bodies: {bodies}"
                )
        if j["axis"] not in _AXES:
            raise MorphologyError(
                f"{w('joints', i, 'axis')}: axis must be 'x', 'y' or 'z', got {j['axis']!r}"
            )
        rng = j["range_deg"]
        wr = w("joints", i, "range_deg")
        if not isinstance(rng, list) or len(rng) != 2:
            raise MorphologyError(f"{wr}: must be [min, max] in deg, got {rng!r}")
        lo, hi = (_num(v, wr, positive=False) for v in rng)
        if not lo <= 0.0 <= hi or lo >= hi:
            raise MorphologyError(f"{wr}: need min <= 0 <= max and min < max, got {rng!r}")
        out.append(HumanoidJoint(str(j["name"]), j["parent"], j["child"], _AXES[j["axis"]],
                                 _vec3(j["position"], w("joints", i, "position")),
                                 math.radians(lo), math.radians(hi)))  # fmt: skip
    names = [j.name for j in out]
    for side in "rl":
        for role in LEG_ROLES:
            if f"{side}_{role}" not in names:
                raise MorphologyError(
                    f"{w.source}: joints: missing leg joint '{side}_{role}' (each leg drives "
                    f"{', '.join(LEG_ROLES)})"
                )
    return out


def _check_tree(bodies: list[HumanoidBody], joints: list[HumanoidJoint], w: _Where) -> None:
    by_child: dict[str, int] = {}
    for i, j in enumerate(joints):
        if j.child in by_child:
            raise MorphologyError(f"{w('joints', i, 'child')}: body {j.child!r} has two joints")
        by_child[j.child] = i
    order = [b.name for b in bodies]
    for i, b in enumerate(bodies[1:], start=1):
        if b.name not in by_child:
            raise MorphologyError(f"{w('bodies', i, 'name')}: body {b.name!r} has no joint")
        j = joints[by_child[b.name]]
        if j.parent != b.parent:
            raise MorphologyError(
                f"{w('joints', by_child[b.name], 'parent')}: joint {j.name!r} hangs "
                f"{b.name!r} from {j.parent!r}, the body says parent = {b.parent!r}"
            )
        if order.index(b.parent) >= i:
            raise MorphologyError(
                f"{w('bodies', i, 'parent')}: parent {b.parent!r} must come before {b.name!r}"
            )
    if bodies[0].name in by_child:
        raise MorphologyError(
            f"{w('joints', by_child[bodies[0].name], 'child')}: the root body cannot be a child"
        )


def _parse_foot(raw, w: _Where) -> FootSpec:
    _unknown(raw, _FOOT_KEYS, lambda k: w("foot", 0, k, "foot"))
    for k in _FOOT_KEYS:
        if k not in raw:
            raise MorphologyError(f"{w('foot', 0, k, 'foot')}: missing key {k!r}")
    ints = {}
    for k in ("points_x", "points_y"):
        v = raw[k]
        if isinstance(v, bool) or not isinstance(v, int) or v < 2:
            where = w("foot", 0, k, f"foot.{k}")
            raise MorphologyError(f"{where} must be an integer >= 2, got {v!r}")
        ints[k] = v
    f = {k: _num(raw[k], w("foot", 0, k, f"foot.{k}"), positive=k != "forward")
         for k in ("length", "width", "forward", "sphere_radius")}  # fmt: skip
    return FootSpec(f["length"], f["width"], f["forward"], ints["points_x"], ints["points_y"],
                    f["sphere_radius"])  # fmt: skip


def _parse_servo(raw, w: _Where) -> ServoSpec:
    if "leg" not in raw:
        raise MorphologyError(f"{w.source}: servos.leg is required")
    s = raw["leg"]
    _unknown(s, _SERVO_KEYS, lambda k: w("servos.leg", 0, k, "servos.leg"))
    v = {}
    for k in sorted(_SERVO_KEYS):
        if k not in s:
            raise MorphologyError(f"{w('servos.leg', 0, k, 'servos.leg')}: missing key {k!r}")
        v[k] = _num(s[k], w("servos.leg", 0, k, f"servos.leg.{k}"), positive=k != "dead_band_deg")
    return ServoSpec("leg", v["max_torque"], v["no_load_speed"], v["stiffness"], v["damping"],
                     math.radians(v["dead_band_deg"]), -math.pi, math.pi)  # fmt: skip


def _load_file(path: Path) -> HumanoidModel:
    try:
        text = path.read_text()
    except OSError as exc:
        raise MorphologyError(f"{path}: cannot read humanoid file ({exc.strerror})") from None
    return parse_humanoid(text, str(path))


for _p in sorted(_DIR.glob("*.toml")):
    HUMANOIDS.register(_p.stem, partial(_load_file, _p))
