"""Filter consistency: NIS and NEES with chi-square bands (Bar-Shalom et al., ch. 5.4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special

from identification.errors import ModelError


@dataclass(frozen=True)
class ConsistencyTest:
    """Chi-square test of a time-averaged NIS or NEES.

    Attributes
    ----------
    statistic : str
        ``"NIS"`` or ``"NEES"``.
    mean : float
        Time average of the statistic over the samples used.
    lower, upper : float
        Two-sided ``1 - alpha`` band of that average: ``chi2.ppf(alpha/2, N d) / N`` and
        ``chi2.ppf(1 - alpha/2, N d) / N``.
    dof : int
        Degrees of freedom per sample ``d`` (measurement or state dimension).
    n : int
        Number of samples ``N``.
    fraction_inside : float
        Share of single samples inside their own ``1 - alpha`` chi-square(d) band.
    alpha : float
        Significance level.
    consistent : bool
        ``lower <= mean <= upper``.
    """

    statistic: str
    mean: float
    lower: float
    upper: float
    dof: int
    n: int
    fraction_inside: float
    alpha: float
    consistent: bool


def chi2_quantile(q: ArrayLike, dof: float) -> NDArray[np.float64] | float:
    """Quantile (inverse CDF) of the chi-square distribution with ``dof`` degrees of freedom.

    ``2 P^-1(dof / 2, q)`` with the inverse regularised lower incomplete gamma function
    (``scipy.special.gammaincinv``; tested against ``scipy.stats.chi2.ppf``).
    """
    return 2.0 * special.gammaincinv(0.5 * dof, q)


def chi2_band(n: int, dof: int, alpha: float = 0.05) -> tuple[float, float]:
    """Two-sided ``1 - alpha`` band of the average of ``n`` chi-square(``dof``) samples."""
    if n < 1 or dof < 1 or not 0 < alpha < 1:
        raise ModelError(f"need n >= 1, dof >= 1, 0 < alpha < 1, got {n}, {dof}, {alpha}")
    lo = chi2_quantile(alpha / 2.0, n * dof) / n
    hi = chi2_quantile(1.0 - alpha / 2.0, n * dof) / n
    return float(lo), float(hi)


def _test(name: str, values: NDArray, dof: int, alpha: float, burn_in: int) -> ConsistencyTest:
    v = np.asarray(values, dtype=float)[burn_in:]
    v = v[np.isfinite(v)]
    if v.size == 0:
        raise ModelError(f"no finite {name} values after burn-in {burn_in}")
    lo, hi = chi2_band(v.size, dof, alpha)
    single_lo, single_hi = chi2_quantile(np.array([alpha / 2.0, 1.0 - alpha / 2.0]), dof)
    inside = float(np.mean((v >= single_lo) & (v <= single_hi)))
    mean = float(v.mean())
    return ConsistencyTest(name, mean, lo, hi, dof, int(v.size), inside, alpha, lo <= mean <= hi)


def nis_test(
    nis: ArrayLike, dim_z: int = 1, *, alpha: float = 0.05, burn_in: int = 0
) -> ConsistencyTest:
    """Test the normalised innovation squared of a filter run.

    Parameters
    ----------
    nis : array_like, shape (N,)
        NIS per step (NaN entries are skipped).
    dim_z : int
        Measurement dimension.
    alpha : float
        Significance level of the two-sided band.
    burn_in : int
        Leading steps to skip (initial transient of a diffuse prior).

    Returns
    -------
    ConsistencyTest
        Mean NIS and its chi-square band.
    """
    return _test("NIS", np.asarray(nis), dim_z, alpha, burn_in)


def nees(x_true: ArrayLike, x_est: ArrayLike, p_est: ArrayLike) -> NDArray[np.float64]:
    """Normalised estimation error squared ``e' P^-1 e`` per step.

    Parameters
    ----------
    x_true, x_est : array_like, shape (N, n)
        True and estimated states.
    p_est : array_like, shape (N, n, n)
        Estimated covariances.

    Returns
    -------
    ndarray, shape (N,)
        NEES per step.
    """
    e = np.asarray(x_true, dtype=float) - np.asarray(x_est, dtype=float)
    p = np.asarray(p_est, dtype=float)
    if e.ndim != 2 or p.shape != (*e.shape, e.shape[1]):
        raise ModelError(f"shapes do not match: error {e.shape}, covariance {p.shape}")
    return np.einsum("ki,ki->k", e, np.linalg.solve(p, e[..., None])[..., 0])


def nees_test(
    x_true: ArrayLike,
    x_est: ArrayLike,
    p_est: ArrayLike,
    *,
    alpha: float = 0.05,
    burn_in: int = 0,
) -> ConsistencyTest:
    """Test the NEES of estimates against the truth (simulations only).

    The chi-square band assumes independent samples. Estimation errors of consecutive steps of
    one run are strongly autocorrelated, so pass one step (e.g. the last) of each of many
    independent Monte Carlo runs; a time average of one run makes the band too narrow.

    Parameters
    ----------
    x_true, x_est : array_like, shape (N, n)
        True and estimated states.
    p_est : array_like, shape (N, n, n)
        Estimated covariances.
    alpha : float
        Significance level.
    burn_in : int
        Leading steps to skip.

    Returns
    -------
    ConsistencyTest
        Mean NEES and its chi-square band (dof = n).
    """
    values = nees(x_true, x_est, p_est)
    return _test("NEES", values, np.asarray(x_est).shape[1], alpha, burn_in)
