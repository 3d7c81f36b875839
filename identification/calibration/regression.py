"""Least-squares fit of reading -> angle polynomials: split, costs, degree selection.

Cost (as in the thesis, on scaled data): ``J = 1/(2 m) sum ((S_hat - S) / span)**2`` with
``span`` the angle range of the training data, so J is dimensionless.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from identification.calibration.polymap import PolynomialMap
from identification.errors import FitError


@dataclass(frozen=True)
class Split:
    """Indices of a seeded train/test split.

    Attributes
    ----------
    train, test : ndarray of int
        Sorted sample indices.
    seed : int
        Seed of the permutation.
    test_fraction : float
        Requested test share.
    """

    train: NDArray[np.int64]
    test: NDArray[np.int64]
    seed: int
    test_fraction: float


def train_test_split(n: int, test_fraction: float = 0.2, seed: int = 0) -> Split:
    """Seeded random split of ``n`` samples (thesis: 80/20).

    Parameters
    ----------
    n : int
        Number of samples.
    test_fraction : float
        Share of test samples, in (0, 1); ``round(n * test_fraction)`` go to the test set.
    seed : int
        Seed of the :class:`numpy.random.Generator` permutation.

    Returns
    -------
    Split
        The same indices for the same ``(n, test_fraction, seed)``.
    """
    if not 0.0 < test_fraction < 1.0:
        raise FitError(f"test_fraction must be in (0, 1), got {test_fraction}")
    n_test = int(round(n * test_fraction))
    if n_test < 1 or n - n_test < 2:
        raise FitError(f"cannot split {n} samples with test_fraction {test_fraction}")
    perm = np.random.default_rng(seed).permutation(n)
    return Split(np.sort(perm[n_test:]), np.sort(perm[:n_test]), seed, test_fraction)


@dataclass(frozen=True)
class ScaledLeastSquares:
    """Result of :func:`fit_polynomial`: the map and its fit statistics.

    Attributes
    ----------
    mapping : PolynomialMap
        The fitted map.
    train_rmse_deg : float
        RMS error on the fitted samples (deg).
    condition_number : float
        Condition number of the scaled design matrix.
    """

    mapping: PolynomialMap
    train_rmse_deg: float
    condition_number: float


def fit_polynomial(
    reading: ArrayLike,
    angle_deg: ArrayLike,
    degree: int,
    *,
    direction: NDArray[np.float64] | None = None,
) -> ScaledLeastSquares:
    """Least-squares polynomial reading -> angle with feature scaling.

    Parameters
    ----------
    reading : array_like, shape (n,)
        Readings (counts).
    angle_deg : array_like, shape (n,)
        Angles (deg).
    degree : int
        Polynomial degree (thesis: 4).
    direction : ndarray, shape (n,), optional
        Direction signs (+1 up, -1 down); when given, a hysteresis term is fitted.

    Returns
    -------
    ScaledLeastSquares
        Map and statistics.
    """
    p = np.asarray(reading, dtype=float).ravel()
    y = np.asarray(angle_deg, dtype=float).ravel()
    n_par = degree + 1 + (direction is not None)
    if degree < 1 or p.size != y.size or p.size <= n_par:
        raise FitError(
            f"need degree >= 1 and more than {n_par} matching samples, got degree {degree}, "
            f"{p.size} readings, {y.size} angles"
        )
    mean, scale = float(p.mean()), float(p.std())
    if scale == 0:
        raise FitError("all readings are equal; cannot fit a calibration")
    u = (p - mean) / scale
    design = np.vander(u, degree + 1, increasing=True)
    if direction is not None:
        design = np.column_stack([design, np.asarray(direction, dtype=float)])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    hysteresis = float(coef[-1]) if direction is not None else 0.0
    poly = tuple(float(c) for c in coef[: degree + 1])
    mapping = PolynomialMap(poly, mean, scale, float(p.min()), float(p.max()), hysteresis)
    rmse = float(np.sqrt(np.mean((design @ coef - y) ** 2)))
    return ScaledLeastSquares(mapping, rmse, float(np.linalg.cond(design)))


def scaled_cost(predicted: ArrayLike, angle_deg: ArrayLike, span_deg: float) -> float:
    """Thesis-style cost ``1/(2m) sum(((S_hat - S)/span)^2)`` (dimensionless)."""
    err = (np.asarray(predicted, dtype=float) - np.asarray(angle_deg, dtype=float)) / span_deg
    return float(0.5 * np.mean(err**2))


@dataclass(frozen=True)
class DegreeSelection:
    """Result of :func:`select_degree`.

    Attributes
    ----------
    degree : int
        Degree with the smallest cross-validated RMSE (ties to the lowest degree within 1 %).
    degrees : tuple of int
        Candidates.
    cv_rmse_deg : tuple of float
        Cross-validated RMSE per candidate (deg); ``inf`` for non-monotonic fits.
    """

    degree: int
    degrees: tuple[int, ...]
    cv_rmse_deg: tuple[float, ...]


def select_degree(
    reading: ArrayLike,
    angle_deg: ArrayLike,
    degrees: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7, 8),
    *,
    folds: int = 5,
    seed: int = 0,
    direction: NDArray[np.float64] | None = None,
) -> DegreeSelection:
    """Choose the polynomial degree by k-fold cross-validation on held-out folds.

    Parameters
    ----------
    reading, angle_deg : array_like, shape (n,)
        Training readings (counts) and angles (deg); the test set must not be passed here.
    degrees : tuple of int
        Candidate degrees.
    folds : int
        Number of folds.
    seed : int
        Seed of the fold assignment.
    direction : ndarray, optional
        Direction signs, to fit the hysteresis term too.

    Returns
    -------
    DegreeSelection
        Chosen degree and the CV errors; non-monotonic candidates are rejected.
    """
    p = np.asarray(reading, dtype=float).ravel()
    y = np.asarray(angle_deg, dtype=float).ravel()
    if folds < 2 or p.size < 2 * folds or not degrees:
        raise FitError(f"need folds >= 2, >= {2 * folds} samples and candidate degrees")
    fold = np.random.default_rng(seed).permutation(p.size) % folds
    scores = []
    for degree in degrees:
        sq = 0.0
        for k in range(folds):
            tr, va = fold != k, fold == k
            d_tr = None if direction is None else direction[tr]
            fit = fit_polynomial(p[tr], y[tr], degree, direction=d_tr).mapping
            if not fit.check_monotonic().monotonic:
                sq = np.inf
                break
            d_va = None if direction is None else np.where(direction[va] > 0, "up", "down")
            sq += float(np.sum((fit.reading_to_angle(p[va], d_va) - y[va]) ** 2))
        scores.append(float(np.sqrt(sq / p.size)))
    best = min(scores)
    if not np.isfinite(best):
        raise FitError(f"no candidate degree in {degrees} gives a monotonic calibration")
    chosen = next(d for d, s in zip(degrees, scores, strict=True) if s <= best * 1.01)
    return DegreeSelection(int(chosen), tuple(int(d) for d in degrees), tuple(scores))
