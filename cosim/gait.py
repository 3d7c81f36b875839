"""Gait parameters of a distributed CPG on a robot's connection graph, and their defaults.

A gait gives every active module a desired amplitude ``R_i`` (rad), offset ``X_i`` (rad) and
phase ``psi_i`` (rad), plus a common frequency and coupling weight. The coupling biases are
``varphi_ij = psi_j - psi_i`` along every mechanical connection, which is loop-consistent by
construction (the Y-bot's head-head-spine triangle needs that). The limit cycle is then
``theta_i(t) = X_i + R_i cos(2 pi f t + psi_i + phi_0)`` (paper eqs. 5-6).
"""

from __future__ import annotations

import json
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from loco_io import read_text
from oscillators import CpgNetwork, from_connection_graph

from .errors import ScenarioError

__all__ = ["DEFAULT_GAITS", "Gait", "default_gait", "load_gait"]  # noqa: F822 (lazy)


@dataclass(frozen=True)
class Gait:
    """Per-module targets of a CPG gait.

    Parameters
    ----------
    frequency
        Common oscillation frequency (Hz).
    amplitude, offset, phase
        ``R_i``, ``X_i``, ``psi_i`` per module in the robot's module order (rad).
    weight
        Coupling weight ``w_ij`` (1/s), 5 in the paper.
    a_r, a_x
        Amplitude and offset convergence gains (1/s), 20 in the paper.
    """

    frequency: float
    amplitude: tuple[float, ...]
    offset: tuple[float, ...]
    phase: tuple[float, ...]
    weight: float = 5.0
    a_r: float = 20.0
    a_x: float = 20.0

    def __post_init__(self) -> None:
        n = len(self.amplitude)
        if len(self.offset) != n or len(self.phase) != n:
            raise ScenarioError(
                f"gait: amplitude, offset and phase need one value per module; got lengths "
                f"{n}, {len(self.offset)}, {len(self.phase)}"
            )
        for name in ("amplitude", "offset", "phase"):
            for k, v in enumerate(getattr(self, name)):
                if not _is_number(v) or not math.isfinite(v):
                    raise ScenarioError(f"gait: {name}[{k}] must be a finite number, got {v!r}")
        for name in ("frequency", "weight", "a_r", "a_x"):
            v = getattr(self, name)
            if not _is_number(v) or not math.isfinite(v):
                raise ScenarioError(f"gait: {name} must be a finite number, got {v!r}")
        if self.frequency <= 0:
            raise ScenarioError(f"gait: frequency must be > 0 Hz, got {self.frequency!r}")
        if any(a < 0 for a in self.amplitude):
            raise ScenarioError(f"gait: amplitudes must be >= 0 rad, got {self.amplitude}")
        if self.weight < 0:
            raise ScenarioError(f"gait: weight must be >= 0 1/s, got {self.weight}")
        for name in ("a_r", "a_x"):
            if getattr(self, name) <= 0:
                raise ScenarioError(
                    f"gait: {name} must be > 0 1/s (convergence gain), got {getattr(self, name)}"
                )

    @property
    def omega(self) -> float:
        """Angular frequency (rad/s)."""
        return 2 * math.pi * self.frequency

    def network(
        self, nodes: Sequence[str], edges: Sequence[tuple[str, str]]
    ) -> tuple[CpgNetwork, np.ndarray]:
        """CPG on the connection graph and its parameter vector."""
        nodes = tuple(nodes)
        if len(nodes) != len(self.amplitude):
            raise ScenarioError(
                f"gait has {len(self.amplitude)} modules but the robot has {len(nodes)} "
                f"active modules {list(nodes)}"
            )
        psi = dict(zip(nodes, self.phase, strict=True))
        bias = {(i, j): psi[j] - psi[i] for i, j in edges}
        graph = from_connection_graph(nodes, edges, self.weight, bias)
        net = CpgNetwork(graph)
        p = net.parameters(
            omega=self.omega,
            amplitude=list(self.amplitude),
            offset=list(self.offset),
            a_r=self.a_r,
            a_x=self.a_x,
        )
        return net, p

    def as_dict(self) -> dict:
        """Plain dict (JSON/TOML ready)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}

    @classmethod
    def from_mapping(cls, data: Mapping, where: str = "gait") -> Gait:
        """Build from a mapping with the field names; scalars broadcast to ``n`` modules."""
        known = {"frequency", "amplitude", "offset", "phase", "weight", "a_r", "a_x"}
        unknown = set(data) - known
        if unknown:
            raise ScenarioError(
                f"{where}: unknown gait keys {sorted(unknown)}; known {sorted(known)}"
            )
        if "frequency" not in data or "amplitude" not in data:
            raise ScenarioError(f"{where}: a gait needs at least 'frequency' and 'amplitude'")
        amp = data["amplitude"]
        n = len(amp) if isinstance(amp, Sequence) else None

        def num(key: str, v) -> float:
            if not _is_number(v):
                raise ScenarioError(f"{where}: gait {key} must be a number, got {v!r}")
            return float(v)

        def vec(key: str, default: float) -> tuple[float, ...]:
            v = data.get(key, default)
            if isinstance(v, Sequence) and not isinstance(v, str):
                return tuple(num(f"{key}[{k}]", x) for k, x in enumerate(v))
            if n is None:
                raise ScenarioError(f"{where}: give 'amplitude' as a list (one per module)")
            return (num(key, v),) * n

        try:
            return cls(
                frequency=num("frequency", data["frequency"]),
                amplitude=vec("amplitude", 0.0),
                offset=vec("offset", 0.0),
                phase=vec("phase", 0.0),
                weight=num("weight", data.get("weight", 5.0)),
                a_r=num("a_r", data.get("a_r", 20.0)),
                a_x=num("a_x", data.get("a_x", 20.0)),
            )
        except ScenarioError as e:
            if str(e).startswith(where):
                raise
            raise ScenarioError(f"{where}: {e}") from e


def _is_number(v) -> bool:
    return isinstance(v, int | float | np.integer | np.floating) and not isinstance(v, bool)


def _default_gaits() -> dict[str, Gait]:
    """The ``[cpg]`` gaits of the gait sets registered in :data:`multibody.GAITS`."""
    from multibody import GAITS

    out = {}
    for name in GAITS.names():
        gs = GAITS.make(name)
        if gs.cpg is not None:
            out[name] = Gait.from_mapping(gs.cpg, where=f"{gs.source}: cpg")
    return out


def __getattr__(name: str):
    # DEFAULT_GAITS: built on first use, so that importing cosim does not import Exudyn
    if name == "DEFAULT_GAITS":
        return _default_gaits()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def default_gait(morphology_name: str, n_modules: int) -> Gait:
    """The morphology's CPG gait (its gait file's ``[cpg]``), else a travelling wave.

    Default gaits are data beside the morphology files (``multibody/morphologies/
    <name>.gaits.toml``, registered in :data:`multibody.GAITS`); the Y-bot's was found by a
    random + local search on the real Exudyn plant (docs/cosim.md). The fallback is 0.5 Hz,
    0.5 rad amplitude, zero offsets, phases ``2 pi k / n``.
    """
    from multibody import GAITS

    if morphology_name in GAITS:
        gs = GAITS.make(morphology_name)
        if gs.cpg is not None:
            g = Gait.from_mapping(gs.cpg, where=f"{gs.source}: cpg")
            if len(g.amplitude) == n_modules:
                return g
    return Gait(
        frequency=0.5,
        amplitude=(0.5,) * n_modules,
        offset=(0.0,) * n_modules,
        phase=tuple(2 * math.pi * k / n_modules for k in range(n_modules)),
    )


def load_gait(path: str | Path) -> Gait:
    """Read a gait from a TOML or JSON file (``[gait]`` table or top-level keys)."""
    path = Path(path)
    text = read_text(path, "--params", ScenarioError)
    try:
        data = json.loads(text) if path.suffix == ".json" else tomllib.loads(text)
    except (ValueError, tomllib.TOMLDecodeError) as e:
        raise ScenarioError(
            f"--params {str(path)!r}: not valid {'JSON' if path.suffix == '.json' else 'TOML'}"
            f" ({e})"
        ) from e
    return Gait.from_mapping(data.get("gait", data), where=str(path))
