"""Ports: named, typed connection points of a component."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Port", "split_address"]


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
    """

    name: str
    shape: int = 1
    unit: str = ""
    description: str = ""

    def __post_init__(self) -> None:
        if not self.name or "." in self.name:
            raise ValueError(f"port name must be non-empty and contain no '.', got {self.name!r}")
        if int(self.shape) < 1:
            raise ValueError(f"port {self.name!r}: shape must be >= 1, got {self.shape}")


def split_address(address: str) -> tuple[str, str]:
    """Split ``"component.port"`` into its two names (the last ``.`` separates them)."""
    comp, sep, port = address.rpartition(".")
    if not sep or not comp or not port:
        raise ValueError(f"port address must look like 'component.port', got {address!r}")
    return comp, port
