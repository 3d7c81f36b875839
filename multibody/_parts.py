"""Module and passive-part types: geometry, masses and servos, as frozen data with defaults.

Values marked (R) in the docstrings are reconstructions (see SPEC.md section 3); every one is
a parameter of the factory functions and can be overridden from a morphology file's
``[types.<name>]`` table.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from multibody.errors import MorphologyError, SettingsError

#: Lower bounds of part parameters: (bound, strictly above, unit).
_PART_RANGES = {
    "edge": (0.0, True, "m"),
    "mass": (0.0, True, "kg"),
    "length": (0.0, True, "m"),
    "lever_length": (0.0, False, "m"),
    "width": (0.0, True, "m"),
    "height": (0.0, True, "m"),
    "servo_side_fraction": (0.0, True, ""),
    "body_fraction": (0.0, True, ""),
}
_FRACTIONS = {"servo_side_fraction", "body_fraction"}
_SERVO_RANGES = {
    "max_torque": (0.0, True, "N m"),
    "no_load_speed": (0.0, True, "rad/s"),
    "stiffness": (0.0, True, "N m/rad"),
    "damping": (0.0, False, "N m s/rad"),
    "dead_band": (0.0, False, "rad"),
    "q_min": (None, False, "rad"),
    "q_max": (None, False, "rad"),
}


def _check_value(what, value, low, strict, unit, error, source: str = "") -> None:
    """A finite number, above ``low`` (strictly if ``strict``) when ``low`` is given."""
    prefix = f"{source}: " if source else ""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise error(f"{prefix}{what} = {value!r} must be a finite number")
    if low is not None and (value <= low if strict else value < low):
        sign = ">" if strict else ">="
        raise error(f"{prefix}{what} = {value!r} must be {sign} {low:g} {unit}".rstrip())


@dataclass(frozen=True)
class ServoSpec:
    """Position servo modelled as a torque- and speed-limited PD with a dead band.

    Parameters
    ----------
    name : str
        Servo type name.
    max_torque : float
        Stall torque, N m.
    no_load_speed : float
        Speed at which the available driving torque falls to zero, rad/s.
    stiffness : float
        Proportional gain of the internal controller, N m/rad (R; not tunable on the robot).
    damping : float
        Derivative gain, N m s/rad (R).
    dead_band : float
        Position error below which the servo does not drive, rad (R).
    q_min, q_max : float
        Hinge range; set-points are clipped to it, rad.
    """

    name: str
    max_torque: float
    no_load_speed: float
    stiffness: float
    damping: float
    dead_band: float
    q_min: float
    q_max: float

    def __post_init__(self) -> None:
        for key, (low, strict, unit) in _SERVO_RANGES.items():
            _check_value(f"servo {key}", getattr(self, key), low, strict, unit, SettingsError)
        if not self.q_min < self.q_max:
            raise SettingsError(
                f"servo range needs q_min < q_max, got q_min = {self.q_min!r}, "
                f"q_max = {self.q_max!r} rad"
            )


#: Futaba S3003 at 4.8 V: 0.31 N m, 0.23 s / 60 deg; range +-90 deg (thesis).
FUTABA_S3003 = ServoSpec(
    name="futaba_s3003",
    max_torque=0.31,
    no_load_speed=math.radians(60.0) / 0.23,
    stiffness=2.0,
    damping=0.05,
    dead_band=math.radians(0.5),
    q_min=-math.pi / 2,
    q_max=math.pi / 2,
)

#: YaMoR servo: 0.73 N m, 60 deg / 0.16 s (paper); range "a bit over 180 deg" -> +-95 deg (R).
YAMOR_SERVO = ServoSpec(
    name="yamor_servo",
    max_torque=0.73,
    no_load_speed=math.radians(60.0) / 0.16,
    stiffness=4.0,
    damping=0.05,
    dead_band=math.radians(0.5),
    q_min=-math.radians(95.0),
    q_max=math.radians(95.0),
)


@dataclass(frozen=True)
class Block:
    """A solid piece of a segment: a box or a regular prism (vertical axis), in the part frame.

    Parameters
    ----------
    center : tuple of float
        Centre in the part frame, m.
    size : tuple of float
        Box edge lengths (x, y, z), m; for a prism (apothem, apothem, height), m.
    mass : float
        Mass, kg.
    sides : int
        0 for a box, else the number of sides of a regular prism whose faces' normals lie at
        angles 2 pi k / sides from +x.
    """

    center: tuple[float, float, float]
    size: tuple[float, float, float]
    mass: float
    sides: int = 0

    def vertices(self) -> np.ndarray:
        """Vertices in the part frame, shape (n, 3), m."""
        c = np.asarray(self.center)
        if self.sides == 0:
            h = 0.5 * np.asarray(self.size)
            s = np.array([[a, b, d] for a in (-1, 1) for b in (-1, 1) for d in (-1, 1)])
            return c + s * h
        a, _, height = self.size
        r = a / math.cos(math.pi / self.sides)
        pts = []
        for k in range(self.sides):
            ang = 2 * math.pi * (k + 0.5) / self.sides
            for z in (-0.5 * height, 0.5 * height):
                pts.append(c + np.array([r * math.cos(ang), r * math.sin(ang), z]))
        return np.array(pts)

    def half_extents(self) -> np.ndarray:
        """Half extents of a box inscribed in the block (for overlap checks), m."""
        if self.sides == 0:
            return 0.5 * np.asarray(self.size)
        a, _, height = self.size
        return np.array([a / math.sqrt(2), a / math.sqrt(2), 0.5 * height])


@dataclass(frozen=True)
class Face:
    """A connection face of a part.

    Parameters
    ----------
    segment : str
        Segment the face belongs to (``"a"`` or ``"b"`` of a module, ``"a"`` of a passive part).
    origin : tuple of float
        Face centre in the part frame, m.
    normal : tuple of float
        Outward unit normal in the part frame.
    up : tuple of float
        In-plane reference direction; mating faces align their ``up`` at rotation 0.
    """

    segment: str
    origin: tuple[float, float, float]
    normal: tuple[float, float, float]
    up: tuple[float, float, float]


@dataclass(frozen=True)
class PartType:
    """A module (active, one hinge) or a passive part.

    Parameters
    ----------
    name : str
        Type name used in morphology files.
    blocks : dict
        Segment name -> tuple of :class:`Block` (part frame = frame of segment ``a`` at q = 0).
    faces : dict
        Face name -> :class:`Face`.
    face_ring : tuple of str
        Faces in cyclic order around the part, used to contract passive hubs in the CPG graph.
    rotation_step_deg : float
        Allowed grid of connection rotations about the connection axis, deg.
    servo : ServoSpec or None
        Servo of the hinge; None for passive parts.
    hinge_origin, hinge_axis : tuple of float
        Hinge line in the part frame (segment ``b`` rotates about it relative to ``a``).
    """

    name: str
    blocks: dict[str, tuple[Block, ...]]
    faces: dict[str, Face]
    face_ring: tuple[str, ...] = ()
    rotation_step_deg: float = 90.0
    servo: ServoSpec | None = None
    hinge_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    hinge_axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    color: tuple[float, float, float] = field(default=(0.9, 0.6, 0.1))

    @property
    def active(self) -> bool:
        """True for a module with an actuated hinge."""
        return self.servo is not None

    @property
    def mass(self) -> float:
        """Total mass, kg."""
        return sum(b.mass for blks in self.blocks.values() for b in blks)


def _box_faces(seg: str, prefix: str, cx: float, lx: float, w: float, h: float) -> dict:
    """Side faces (top, bottom, left, right) of a box segment centred at x = cx."""
    return {
        f"{prefix}_top": Face(seg, (cx, 0.0, h / 2), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)),
        f"{prefix}_bottom": Face(seg, (cx, 0.0, -h / 2), (0.0, 0.0, -1.0), (1.0, 0.0, 0.0)),
        f"{prefix}_left": Face(seg, (cx, w / 2, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
        f"{prefix}_right": Face(seg, (cx, -w / 2, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    }


def hinged_module(
    name: str,
    length_a: float,
    length_b: float,
    width: float,
    height: float,
    mass_a: float,
    mass_b: float,
    servo: ServoSpec,
    rotation_step_deg: float,
) -> PartType:
    """Two boxes joined by a hinge along +y through the origin (segment a at -x, b at +x).

    Parameters
    ----------
    name : str
        Type name.
    length_a, length_b : float
        Lengths of the two segments along the module axis x, m.
    width, height : float
        Section, along the hinge axis y and along z, m.
    mass_a, mass_b : float
        Segment masses, kg.
    servo : ServoSpec
        Hinge servo.
    rotation_step_deg : float
        Connection rotation grid, deg.

    Returns
    -------
    PartType
    """
    ca, cb = -length_a / 2, length_b / 2
    faces = {
        "a_end": Face("a", (-length_a, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
        "b_end": Face("b", (length_b, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    }
    faces.update(_box_faces("a", "a", ca, length_a, width, height))
    faces.update(_box_faces("b", "b", cb, length_b, width, height))
    blocks = {
        "a": (Block((ca, 0.0, 0.0), (length_a, width, height), mass_a),),
        "b": (Block((cb, 0.0, 0.0), (length_b, width, height), mass_b),),
    }
    return PartType(name, blocks, faces, ("a_end", "b_end"), rotation_step_deg, servo)


def y1_module(
    edge: float = 0.052,
    mass: float = 0.055,
    servo_side_fraction: float = 0.8,
    servo: ServoSpec = FUTABA_S3003,
) -> PartType:
    """Y1 module: a cube of two U-shaped halves joined by one hinge (thesis).

    Parameters
    ----------
    edge : float
        Cube edge, m (52 mm, thesis).
    mass : float
        Module mass, kg ((R) 0.05-0.06 kg).
    servo_side_fraction : float
        Share of the mass in half ``a`` that holds the servo (R): the S3003 weighs 37 g
        (datasheet), plus half of the printed body, gives about 0.8 of 55 g.
    servo : ServoSpec
        Hinge servo (Futaba S3003 by default).

    Returns
    -------
    PartType
    """
    return hinged_module(
        "y1",
        edge / 2,
        edge / 2,
        edge,
        edge,
        mass * servo_side_fraction,
        mass * (1.0 - servo_side_fraction),
        servo,
        90.0,
    )


def yamor_module(
    length: float = 0.094,
    lever_length: float = 0.044,
    width: float = 0.045,
    height: float = 0.050,
    mass: float = 0.25,
    body_fraction: float = 0.7,
    servo: ServoSpec = YAMOR_SERVO,
) -> PartType:
    """YaMoR module: a servo body and a lever joined by a hinge (paper).

    Parameters
    ----------
    length : float
        Length including the lever, m (94 mm).
    lever_length : float
        Length of the lever segment ``b``, m (R).
    width, height : float
        Section, m (45 x 50 mm).
    mass : float
        Module mass, kg (0.25 kg).
    body_fraction : float
        Share of the mass in the servo body (segment ``a``) (R).
    servo : ServoSpec
        Hinge servo.

    Returns
    -------
    PartType
    """
    return hinged_module(
        "yamor",
        length - lever_length,
        lever_length,
        width,
        height,
        mass * body_fraction,
        mass * (1.0 - body_fraction),
        servo,
        15.0,
    )


def hub(name: str, sides: int, width: float, height: float, mass: float, step: float) -> PartType:
    """Passive regular prism connector; face ``fk`` has its normal at 360 k / sides deg.

    Parameters
    ----------
    name : str
        Type name.
    sides : int
        Number of faces (3 or more).
    width : float
        Face width, m (the apothem is width / (2 tan(pi / sides))).
    height : float
        Prism height, m.
    mass : float
        Mass, kg (R).
    step : float
        Connection rotation grid, deg.

    Returns
    -------
    PartType
    """
    apothem = width / (2 * math.tan(math.pi / sides))
    faces = {}
    for k in range(sides):
        ang = 2 * math.pi * k / sides
        n = (math.cos(ang), math.sin(ang), 0.0)
        faces[f"f{k}"] = Face("a", (apothem * n[0], apothem * n[1], 0.0), n, (0.0, 0.0, 1.0))
    faces["top"] = Face("a", (0.0, 0.0, height / 2), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))
    faces["bottom"] = Face("a", (0.0, 0.0, -height / 2), (0.0, 0.0, -1.0), (1.0, 0.0, 0.0))
    block = Block((0.0, 0.0, 0.0), (apothem, apothem, height), mass, sides)
    ring = tuple(f"f{k}" for k in range(sides))
    return PartType(name, {"a": (block,)}, faces, ring, step, None, color=(0.5, 0.5, 0.5))


def passive_box(name: str, length: float, width: float, height: float, mass: float) -> PartType:
    """Passive box (an inactive module or a leg extension) with faces like a module's."""
    faces = {
        "a_end": Face("a", (-length / 2, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
        "b_end": Face("a", (length / 2, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    }
    faces.update(_box_faces("a", "a", 0.0, length, width, height))
    block = Block((0.0, 0.0, 0.0), (length, width, height), mass)
    return PartType(name, {"a": (block,)}, faces, ("a_end", "b_end"), 15.0, None)


FACTORIES = {
    "y1": y1_module,
    "yamor": yamor_module,
    "y1_hub3": lambda width=0.052, height=0.052, mass=0.01: hub(
        "y1_hub3", 3, width, height, mass, 90.0
    ),
    "y1_hub4": lambda width=0.052, height=0.052, mass=0.015: hub(
        "y1_hub4", 4, width, height, mass, 90.0
    ),
    "yamor_hub3": lambda width=0.045, height=0.050, mass=0.03: hub(
        "yamor_hub3", 3, width, height, mass, 15.0
    ),
    "yamor_shell": lambda width=0.050, height=0.050, mass=0.08: hub(
        "yamor_shell", 4, width, height, mass, 15.0
    ),
    "yamor_passive": lambda length=0.094, width=0.045, height=0.050, mass=0.12: passive_box(
        "yamor_passive", length, width, height, mass
    ),
    "yamor_extension": lambda length=0.05, width=0.045, height=0.050, mass=0.03: passive_box(
        "yamor_extension", length, width, height, mass
    ),
}


def make_part_type(type_name: str, overrides: dict, source: str) -> PartType:
    """Build a part type from its name and parameter overrides.

    Raises
    ------
    MorphologyError
        Unknown type or unknown/invalid parameter.
    """
    if type_name not in FACTORIES:
        raise MorphologyError(
            f"{source}: unknown module type {type_name!r}; known types: {sorted(FACTORIES)}"
        )
    if not isinstance(overrides, dict):
        raise MorphologyError(f"{source}: [types.{type_name}] must be a table, got {overrides!r}")
    overrides = dict(overrides)
    servo_over = overrides.pop("servo", None)
    for key, value in overrides.items():
        low, strict, unit = _PART_RANGES.get(key, (None, False, ""))
        _check_value(f"[types.{type_name}] {key}", value, low, strict, unit, MorphologyError,
                     source)
        if key in _FRACTIONS and not value < 1:
            raise MorphologyError(
                f"{source}: [types.{type_name}] {key} = {value!r} must be below 1 (a share)"
            )
    if isinstance(servo_over, dict):
        for key, value in servo_over.items():
            if key in _SERVO_RANGES:
                low, strict, unit = _SERVO_RANGES[key]
                _check_value(f"[types.{type_name}.servo] {key}", value, low, strict, unit,
                             MorphologyError, source)
    try:
        part = FACTORIES[type_name](**overrides)
        if servo_over is not None:
            if part.servo is None or not isinstance(servo_over, dict):
                raise TypeError("'servo' must be a table and the type must be active")
            servo = dataclasses.replace(part.servo, **servo_over)
            part = dataclasses.replace(part, servo=servo)
        return part
    except TypeError as exc:
        raise MorphologyError(
            f"{source}: invalid parameters {sorted(overrides)} for type {type_name!r}: {exc}"
        ) from exc
    except SettingsError as exc:
        raise MorphologyError(f"{source}: [types.{type_name}.servo]: {exc}") from exc

