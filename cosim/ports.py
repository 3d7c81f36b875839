"""Ports: named, typed connection points of a component."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DTYPES", "Port", "split_address"]

#: Value types a port can carry: numpy dtype names, plus ``"str"`` and ``"bytes"`` (object
#: arrays of Python strings / byte strings, e.g. FMI String and Binary variables).
DTYPES = (
    "float64", "float32", "int8", "uint8", "int16", "uint16", "int32", "uint32",
    "int64", "uint64", "bool", "str", "bytes",
)  # fmt: skip


@dataclass(frozen=True)
class Port:
    """A component input or output.

    Parameters
    ----------
    name
        Port name, unique among the component's inputs (or outputs).
    shape
        Number of float values carried (a flat vector).
    unit
        Physical unit as text, e.g. ``"rad"``, ``"rad/s"``, ``"m"``; ``""`` dimensionless.
        Links only join ports with equal units.
    description
        One line for humans.
    dtype
        Value type, one of :data:`DTYPES` (default ``"float64"``). Links carry values as
        float64, exact for integers up to 2**53; ``"str"`` and ``"bytes"`` ports are read and
        written directly, not through links.
    """

    name: str
    shape: int = 1
    unit: str = ""
    description: str = ""
    dtype: str = "float64"

    def __post_init__(self) -> None:
        if not self.name or "." in self.name:
            raise ValueError(f"port name must be non-empty and contain no '.', got {self.name!r}")
        if int(self.shape) < 1:
            raise ValueError(f"port {self.name!r}: shape must be >= 1, got {self.shape}")
        if self.dtype not in DTYPES:
            raise ValueError(
                f"port {self.name!r}: dtype must be one of {DTYPES}, got {self.dtype!r}"
            )

    def zeros(self) -> np.ndarray:
        """A new value array of this port: zeros, ``False``, ``""`` or ``b""`` by dtype."""
        if self.dtype in ("str", "bytes"):
            return np.full(int(self.shape), "" if self.dtype == "str" else b"", dtype=object)
        return np.zeros(int(self.shape), dtype=self.dtype)


def split_address(address: str) -> tuple[str, str]:
    """Split ``"component.port"`` into its two names (the last ``.`` separates them)."""
    comp, sep, port = address.rpartition(".")
    if not sep or not comp or not port:
        raise ValueError(f"port address must look like 'component.port', got {address!r}")
    return comp, port
