"""A scaled polynomial map reading -> angle with an optional direction (hysteresis) term.

    u     = (P - reading_mean) / reading_scale                    (feature scaling)
    S(P)  = sum_k c_k u**k + h * s                                 (thesis eq. 5.1 for degree 4)

with ``s = +1`` for an ``up`` sweep, ``-1`` for ``down`` and ``0`` when unknown. Outside the
working range ``[reading_min, reading_max]`` the map continues linearly with its end slopes, so
it stays monotonic and invertible for any input.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.polynomial import Polynomial
from numpy.typing import ArrayLike, NDArray

from identification.errors import CalibrationRangeError, FitError, ModelError

Direction = str | None


def direction_sign(direction: ArrayLike | None, size: int | None = None) -> NDArray[np.float64]:
    """Map ``"up"``/``"down"``/``None`` (scalar or array) to +1/-1/0."""
    if direction is None:
        return np.zeros(() if size is None else size)
    d = np.asarray(direction)
    bad = set(np.unique(d).tolist()) - {"up", "down"}
    if bad:
        raise ModelError(f"direction must be 'up', 'down' or None, got {sorted(bad)}")
    return np.where(d == "up", 1.0, -1.0)


@dataclass(frozen=True)
class PolynomialMap:
    """Reading (counts) -> angle (deg) polynomial in a scaled reading.

    Parameters
    ----------
    coefficients : tuple of float
        Coefficients ``c_k`` (deg) of powers of the scaled reading, lowest first.
    reading_mean, reading_scale : float
        Feature scaling (counts).
    reading_min, reading_max : float
        Working range of the fit (counts).
    hysteresis_deg : float
        Direction term ``h`` (deg); 0 when the fit has none.
    """

    coefficients: tuple[float, ...]
    reading_mean: float
    reading_scale: float
    reading_min: float
    reading_max: float
    hysteresis_deg: float = 0.0

    def __post_init__(self) -> None:
        if len(self.coefficients) < 2:
            raise ModelError("a PolynomialMap needs degree >= 1")
        if not self.reading_scale > 0 or not self.reading_max > self.reading_min:
            raise ModelError(
                f"need reading_scale > 0 and reading_max > reading_min, got "
                f"{self.reading_scale}, [{self.reading_min}, {self.reading_max}]"
            )

    @property
    def degree(self) -> int:
        """Polynomial degree."""
        return len(self.coefficients) - 1

    @cached_property
    def _poly(self) -> Polynomial:
        return Polynomial(self.coefficients)

    @cached_property
    def _dpoly(self) -> Polynomial:
        return self._poly.deriv()

    @cached_property
    def _end_slopes(self) -> tuple[float, float]:
        return float(self.slope(self.reading_min)), float(self.slope(self.reading_max))

    def _u(self, reading: ArrayLike) -> NDArray[np.float64]:
        return (np.asarray(reading, dtype=float) - self.reading_mean) / self.reading_scale

    @property
    def unscaled_coefficients(self) -> tuple[float, ...]:
        """Weights ``w_k`` of thesis eq. 5.1, ``S = sum_k w_k P**k`` (deg / count**k)."""
        u = Polynomial([-self.reading_mean / self.reading_scale, 1.0 / self.reading_scale])
        return tuple(float(c) for c in self._poly(u).coef)

    def _core(self, reading: ArrayLike) -> NDArray[np.float64]:
        """Angle without the direction term, linear continuation outside the range (deg)."""
        p = np.asarray(reading, dtype=float)
        lo, hi = self.reading_min, self.reading_max
        inside = self._poly(self._u(np.clip(p, lo, hi)))
        slope_lo, slope_hi = self._end_slopes
        return (
            inside
            + np.where(p < lo, slope_lo * (p - lo), 0.0)
            + np.where(p > hi, slope_hi * (p - hi), 0.0)
        )

    def slope(self, reading: ArrayLike) -> NDArray[np.float64] | float:
        """Derivative dS/dP (deg/count) of the polynomial at ``reading``."""
        value = self._dpoly(self._u(reading)) / self.reading_scale
        return float(value) if np.ndim(value) == 0 else value

    def reading_to_angle(
        self, reading: ArrayLike, direction: ArrayLike | None = None, *, extrapolate: bool = True
    ) -> NDArray[np.float64] | float:
        """Angle (deg) from reading (counts); ``direction`` ``"up"``/``"down"``/None.

        With ``extrapolate=False`` a reading outside the working range raises
        :class:`CalibrationRangeError`; otherwise the map continues linearly.
        """
        p = np.asarray(reading, dtype=float)
        if not extrapolate:
            self._check_range(p, self.reading_min, self.reading_max, "reading", "counts")
        out = self._core(p) + self.hysteresis_deg * direction_sign(direction, None)
        return float(out) if np.ndim(out) == 0 else out

    def _check_range(self, values: NDArray, lo: float, hi: float, name: str, unit: str) -> None:
        lo, hi = min(lo, hi), max(lo, hi)
        bad = values[(values < lo) | (values > hi) | ~np.isfinite(values)]
        if bad.size:
            raise CalibrationRangeError(
                f"{name} {bad.ravel()[0]:.6g} {unit} is outside the calibrated range "
                f"[{lo:.6g}, {hi:.6g}] {unit}; recalibrate over a wider sweep or pass "
                "extrapolate=True to continue the map linearly"
            )

    def angle_to_reading(
        self, angle_deg: ArrayLike, direction: ArrayLike | None = None, *, extrapolate: bool = True
    ) -> NDArray[np.float64] | float:
        """Reading (counts) whose calibrated angle is ``angle_deg`` (deg); needs monotonicity.

        Solved by vectorised bisection inside the working range (to 1e-10 counts) and in closed
        form on the linear continuations; ``extrapolate=False`` raises
        :class:`CalibrationRangeError` for angles beyond the working range instead.
        """
        target = np.asarray(angle_deg, dtype=float) - self.hysteresis_deg * direction_sign(
            direction, None
        )
        lo, hi = self.reading_min, self.reading_max
        s_lo, s_hi = float(self._core(lo)), float(self._core(hi))
        if not extrapolate:
            self._check_range(target, s_lo, s_hi, "angle", "deg")
        sign = 1.0 if s_hi > s_lo else -1.0
        a = np.full(target.shape, lo)
        b = np.full(target.shape, hi)
        for _ in range(64):  # mid stays inside the range: the polynomial itself is the map
            mid = 0.5 * (a + b)
            below = sign * (self._poly(self._u(mid)) - target) < 0
            a = np.where(below, mid, a)
            b = np.where(below, b, mid)
        out = 0.5 * (a + b)
        out = np.where(sign * (target - s_lo) < 0, lo + (target - s_lo) / self.slope(lo), out)
        out = np.where(sign * (target - s_hi) > 0, hi + (target - s_hi) / self.slope(hi), out)
        out = np.where(np.isfinite(target), out, np.nan)  # NaN in, NaN out
        return float(out) if np.ndim(out) == 0 else out

    def check_monotonic(self) -> MonotonicityReport:
        """Check the polynomial is strictly monotonic over the working range.

        Returns
        -------
        MonotonicityReport
            Slopes at a dense grid, derivative roots inside the range, round-trip error.
        """
        grid = np.linspace(self.reading_min, self.reading_max, 2001)
        slopes = np.asarray(self.slope(grid))
        deriv = self._poly.deriv()
        # drop negligible leading terms: they make the companion-matrix roots meaningless
        deriv = deriv.trim(1e-12 * float(np.max(np.abs(deriv.coef))) if deriv.coef.any() else 0)
        roots = deriv.roots() if deriv.degree() > 0 else np.array([], dtype=complex)
        real_u = roots[np.abs(roots.imag) < 1e-9].real
        # keep true turning points only: the slope must vanish there, relative to its size
        scale = float(np.max(np.abs(slopes))) * self.reading_scale or 1.0
        real_u = real_u[np.abs(deriv(real_u)) <= 1e-8 * scale]
        real = real_u * self.reading_scale + self.reading_mean
        inside = real[(real > self.reading_min) & (real < self.reading_max)]
        monotonic = bool(inside.size == 0 and (np.all(slopes > 0) or np.all(slopes < 0)))
        roundtrip = 0.0
        if monotonic:
            back = np.asarray(self.angle_to_reading(self.reading_to_angle(grid)))
            roundtrip = float(np.max(np.abs(back - grid)))
        return MonotonicityReport(
            monotonic=monotonic,
            increasing=bool(np.all(slopes > 0)),
            min_slope=float(slopes.min()),
            max_slope=float(slopes.max()),
            turning_points=tuple(float(v) for v in np.sort(inside)),
            roundtrip_error=roundtrip,
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready representation."""
        return {
            "degree": self.degree,
            "coefficients_scaled": list(self.coefficients),
            "reading_mean": self.reading_mean,
            "reading_scale": self.reading_scale,
            "reading_range": [self.reading_min, self.reading_max],
            "hysteresis_deg": self.hysteresis_deg,
            "weights_unscaled": list(self.unscaled_coefficients),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PolynomialMap:
        """Inverse of :meth:`to_dict` (``weights_unscaled`` is informative only)."""
        lo, hi = data["reading_range"]
        return cls(
            coefficients=tuple(float(c) for c in data["coefficients_scaled"]),
            reading_mean=float(data["reading_mean"]),
            reading_scale=float(data["reading_scale"]),
            reading_min=float(lo),
            reading_max=float(hi),
            hysteresis_deg=float(data.get("hysteresis_deg", 0.0)),
        )


@dataclass(frozen=True)
class MonotonicityReport:
    """Result of :meth:`PolynomialMap.check_monotonic`.

    Attributes
    ----------
    monotonic : bool
        Strictly monotonic over the working range.
    increasing : bool
        Slope positive everywhere in the range.
    min_slope, max_slope : float
        Extreme slopes dS/dP over the range (deg/count).
    turning_points : tuple of float
        Readings (counts) inside the range where the slope vanishes.
    roundtrip_error : float
        Max |angle_to_reading(reading_to_angle(P)) - P| over the range (counts); 0 if not
        monotonic.
    """

    monotonic: bool
    increasing: bool
    min_slope: float
    max_slope: float
    turning_points: tuple[float, ...]
    roundtrip_error: float

    def raise_if_bad(self, what: str, tolerance: float = 1e-6) -> None:
        """Raise :class:`FitError` when not monotonic or not invertible within ``tolerance``."""
        if not self.monotonic:
            raise FitError(
                f"{what} is not monotonic over its working range (slope {self.min_slope:.4g} .. "
                f"{self.max_slope:.4g} deg/count, turning points {self.turning_points}); "
                "use a lower degree or more data"
            )
        if self.roundtrip_error > tolerance:
            raise FitError(
                f"{what} does not invert: round-trip error {self.roundtrip_error:.3g} counts "
                f"exceeds {tolerance:.3g}"
            )
