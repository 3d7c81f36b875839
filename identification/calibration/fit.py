"""Fit a :class:`Calibration` from calibration sweeps (thesis section 5.1.2)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from identification.calibration.model import POOLED, Calibration
from identification.calibration.polymap import PolynomialMap
from identification.calibration.regression import (
    fit_polynomial,
    scaled_cost,
    select_degree,
    train_test_split,
)
from identification.errors import FitError
from identification.io.sweeps import SweepData
from identification.noise.potentiometer import breusch_pagan_test, fit_noise_model


@dataclass(frozen=True)
class CalibrationConfig:
    """Settings of :func:`fit_calibration`.

    Parameters
    ----------
    degree : int or None
        Polynomial degree (thesis: 4); None chooses it by cross-validation on the training set
        (pooled over servos; one degree for every map).
    candidate_degrees : tuple of int
        Degrees tried when ``degree`` is None.
    cv_folds : int
        Folds of that cross-validation.
    test_fraction : float
        Held-out share (thesis: 0.2).
    split_seed : int
        Seed of the train/test split.
    per_servo : bool
        One map per servo (True) or one pooled map (False).
    hysteresis : bool
        Fit a direction term (+h deg up, -h deg down).
    noise_degree : int
        Degree of the noise SD polynomial in the angle (1 = linear, the thesis's finding).
    require_monotonic : bool
        Raise :class:`FitError` if a map is not monotonic and invertible on its range.
    method : {"direct", "forward"}
        ``"direct"`` regresses the angle on the noisy reading (the thesis's way; biased towards
        the mid range near the ends, because the noise is in the reading). ``"forward"``
        regresses the reading on the commanded angle (noise where least squares expects it),
        then re-expresses that curve as the same reading -> angle polynomial.
    """

    degree: int | None = 4
    candidate_degrees: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7, 8)
    cv_folds: int = 5
    test_fraction: float = 0.2
    split_seed: int = 0
    per_servo: bool = False
    hysteresis: bool = False
    noise_degree: int = 1
    require_monotonic: bool = True
    method: str = "direct"

    def __post_init__(self) -> None:
        if self.method not in ("direct", "forward"):
            raise FitError(f"method must be 'direct' or 'forward', got {self.method!r}")
        if self.degree is not None and not _is_int(self.degree, 1):
            raise FitError(f"degree must be an integer >= 1 or None (CV), got {self.degree!r}")
        if not self.candidate_degrees or not all(_is_int(d, 1) for d in self.candidate_degrees):
            raise FitError(
                f"candidate_degrees must be integers >= 1, got {self.candidate_degrees!r}"
            )
        if not _is_int(self.cv_folds, 2):
            raise FitError(f"cv_folds must be an integer >= 2, got {self.cv_folds!r}")
        if not (isinstance(self.test_fraction, float | int) and 0.0 < self.test_fraction < 1.0):
            raise FitError(f"test_fraction must be in (0, 1), got {self.test_fraction!r}")
        if not _is_int(self.split_seed, 0):
            raise FitError(f"split_seed must be an integer >= 0, got {self.split_seed!r}")
        if not _is_int(self.noise_degree, 0):
            raise FitError(f"noise_degree must be an integer >= 0, got {self.noise_degree!r}")


def _is_int(value: object, minimum: int) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool) and value >= minimum


def _rmse(err: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(err)))) if err.size else float("nan")


def _forward_fit(
    reading: np.ndarray, angle: np.ndarray, degree: int, sign: np.ndarray | None
) -> PolynomialMap:
    """Fit reading(angle) (+ direction term), then re-express it as angle(reading)."""
    # reading = q(angle) + h_r * s, angle scaled to [-1, 1] for conditioning
    lo, hi = float(angle.min()), float(angle.max())
    v = (2.0 * angle - (lo + hi)) / ((hi - lo) or 1.0)
    design = np.vander(v, degree + 1, increasing=True)
    if sign is not None:
        design = np.column_stack([design, sign])
    coef, *_ = np.linalg.lstsq(design, reading, rcond=None)
    grid = np.linspace(-1.0, 1.0, 40 * (degree + 1) + 1)
    reading_grid = np.polynomial.polynomial.polyval(grid, coef[: degree + 1])
    angle_grid = 0.5 * (grid * (hi - lo) + lo + hi)
    fit = fit_polynomial(reading_grid, angle_grid, degree).mapping
    fit = dataclasses.replace(
        fit,
        reading_min=float(min(reading.min(), fit.reading_min)),
        reading_max=float(max(reading.max(), fit.reading_max)),
    )
    if sign is None:
        return fit
    # an up reading is h_r higher, so the same reading means an angle h_r * dS/dP lower
    slope = float(np.mean(fit.slope(reading_grid)))
    return dataclasses.replace(fit, hysteresis_deg=-float(coef[-1]) * slope)


def fit_calibration(
    data: SweepData, config: CalibrationConfig | None = None, *, source: str = ""
) -> Calibration:
    """Fit reading -> angle polynomials, their test errors and the reading noise model.

    Parameters
    ----------
    data : SweepData
        Calibration sweeps.
    config : CalibrationConfig, optional
        Fit settings; thesis defaults (degree 4, 80/20 split, pooled, linear noise SD).
    source : str
        Recorded in the calibration (e.g. the CSV path).

    Returns
    -------
    Calibration
        Maps, train/test RMSE and costs, noise model, heteroscedasticity test.

    Notes
    -----
    The noise model is fitted by maximum likelihood to the training residuals in counts,
    ``reading - angle_to_reading(angle)``, as a function of the commanded angle.
    """
    config = config or CalibrationConfig()
    split = train_test_split(len(data), config.test_fraction, config.split_seed)
    is_train = np.zeros(len(data), dtype=bool)
    is_train[split.train] = True
    sign = data.direction_sign if config.hysteresis else None
    degree_selection = None
    degree = config.degree
    if degree is None:
        degree_selection = select_degree(
            data.reading[is_train],
            data.angle_deg[is_train],
            tuple(sorted(config.candidate_degrees)),
            folds=config.cv_folds,
            seed=config.split_seed,
            direction=None if sign is None else sign[is_train],
        )
        degree = degree_selection.degree
    groups = data.servos if config.per_servo else [POOLED]
    span = float(np.ptp(data.angle_deg[is_train])) or 1.0
    maps: dict[str, PolynomialMap] = {}
    stats: dict[str, dict[str, float]] = {}
    predicted = np.empty(len(data))
    expected_reading = np.empty(len(data))
    for group in groups:
        member = np.ones(len(data), bool) if group == POOLED else data.servo == group
        tr, te = member & is_train, member & ~is_train
        d_tr = None if sign is None else sign[tr]
        if config.method == "direct":
            fit = fit_polynomial(
                data.reading[tr], data.angle_deg[tr], degree, direction=d_tr
            ).mapping
        else:
            fit = _forward_fit(data.reading[tr], data.angle_deg[tr], degree, d_tr)
        if config.require_monotonic:
            fit.check_monotonic().raise_if_bad(f"calibration of servo {group!r}", tolerance=1e-6)
        direction = data.direction[member] if config.hysteresis else None
        predicted[member] = fit.reading_to_angle(data.reading[member], direction)
        expected_reading[member] = fit.angle_to_reading(data.angle_deg[member], direction)
        maps[group] = fit
        stats[group] = {
            "train_rmse_deg": _rmse(predicted[tr] - data.angle_deg[tr]),
            "test_rmse_deg": _rmse(predicted[te] - data.angle_deg[te]),
            "n_train": int(tr.sum()),
            "n_test": int(te.sum()),
        }
    err = predicted - data.angle_deg
    residual_counts = data.reading - expected_reading
    if not np.all(np.isfinite(residual_counts)):
        raise FitError("calibration produced non-finite residuals; check the sweeps")
    noise = fit_noise_model(
        data.angle_deg[is_train], residual_counts[is_train], degree=config.noise_degree
    )
    hetero = breusch_pagan_test(data.angle_deg[is_train], residual_counts[is_train])
    return Calibration(
        maps=maps,
        noise=noise,
        degree=int(degree),
        split_seed=config.split_seed,
        test_fraction=config.test_fraction,
        train_rmse_deg=_rmse(err[is_train]),
        test_rmse_deg=_rmse(err[~is_train]),
        train_cost=scaled_cost(predicted[is_train], data.angle_deg[is_train], span),
        test_cost=scaled_cost(predicted[~is_train], data.angle_deg[~is_train], span),
        servo_stats=stats,
        degree_selection=degree_selection,
        heteroscedasticity=hetero,
        source=source,
    )


@dataclass(frozen=True, eq=False)
class CalibrationResiduals:
    """Residuals of a calibration on sweeps (see :func:`calibration_residuals`).

    Attributes
    ----------
    angle_error_deg : ndarray
        ``reading_to_angle(reading) - angle`` (deg).
    reading_residual : ndarray
        ``reading - angle_to_reading(angle)`` (counts), what the noise model describes.
    """

    angle_error_deg: np.ndarray
    reading_residual: np.ndarray


def calibration_residuals(data: SweepData, calibration: Calibration) -> CalibrationResiduals:
    """Angle errors and reading residuals of ``calibration`` on ``data``.

    Parameters
    ----------
    data : SweepData
        Sweeps (every servo must be covered by the calibration).
    calibration : Calibration
        The calibration.

    Returns
    -------
    CalibrationResiduals
        Per-sample residuals.
    """
    hysteresis = any(m.hysteresis_deg != 0.0 for m in calibration.maps.values())
    err = np.empty(len(data))
    res = np.empty(len(data))
    for servo in data.servos:
        member = data.servo == servo
        direction = data.direction[member] if hysteresis else None
        err[member] = (
            calibration.reading_to_angle(data.reading[member], servo, direction)
            - data.angle_deg[member]
        )
        res[member] = data.reading[member] - calibration.angle_to_reading(
            data.angle_deg[member], servo, direction
        )
    return CalibrationResiduals(err, res)
