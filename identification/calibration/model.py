"""The :class:`Calibration` object: reading <-> angle for one or several servos, saved as JSON."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from identification.calibration.polymap import PolynomialMap
from identification.calibration.regression import DegreeSelection
from identification.errors import CalibrationFileError, IdentificationError
from identification.io.files import read_text_file
from identification.noise.potentiometer import HeteroscedasticityTest, PotentiometerNoise
from loco_io import write_text

POOLED = "pooled"
FORMAT_NAME = "loco-cosim.identification.calibration"
FORMAT_VERSION = 1


def _finite_or_none(value: float) -> float | None:
    """JSON has no NaN/inf: write them as null."""
    return float(value) if np.isfinite(value) else None


def _float_or_nan(value: float | None) -> float:
    return float("nan") if value is None else float(value)


@dataclass(frozen=True, eq=False)
class Calibration:
    """Potentiometer calibration of one or several servos plus the reading noise model.

    Parameters
    ----------
    maps : dict of str to PolynomialMap
        Reading -> angle map per servo id, or a single one under ``"pooled"``.
    noise : PotentiometerNoise
        Reading SD (counts) as a function of the position.
    degree : int
        Polynomial degree.
    split_seed : int
        Seed of the train/test split.
    test_fraction : float
        Test share of the split.
    train_rmse_deg, test_rmse_deg : float
        RMS angle error on the train and test samples (deg).
    train_cost, test_cost : float
        Thesis-style scaled costs (dimensionless, see :mod:`identification.calibration.regression`).
    servo_stats : dict
        Per-map ``{"train_rmse_deg", "test_rmse_deg", "n_train", "n_test"}``.
    degree_selection : DegreeSelection, optional
        Cross-validation record when the degree was chosen from data.
    heteroscedasticity : HeteroscedasticityTest, optional
        Breusch-Pagan test of the residuals.
    source : str
        Where the sweeps came from.
    """

    maps: dict[str, PolynomialMap]
    noise: PotentiometerNoise
    degree: int
    split_seed: int
    test_fraction: float
    train_rmse_deg: float
    test_rmse_deg: float
    train_cost: float = float("nan")
    test_cost: float = float("nan")
    servo_stats: dict[str, dict[str, float]] = field(default_factory=dict)
    degree_selection: DegreeSelection | None = None
    heteroscedasticity: HeteroscedasticityTest | None = None
    source: str = ""

    def __post_init__(self) -> None:
        if not self.maps:
            raise IdentificationError("a Calibration needs at least one map")

    @property
    def pooled(self) -> bool:
        """True when one map serves every servo."""
        return POOLED in self.maps

    @property
    def servos(self) -> list[str]:
        """Servo ids with their own map (``["pooled"]`` for a pooled fit)."""
        return list(self.maps)

    def map_for(self, servo: str | int | None = None) -> PolynomialMap:
        """The map for ``servo`` (the pooled map serves every servo)."""
        if self.pooled:
            return self.maps[POOLED]
        if servo is None:
            if len(self.maps) == 1:
                return next(iter(self.maps.values()))
            raise IdentificationError(
                f"this calibration has per-servo maps {self.servos}; pass servo="
            )
        key = str(servo)
        if key not in self.maps:
            raise IdentificationError(
                f"servo {key!r} is not in the calibration (servos {self.servos}); "
                "calibrate it or use a pooled calibration"
            )
        return self.maps[key]

    def reading_to_angle(
        self,
        reading: ArrayLike,
        servo: str | int | None = None,
        direction: ArrayLike = None,
        *,
        extrapolate: bool = True,
    ) -> NDArray[np.float64] | float:
        """Angle (deg) from potentiometer reading (counts), scalar or array.

        ``direction`` (``"up"``/``"down"``) applies a fitted hysteresis term; None averages.
        Readings outside the working range use the linear continuation of the polynomial, or
        raise :class:`CalibrationRangeError` with ``extrapolate=False``.
        """
        return self.map_for(servo).reading_to_angle(reading, direction, extrapolate=extrapolate)

    def angle_to_reading(
        self,
        angle_deg: ArrayLike,
        servo: str | int | None = None,
        direction: ArrayLike = None,
        *,
        extrapolate: bool = True,
    ) -> NDArray[np.float64] | float:
        """Expected reading (counts) at ``angle_deg`` (deg), the inverse of reading_to_angle."""
        return self.map_for(servo).angle_to_reading(angle_deg, direction, extrapolate=extrapolate)

    def simulate_readings(
        self,
        angle_deg: ArrayLike,
        rng: np.random.Generator,
        servo: str | int | None = None,
        *,
        quantize: bool = True,
    ) -> NDArray[np.float64]:
        """Noisy readings (counts) a potentiometer would give at ``angle_deg`` (deg).

        ``angle_to_reading(angle) + N(0, reading_sd(angle)^2)``, rounded to whole counts when
        ``quantize``; for simulated boards and sensors.
        """
        angle = np.asarray(angle_deg, dtype=float)
        mean = np.asarray(self.angle_to_reading(angle, servo), dtype=float)
        sd = np.asarray(self.reading_sd(angle, servo), dtype=float)
        reading = mean + sd * rng.normal(size=angle.shape)
        return np.round(reading) if quantize else reading

    def reading_sd(
        self, angle_deg: ArrayLike, servo: str | int | None = None
    ) -> NDArray[np.float64] | float:
        """Reading SD (counts) at ``angle_deg`` (deg) from the noise model."""
        if self.noise.variable == "angle_deg":
            return self.noise.sd(angle_deg)
        return self.noise.sd(self.angle_to_reading(angle_deg, servo))

    def measurement_sd_deg(
        self, angle_deg: ArrayLike, servo: str | int | None = None
    ) -> NDArray[np.float64] | float:
        """SD (deg) of a calibrated angle measurement at ``angle_deg`` (deg).

        ``sd_angle = sd_reading(angle) * |dS/dP|`` (first-order propagation through the map).
        """
        mapping = self.map_for(servo)
        slope = np.abs(mapping.slope(mapping.angle_to_reading(angle_deg)))
        out = np.asarray(self.reading_sd(angle_deg, servo)) * slope
        return float(out) if np.ndim(out) == 0 else out

    def measurement_variance_deg2(
        self, angle_deg: ArrayLike, servo: str | int | None = None
    ) -> NDArray[np.float64] | float:
        """Kalman measurement noise R(position) (deg^2) at ``angle_deg`` (deg)."""
        return np.square(self.measurement_sd_deg(angle_deg, servo))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready representation (see ``docs/identification.md``)."""
        return {
            "format": FORMAT_NAME,
            "version": FORMAT_VERSION,
            "degree": self.degree,
            "split_seed": self.split_seed,
            "test_fraction": self.test_fraction,
            "train_rmse_deg": self.train_rmse_deg,
            "test_rmse_deg": self.test_rmse_deg,
            "train_cost": _finite_or_none(self.train_cost),
            "test_cost": _finite_or_none(self.test_cost),
            "noise_model": self.noise.to_dict(),
            "maps": {k: m.to_dict() for k, m in self.maps.items()},
            "servo_stats": self.servo_stats,
            "degree_selection": None
            if self.degree_selection is None
            else {
                "degree": self.degree_selection.degree,
                "degrees": list(self.degree_selection.degrees),
                "cv_rmse_deg": [_finite_or_none(v) for v in self.degree_selection.cv_rmse_deg],
            },
            "heteroscedasticity": None
            if self.heteroscedasticity is None
            else asdict(self.heteroscedasticity),
            "source": self.source,
        }

    def save(self, path: str | Path) -> Path:
        """Write the calibration JSON file atomically."""
        text = json.dumps(self.to_dict(), indent=2, allow_nan=False) + "\n"
        return write_text(path, text)

    @classmethod
    def from_dict(cls, data: dict[str, Any], path: str | Path = "<dict>") -> Calibration:
        """Build from :meth:`to_dict` output; ``path`` names the source in errors."""
        if data.get("format") != FORMAT_NAME:
            raise CalibrationFileError(
                path,
                f"not a calibration file: format is {data.get('format')!r}, expected "
                f"{FORMAT_NAME!r}",
                column="format",
            )
        key = "maps"
        try:
            maps = {k: PolynomialMap.from_dict(v) for k, v in data["maps"].items()}
            key = "noise_model"
            noise = PotentiometerNoise.from_dict(data["noise_model"])
            key = "degree_selection"
            sel = data.get("degree_selection")
            selection = (
                None
                if sel is None
                else DegreeSelection(
                    int(sel["degree"]),
                    tuple(int(d) for d in sel["degrees"]),
                    tuple(float("inf") if v is None else float(v) for v in sel["cv_rmse_deg"]),
                )
            )
            key = "heteroscedasticity"
            het = data.get("heteroscedasticity")
            hetero = None if het is None else HeteroscedasticityTest(**het)
            key = "degree"
            return cls(
                maps=maps,
                noise=noise,
                degree=int(data["degree"]),
                split_seed=int(data["split_seed"]),
                test_fraction=float(data["test_fraction"]),
                train_rmse_deg=float(data["train_rmse_deg"]),
                test_rmse_deg=float(data["test_rmse_deg"]),
                train_cost=_float_or_nan(data.get("train_cost")),
                test_cost=_float_or_nan(data.get("test_cost")),
                servo_stats=dict(data.get("servo_stats", {})),
                degree_selection=selection,
                heteroscedasticity=hetero,
                source=str(data.get("source", "")),
            )
        except (KeyError, TypeError, ValueError, IdentificationError) as exc:
            raise CalibrationFileError(
                path, f"invalid or missing entry ({type(exc).__name__}: {exc})", column=key
            ) from exc

    @classmethod
    def load(cls, path: str | Path) -> Calibration:
        """Read a calibration JSON file written by :meth:`save`."""
        path = Path(path)
        text = read_text_file(path, "run python -m identification.calibrate")
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise CalibrationFileError(path, f"invalid JSON: {exc.msg}", row=exc.lineno) from exc
        return cls.from_dict(data, path)
