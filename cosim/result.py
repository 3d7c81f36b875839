"""Result of a co-simulation run: recorded signals, link and component statistics."""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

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
        path = Path(path)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
        os.close(fd)
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)
        os.replace(tmp, path)
        return path

    def summary(self) -> dict:
        """JSON-ready statistics (no signals)."""
        return {
            "time_s": self.time,
            "wall_time_s": self.wall_time,
            "links_total": self.link_totals(),
            "components": self.components,
        }


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file and :func:`os.replace`."""
    return atomic_write_bytes(path, text.encode())


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and :func:`os.replace`."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
    os.replace(tmp, path)
    return path


def dump_json(path: str | Path, obj: object) -> Path:
    """Write ``obj`` as indented JSON atomically (numpy scalars/arrays converted)."""
    return atomic_write_text(path, json.dumps(obj, indent=2, default=_np_default))


def _np_default(o: object):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
