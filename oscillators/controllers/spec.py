"""Named, bounded controller parameters and the flat-vector <-> mapping used by optimisers.

A :class:`ParameterSpec` describes one scalar (name, unit, bounds, default); a
:class:`ParameterLayout` is the ordered tuple of specs of one controller. Optimisers see a
flat vector; people see ``{name: value}``. :meth:`ParameterLayout.validate` is the single
place where user-supplied vectors are checked (length, NaN, bounds), and every error names
the offending parameter.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .errors import ControllerParameterError

__all__ = ["ParameterLayout", "ParameterSpec"]


@dataclass(frozen=True)
class ParameterSpec:
    """One scalar controller parameter.

    Parameters
    ----------
    name
        Unique name within a controller, e.g. ``"A[head]"``.
    unit
        Physical unit (``"rad"``, ``"Hz"``, ``"s"``, ``"1"`` for dimensionless, ...).
    lower, upper
        Inclusive bounds; ``-inf``/``inf`` for none.
    default
        Value used when none is given; must lie within the bounds.
    doc
        One-line meaning, shown in error messages and docs.
    """

    name: str
    unit: str
    lower: float
    upper: float
    default: float
    doc: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            raise ControllerParameterError("ParameterSpec.name must be a non-empty string")
        if math.isnan(self.lower) or math.isnan(self.upper) or self.lower > self.upper:
            raise ControllerParameterError(
                f"parameter {self.name!r}: bounds must satisfy lower <= upper, "
                f"got [{self.lower}, {self.upper}]"
            )
        if not (self.lower <= self.default <= self.upper) or math.isnan(self.default):
            raise ControllerParameterError(
                f"parameter {self.name!r}: default {self.default} lies outside its bounds "
                f"[{self.lower}, {self.upper}] ({self.unit})"
            )

    def renamed(self, name: str) -> ParameterSpec:
        """Copy of this spec under another name (e.g. per module ``A`` -> ``A[head]``)."""
        return ParameterSpec(name, self.unit, self.lower, self.upper, self.default, self.doc)

    def with_bounds(
        self, lower: float, upper: float, default: float | None = None
    ) -> ParameterSpec:
        """Copy with other bounds (and default, clipped into them when not given)."""
        d = min(max(self.default, lower), upper) if default is None else default
        return ParameterSpec(self.name, self.unit, lower, upper, d, self.doc)


class ParameterLayout:
    """Ordered parameter specs of one controller: vector <-> mapping and validation.

    Parameters
    ----------
    specs
        The parameters, in vector order; names must be unique.
    owner
        Name of the owning controller, used in error messages.
    """

    def __init__(self, specs: Iterable[ParameterSpec], owner: str = "controller") -> None:
        self.specs: tuple[ParameterSpec, ...] = tuple(specs)
        self.owner = owner
        self._index = {s.name: k for k, s in enumerate(self.specs)}
        if len(self._index) != len(self.specs):
            seen: set[str] = set()
            dup = [s.name for s in self.specs if s.name in seen or seen.add(s.name)]
            raise ControllerParameterError(f"{owner}: duplicate parameter names {dup}")
        self.lower = np.array([s.lower for s in self.specs], dtype=float)
        self.upper = np.array([s.upper for s in self.specs], dtype=float)

    def __len__(self) -> int:
        return len(self.specs)

    def __iter__(self):
        return iter(self.specs)

    def __repr__(self) -> str:
        return f"ParameterLayout({self.owner!r}, {len(self)} parameters)"

    @property
    def names(self) -> tuple[str, ...]:
        """Parameter names in vector order."""
        return tuple(s.name for s in self.specs)

    def index(self, name: str) -> int:
        """Position of ``name`` in the flat vector."""
        try:
            return self._index[name]
        except KeyError:
            raise ControllerParameterError(
                f"{self.owner}: unknown parameter {name!r}; known: {list(self.names)}"
            ) from None

    def defaults(self) -> np.ndarray:
        """Vector of the default values."""
        return np.array([s.default for s in self.specs], dtype=float)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` arrays, e.g. for ``scipy.optimize`` bounds."""
        return self.lower.copy(), self.upper.copy()

    def to_dict(self, vector: Sequence[float] | np.ndarray) -> dict[str, float]:
        """Named mapping of a (validated) flat vector."""
        v = self.validate(vector)
        return {s.name: float(x) for s, x in zip(self.specs, v, strict=True)}

    def to_vector(
        self, values: Mapping[str, float] | None = None, *, strict: bool = False, **kw: float
    ) -> np.ndarray:
        """Flat vector from ``{name: value}`` (missing names take their default).

        Parameters
        ----------
        values
            Mapping of parameter names to values.
        strict
            Require a value for every parameter instead of falling back to defaults.
        **kw
            More values by keyword (for names that are valid identifiers).
        """
        merged = dict(values or {})
        merged.update(kw)
        v = self.defaults()
        for name, x in merged.items():
            v[self.index(name)] = x
        if strict:
            missing = [n for n in self.names if n not in merged]
            if missing:
                raise ControllerParameterError(f"{self.owner}: no value for {missing}")
        return self.validate(v, where="mapping")

    def validate(self, vector: Sequence[float] | np.ndarray, where: str = "vector") -> np.ndarray:
        """Check length, finiteness and bounds; return a float copy.

        Raises
        ------
        ControllerParameterError
            Naming every offending parameter, its value, its bounds and unit.
        """
        try:
            v = np.array(vector, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ControllerParameterError(
                f"{self.owner}: parameter {where} is not numeric ({exc})"
            ) from None
        if v.shape != (len(self),):
            raise ControllerParameterError(
                f"{self.owner}: parameter {where} must have length {len(self)} "
                f"({', '.join(self.names[:6])}{', ...' if len(self) > 6 else ''}), "
                f"got shape {v.shape}"
            )
        problems = []
        for k in np.flatnonzero(~np.isfinite(v)):
            problems.append(f"{self.names[k]} = {v[k]} (not finite)")
        bad = np.isfinite(v) & ((v < self.lower) | (v > self.upper))
        for k in np.flatnonzero(bad):
            s = self.specs[k]
            problems.append(
                f"{s.name} = {v[k]:.6g} outside [{s.lower:.6g}, {s.upper:.6g}] {s.unit}"
            )
        if problems:
            raise ControllerParameterError(
                f"{self.owner}: invalid parameter {where}: "
                + "; ".join(problems)
                + ". Change these values or pick a controller with other bounds."
            )
        return v

    def validate_batch(self, vectors: np.ndarray, where: str = "population") -> np.ndarray:
        """Validate a population of shape ``(M, n)``; errors name the row."""
        arr = np.atleast_2d(np.asarray(vectors, dtype=float))
        if arr.ndim != 2 or arr.shape[1] != len(self):
            raise ControllerParameterError(
                f"{self.owner}: {where} must have shape (M, {len(self)}), got {arr.shape}"
            )
        ok = np.all(np.isfinite(arr), axis=1) & np.all(
            (arr >= self.lower) & (arr <= self.upper), axis=1
        )
        if not np.all(ok):
            k = int(np.flatnonzero(~ok)[0])
            self.validate(arr[k], where=f"{where} row {k}")
        return arr

    def clip(self, vector: np.ndarray) -> np.ndarray:
        """Project a vector (or population) into the bounds."""
        return np.clip(np.asarray(vector, dtype=float), self.lower, self.upper)
