"""Open-loop sinusoidal gaits (thesis eq. 3.1) and the per-morphology gait files.

A morphology's gaits live beside its description: ``morphologies/<name>.gaits.toml`` holds
``[[validation]]`` entries (1 Hz crawls that validate the solver settings, as
:class:`SineGait`) and optionally a ``[cpg]`` table (the CPG controller's default gait, read
by ``cosim``). Shipped files are registered in :data:`GAITS` under the morphology's name.
"""

from __future__ import annotations

import time
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial
from importlib import resources
from pathlib import Path

import numpy as np

from multibody._morphology import Morphology
from multibody._registry import Registry
from multibody._sim import RobotSim
from multibody.errors import SettingsError

_GAIT_SUFFIX = ".gaits.toml"


@dataclass(frozen=True)
class SineGait:
    """``theta_i(t) = O_i + A_i sin(2 pi f t + phi_i)`` for every joint.

    Parameters
    ----------
    amplitude : tuple of float
        A_i, rad.
    phase : tuple of float
        phi_i, rad.
    frequency : float
        f, Hz.
    offset : tuple of float, optional
        O_i, rad (zeros if empty).
    name : str
        Label for tables.
    """

    amplitude: tuple[float, ...]
    phase: tuple[float, ...]
    frequency: float = 1.0
    offset: tuple[float, ...] = ()
    name: str = ""

    def targets(self, t: float, ramp: float = 1.0) -> np.ndarray:
        """Set-points at time ``t`` (s), amplitudes ramped in linearly over ``ramp`` s, rad."""
        return self.targets_at(np.array([t]), ramp)[0]

    def targets_at(self, times: np.ndarray, ramp: float = 1.0) -> np.ndarray:
        """Set-points at each of ``times`` (s), shape (len(times), n_joints), rad.

        Row ``k`` equals ``targets(times[k], ramp)`` (the same arithmetic, vectorised).
        """
        t = np.asarray(times, float)[:, None]
        scale = np.minimum(1.0, t / ramp) if ramp > 0 else np.ones_like(t)
        a = np.asarray(self.amplitude, float) * scale
        o = np.asarray(self.offset, float) if self.offset else 0.0
        return o + a * np.sin(2 * np.pi * self.frequency * t + np.asarray(self.phase, float))


@dataclass(frozen=True)
class GaitResult:
    """Outcome of :func:`run_gait`.

    Attributes
    ----------
    displacement : ndarray, shape (3,)
        Marker displacement from start to end, m.
    distance : float
        Horizontal crawl distance (norm of the xy displacement), m.
    duration : float
        Simulated time, s.
    wall_time : float
        Wall-clock time of the stepping loop, s.
    real_time_factor : float
        duration / wall_time.
    upright : bool
        Marker part upright at the end.
    """

    displacement: np.ndarray
    distance: float
    duration: float
    wall_time: float
    real_time_factor: float
    upright: bool


def run_gait(
    sim: RobotSim, gait: SineGait, duration: float, macro_step: float = 0.01, ramp: float = 1.0
) -> GaitResult:
    """Reset ``sim`` and drive it open-loop like a co-simulation master would.

    One set-point every ``macro_step``; they reach the solver in blocks of
    :attr:`RobotSim.setpoint_block` (``SimSettings.setpoint_block``, one solver call per
    block, the same commanded angles as one call per set-point).

    Parameters
    ----------
    sim : RobotSim
        The robot.
    gait : SineGait
        Set-point generator (one entry per joint).
    duration : float
        Simulated time, s.
    macro_step : float
        Interval between set-point updates, s.
    ramp : float
        Amplitude ramp-in time, s.

    Returns
    -------
    GaitResult
    """
    if len(gait.amplitude) != sim.n_joints or len(gait.phase) != sim.n_joints:
        raise SettingsError(
            f"gait {gait.name!r} has {len(gait.amplitude)} amplitudes / {len(gait.phase)} "
            f"phases, robot {sim.morphology.name!r} has {sim.n_joints} joints"
        )
    sim.reset()
    p0 = sim.read_sensors().marker_position
    n = int(round(duration / macro_step))
    block = sim.setpoint_block
    t0 = time.perf_counter()
    for k0 in range(0, n, block):
        times = np.arange(k0, min(n, k0 + block)) * macro_step
        sim.advance_setpoints(gait.targets_at(times, ramp), macro_step)
    wall = time.perf_counter() - t0
    s = sim.read_sensors()
    d = s.marker_position - p0
    return GaitResult(
        d, float(np.hypot(d[0], d[1])), n * macro_step, wall, n * macro_step / wall, s.upright
    )


