"""Position-dependent potentiometer noise: model, maximum-likelihood fit, heteroscedasticity test.

The thesis (section 5.1.2, Fig. 5.6) found the SD of the reading to grow linearly with the servo
position; :class:`PotentiometerNoise` holds that SD as a polynomial (linear by default) of the
angle or of the reading, in ADC counts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize, special

from identification.errors import FitError, ModelError

NoiseVariable = Literal["angle_deg", "reading"]


@dataclass(frozen=True)
class PotentiometerNoise:
    """SD of a potentiometer reading as a polynomial of the position.

    ``sd(x) = max(sd_floor, c[0] + c[1] x + c[2] x**2 + ...)`` in counts, where ``x`` is the angle
    (deg) or the reading (counts) as named by ``variable``.

    Parameters
    ----------
    coefficients : tuple of float
        Polynomial coefficients, lowest order first (counts, counts/deg, ...).
    variable : {"angle_deg", "reading"}
        What ``x`` is.
    sd_floor : float
        Lower bound of the SD (counts), keeps the variance positive outside the fitted range.
    """

    coefficients: tuple[float, ...] = (1.96, (5.09 - 1.96) / 180.0)
    variable: NoiseVariable = "angle_deg"
    sd_floor: float = 0.1

    def __post_init__(self) -> None:
        if len(self.coefficients) == 0:
            raise ModelError("PotentiometerNoise needs at least one coefficient")
        if self.variable not in ("angle_deg", "reading"):
            raise ModelError(
                f"PotentiometerNoise.variable must be 'angle_deg' or 'reading', "
                f"got {self.variable!r}"
            )
        if not self.sd_floor > 0:
            raise ModelError(f"sd_floor must be > 0 counts, got {self.sd_floor}")

    @property
    def kind(self) -> str:
        """``"constant"``, ``"linear"``, ``"quadratic"`` or ``"degree-N"``."""
        names = {1: "constant", 2: "linear", 3: "quadratic"}
        return names.get(len(self.coefficients), f"degree-{len(self.coefficients) - 1}")

    def sd(self, x: ArrayLike) -> NDArray[np.float64] | float:
        """Reading SD (counts) at position ``x`` (deg or counts, see ``variable``)."""
        value = np.polynomial.polynomial.polyval(np.asarray(x, dtype=float), self.coefficients)
        out = np.maximum(value, self.sd_floor)
        return float(out) if np.ndim(out) == 0 else out

    def variance(self, x: ArrayLike) -> NDArray[np.float64] | float:
        """Reading variance (counts^2) at position ``x``."""
        return np.square(self.sd(x))

    def sample(self, x: ArrayLike, rng: np.random.Generator) -> NDArray[np.float64]:
        """Draw zero-mean Gaussian reading noise (counts) at positions ``x``."""
        x = np.asarray(x, dtype=float)
        return rng.normal(0.0, 1.0, size=x.shape) * self.sd(x)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready representation."""
        return {
            "kind": self.kind,
            "variable": self.variable,
            "coefficients": [float(c) for c in self.coefficients],
            "sd_floor": self.sd_floor,
            "units": "counts, polynomial of the variable, lowest order first",
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PotentiometerNoise:
        """Inverse of :meth:`to_dict`."""
        return cls(
            coefficients=tuple(float(c) for c in data["coefficients"]),
            variable=data.get("variable", "angle_deg"),
            sd_floor=float(data.get("sd_floor", 0.1)),
        )


def _negative_log_likelihood(coef: NDArray, x: NDArray, r: NDArray, floor: float) -> float:
    sd = np.maximum(np.polynomial.polynomial.polyval(x, coef), floor)
    # -log L = sum(log sd + r^2 / (2 sd^2)) + const
    return float(np.sum(np.log(sd) + 0.5 * (r / sd) ** 2))


def fit_noise_model(
    x: ArrayLike,
    residuals: ArrayLike,
    *,
    degree: int = 1,
    variable: NoiseVariable = "angle_deg",
    sd_floor: float = 0.1,
) -> PotentiometerNoise:
    """Fit the SD polynomial to zero-mean residuals by Gaussian maximum likelihood.

    Parameters
    ----------
    x : array_like, shape (n,)
        Position of each residual (deg or counts, see ``variable``).
    residuals : array_like, shape (n,)
        Reading residuals (counts), e.g. reading minus calibrated mean reading.
    degree : int
        Degree of the SD polynomial (1 = linear, the thesis's finding).
    variable : {"angle_deg", "reading"}
        What ``x`` is.
    sd_floor : float
        Lower bound of the SD (counts).

    Returns
    -------
    PotentiometerNoise
        The fitted model.
    """
    x = np.asarray(x, dtype=float).ravel()
    r = np.asarray(residuals, dtype=float).ravel()
    if x.shape != r.shape:
        raise FitError(f"x has {x.size} values but residuals has {r.size}")
    if degree < 0 or x.size < 2 * (degree + 1):
        raise FitError(f"need degree >= 0 and >= {2 * (degree + 1)} residuals, got {x.size}")
    # start: E|r| = sqrt(2/pi) sd  ->  least squares of sqrt(pi/2)|r| on the polynomial basis
    basis = np.vander(x, degree + 1, increasing=True)
    start, *_ = np.linalg.lstsq(basis, np.sqrt(np.pi / 2.0) * np.abs(r), rcond=None)
    if np.polynomial.polynomial.polyval(x, start).min() <= sd_floor:
        start = np.zeros(degree + 1)
        start[0] = max(float(np.std(r)), 2 * sd_floor)
    result = optimize.minimize(
        _negative_log_likelihood,
        start,
        args=(x, r, sd_floor),
        method="Nelder-Mead",
        options={"xatol": 1e-9, "fatol": 1e-9, "maxiter": 4000 * (degree + 1)},
    )
    return PotentiometerNoise(tuple(float(c) for c in result.x), variable, sd_floor)


@dataclass(frozen=True)
class HeteroscedasticityTest:
    """Result of the Breusch-Pagan (Koenker) test for variance changing with position.

    Attributes
    ----------
    statistic : float
        LM statistic n R^2 of the auxiliary regression of squared residuals on x.
    p_value : float
        Chi-square survival probability of the statistic.
    dof : int
        Degrees of freedom (number of regressors besides the constant).
    alpha : float
        Significance level used for ``heteroscedastic``.
    heteroscedastic : bool
        ``p_value < alpha``.
    """

    statistic: float
    p_value: float
    dof: int
    alpha: float
    heteroscedastic: bool


def breusch_pagan_test(
    x: ArrayLike, residuals: ArrayLike, *, degree: int = 1, alpha: float = 0.05
) -> HeteroscedasticityTest:
    """Koenker's studentised Breusch-Pagan test of ``var(residual)`` depending on ``x``.

    Parameters
    ----------
    x : array_like, shape (n,)
        Position of each residual.
    residuals : array_like, shape (n,)
        Residuals (any unit).
    degree : int
        Polynomial degree in ``x`` of the auxiliary regression.
    alpha : float
        Significance level.

    Returns
    -------
    HeteroscedasticityTest
        Statistic, p-value and decision.

    References
    ----------
    T. S. Breusch, A. R. Pagan (1979), Econometrica 47(5) 1287-1294;
    R. Koenker (1981), J. Econometrics 17(1) 107-112.
    """
    x = np.asarray(x, dtype=float).ravel()
    e2 = np.asarray(residuals, dtype=float).ravel() ** 2
    if x.size != e2.size or x.size <= degree + 2:
        raise FitError(f"need matching x and residuals with more than {degree + 2} values")
    scale = np.ptp(x) or 1.0
    basis = np.vander((x - x.mean()) / scale, degree + 1, increasing=True)
    coef, *_ = np.linalg.lstsq(basis, e2, rcond=None)
    fitted = basis @ coef
    ss_tot = float(np.sum((e2 - e2.mean()) ** 2))
    r2 = 0.0 if ss_tot == 0 else 1.0 - float(np.sum((e2 - fitted) ** 2)) / ss_tot
    lm = x.size * r2
    p = float(special.chdtrc(degree, lm))  # chi-square survival function
    return HeteroscedasticityTest(lm, p, degree, alpha, p < alpha)


def residual_sd_by_position(
    x: ArrayLike, residuals: ArrayLike, *, width: float = 1.0
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """Empirical residual SD in position bins (the thesis's Fig. 5.6).

    Parameters
    ----------
    x : array_like, shape (n,)
        Position of each residual (deg).
    residuals : array_like, shape (n,)
        Residuals (counts).
    width : float
        Bin width (unit of ``x``); bins with fewer than 3 samples are dropped.

    Returns
    -------
    centers, sd, counts : ndarray
        Bin centres, RMS residual about 0 per bin, and sample counts.
    """
    x = np.asarray(x, dtype=float)
    r = np.asarray(residuals, dtype=float)
    if width <= 0:
        raise FitError(f"bin width must be > 0, got {width}")
    index = np.floor((x - x.min()) / width).astype(int)
    counts = np.bincount(index)
    sums = np.bincount(index, weights=r**2)
    keep = counts >= 3
    centers = x.min() + width * (np.arange(counts.size) + 0.5)
    return centers[keep], np.sqrt(sums[keep] / counts[keep]), counts[keep]
