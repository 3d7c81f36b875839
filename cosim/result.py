"""Result of a co-simulation run: recorded signals, link and component statistics."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import loco_io

__all__ = ["CosimResult", "atomic_write_bytes", "atomic_write_text"]


@dataclass
class CosimResult:
    """What a :meth:`Master.run` produced.

    Attributes
    ----------
    time
        Simulated time reached (s).
    signals
        ``{"comp.port": (t, values)}``, ``t`` (s) shape ``(n,)``, values ``(n, shape)``;
        the first row is the value at time 0.
    links
        ``{"src->dst": counters}`` (see :meth:`LinkStats.as_dict`).
    components
        ``{name: {"n_steps", "wall_time_s", "step_s"}}``.
    trace
        Exchange events if tracing was on.
    wall_time
        Wall time spent in the master loop (s).
    """

    time: float
    signals: dict[str, tuple[np.ndarray, np.ndarray]]
    links: dict[str, dict[str, float]]
    components: dict[str, dict[str, float]]
    trace: list[tuple] = field(default_factory=list)
    wall_time: float = 0.0

    def __getitem__(self, address: str) -> tuple[np.ndarray, np.ndarray]:
        return self.signals[address]

    def link_totals(self) -> dict[str, float]:
        """Sums over all links: sent, delivered, lost, stale; overall loss ratio."""
        keys = ("sent", "delivered", "lost", "stale")
        tot = {k: int(sum(v[k] for v in self.links.values())) for k in keys}
        tot["loss_ratio"] = tot["lost"] / tot["sent"] if tot["sent"] else 0.0
        return tot

    def save_npz(self, path: str | Path) -> Path:
        """Write all signals as ``<address>__t`` / ``<address>`` arrays (atomically)."""
        arrays = {}
        for a, (t, v) in self.signals.items():
            arrays[f"{a}__t"] = t
            arrays[a] = v
        return loco_io.write_npz(path, arrays)

    def summary(self) -> dict:
        """JSON-ready statistics (no signals)."""
        return {
            "time_s": self.time,
            "wall_time_s": self.wall_time,
            "links_total": self.link_totals(),
            "components": self.components,
        }


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (:func:`loco_io.write_text`)."""
    return loco_io.write_text(path, text)


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (:func:`loco_io.write_bytes`)."""
    return loco_io.write_bytes(path, data)


def dump_json(path: str | Path, obj: object) -> Path:
    """Write ``obj`` as indented JSON atomically (numpy scalars/arrays converted)."""
    return loco_io.write_json(path, obj)
