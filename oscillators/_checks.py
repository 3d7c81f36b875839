"""One place for validating numeric inputs (shape and finiteness) with clear messages."""

from __future__ import annotations

import numpy as np

from .errors import ParameterError


def finite_vector(value: object, n: int, name: str, detail: str = "") -> np.ndarray:
    """``value`` as a float vector of shape ``(n,)``, or :class:`ParameterError`.

    ``detail`` explains the expected length (e.g. "5 states x 3 oscillators").
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 2 and 1 in arr.shape:
        arr = arr.ravel()
    if arr.shape != (n,):
        extra = f" ({detail})" if detail else ""
        raise ParameterError(f"{name} must have shape ({n},){extra}, got {np.shape(value)}")
    if not np.all(np.isfinite(arr)):
        bad = np.flatnonzero(~np.isfinite(arr)).tolist()
        raise ParameterError(f"{name} has non-finite entries at positions {bad}")
    return arr
