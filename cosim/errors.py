"""Exceptions of the co-simulation layer; every one derives from :class:`CosimError`."""

from __future__ import annotations

__all__ = [
    "ComponentContractError",
    "CosimError",
    "DurationError",
    "EvolutionError",
    "FmuError",
    "GraphValidationError",
    "LinkSettingsError",
    "RegistryError",
    "ScenarioError",
    "StateNotSupportedError",
]


class CosimError(Exception):
    """Base class of all errors raised by :mod:`cosim`."""


class DurationError(CosimError, ValueError):
    """A duration string or value could not be understood (e.g. ``--delay 5 ms``)."""


class LinkSettingsError(CosimError, ValueError):
    """Invalid communication-link settings (negative delay, loss outside [0, 1], ...)."""


class GraphValidationError(CosimError):
    """The co-simulation graph has problems; :attr:`problems` lists every one of them."""

    def __init__(self, problems: list[str]) -> None:
        self.problems = list(problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(
            f"the co-simulation graph has {len(self.problems)} problem(s); fix them all and "
            f"run again:\n{lines}"
        )


class ComponentContractError(CosimError):
    """A component breaks the contract of :class:`cosim.Component` (see ``check_component``)."""


class StateNotSupportedError(CosimError):
    """The component cannot save and restore its state."""


class FmuError(CosimError):
    """Building, loading or stepping an FMU failed."""


class ScenarioError(CosimError, ValueError):
    """A scenario file is malformed; the message names the file, key and accepted values."""


class EvolutionError(CosimError, ValueError):
    """Bad evolution settings or gene space, or a checkpoint that does not match the run."""


class RegistryError(CosimError, ValueError):
    """An unknown or duplicate name in a registry (the message lists the valid names)."""