@dataclass(frozen=True)
class GaitSet:
    """The gaits of one morphology, read from its gait file.

    Attributes
    ----------
    morphology : str
        Name of the morphology (joint order of the gaits).
    validation : tuple of SineGait
        Open-loop crawls that validate settings on this robot (may be empty).
    cpg : dict or None
        The CPG controller's default gait as plain data (``frequency`` Hz, ``amplitude``,
        ``offset``, ``phase`` rad per module, ...), interpreted by ``cosim.Gait``.
    source : str
        Where it was read from.
    """

    morphology: str
    validation: tuple[SineGait, ...] = ()
    cpg: Mapping[str, object] | None = None
    source: str = "<memory>"


def parse_gait_set(data: Mapping, morphology: str, source: str = "<memory>") -> GaitSet:
    """Validate a parsed gait file (``[[validation]]`` entries, ``[cpg]`` table).

    Parameters
    ----------
    data : mapping
        Parsed TOML content.
    morphology : str
        Name of the robot the gaits drive.
    source : str
        Where it came from, for messages.

    Returns
    -------
    GaitSet
    """
    unknown = set(data) - {"validation", "cpg"}
    if unknown:
        raise SettingsError(f"{source}: unknown keys {sorted(unknown)}; known: cpg, validation")
    raw = data.get("validation", [])
    if not isinstance(raw, list):
        raise SettingsError(f"{source}: 'validation' must be an array of tables [[validation]]")
    gaits = []
    for i, g in enumerate(raw):
        where = f"{source}: validation[{i}]"
        if not isinstance(g, Mapping) or not {"amplitude", "phase"} <= set(g):
            raise SettingsError(f"{where}: needs 'amplitude' and 'phase' (rad), got {g!r}")
        bad = set(g) - {"name", "frequency", "amplitude", "phase", "offset"}
        if bad:
            raise SettingsError(f"{where}: unknown keys {sorted(bad)}")
        try:
            amp = tuple(float(x) for x in g["amplitude"])
            phase = tuple(float(x) for x in g["phase"])
            offset = tuple(float(x) for x in g.get("offset", ()))
            freq = float(g.get("frequency", 1.0))
        except (TypeError, ValueError) as exc:
            raise SettingsError(f"{where}: amplitude, phase, offset need numbers ({exc})") from None
        if len(phase) != len(amp) or (offset and len(offset) != len(amp)):
            raise SettingsError(f"{where}: amplitude, phase and offset need equal lengths")
        gaits.append(SineGait(amp, phase, freq, offset, str(g.get("name", f"gait {i}"))))
    cpg = data.get("cpg")
    if cpg is not None and not isinstance(cpg, Mapping):
        raise SettingsError(f"{source}: 'cpg' must be a table [cpg]")
    return GaitSet(morphology, tuple(gaits), None if cpg is None else dict(cpg), source)


def load_gait_set(path: str | Path, morphology: str | None = None) -> GaitSet:
    """Read a gait file; ``morphology`` defaults to the file name before ``.gaits.toml``."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise SettingsError(f"gait file {str(p)!r}: cannot read it ({exc})") from None
    name = morphology or p.name.removesuffix(_GAIT_SUFFIX).removesuffix(".toml")
    return _parse_text(text, name, str(p))


def _parse_text(text: str, morphology: str, source: str) -> GaitSet:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SettingsError(f"{source}: cannot parse: {exc}") from None
    return parse_gait_set(data, morphology, source)


def _load_builtin(name: str) -> GaitSet:
    res = resources.files("multibody") / "morphologies" / f"{name}{_GAIT_SUFFIX}"
    return _parse_text(res.read_text(encoding="utf-8"), name, f"multibody/morphologies/{res.name}")


#: Gait sets by morphology name; every shipped ``<name>.gaits.toml`` is registered.
GAITS: Registry[GaitSet] = Registry("gait set", SettingsError)
for _res in (resources.files("multibody") / "morphologies").iterdir():
    if _res.name.endswith(_GAIT_SUFFIX):
        _name = _res.name.removesuffix(_GAIT_SUFFIX)
        GAITS.register(_name, partial(_load_builtin, _name))


def validation_gaits(name: str) -> tuple[SineGait, ...]:
    """Four or more distinct 1 Hz crawling gaits used to validate settings on ``name``.

    Read from the gait set registered in :data:`GAITS` (shipped: ``minibot``, ``ybot`` and
    ``lizard``, phases after the thesis' descriptions).
    """
    gaits = GAITS.make(name).validation
    if not gaits:
        raise SettingsError(f"gait set {name!r} has no validation gaits")
    return gaits


def demo_gait(morph: Morphology) -> SineGait:
    """A gait to look at: the first validation gait if ``morph`` has them, else a 1 Hz wave.

    The wave drives every joint with 0.5 rad and a phase lag of 90 deg from joint to joint.
    """
    try:
        return validation_gaits(morph.name)[0]
    except SettingsError:
        n = len(morph.joint_names)
        phase = tuple(-0.5 * np.pi * k for k in range(n))
        return SineGait((0.5,) * n, phase, 1.0, name="wave")
