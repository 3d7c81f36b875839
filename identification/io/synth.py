"""Seeded synthetic potentiometer sweeps and sinusoidal traces with thesis-like statistics.

The defaults reproduce the statistics of the thesis (section 5.1.2): mean reading 69.33
(SD 1.96) at 0 deg and 206.23 (SD 5.09) at 180 deg, SD growing linearly with position, extra
variance near the mechanical end (hinge play), small differences between servos and between
sweep directions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from identification.errors import ModelError
from identification.io.sweeps import SweepData
from identification.io.trace import TraceData
from loco_io import check_memory


@dataclass(frozen=True)
class SynthSweepConfig:
    """Parameters of the synthetic potentiometer (all readings in ADC counts).

    Parameters
    ----------
    servos : int
        Number of servos (thesis: 6).
    sweeps_per_servo : int
        Number of round trips min -> max -> min per servo.
    angle_min_deg, angle_max_deg, step_deg : float
        Sweep range and resolution (deg); thesis 0..180 at 1 deg.
    reading_at_min, reading_at_max : float
        Nominal mean reading at the two ends of the range (counts).
    bow : float
        Non-linearity: a parabolic bow of this height (counts) at mid range.
    servo_offset_sd : float
        SD of the per-servo reading offset (counts).
    servo_gain_sd : float
        SD of the per-servo relative gain error (-).
    hysteresis : float
        Reading difference down minus up (counts), from gear backlash.
    sd_at_min, sd_at_max : float
        Reading SD at the two ends (counts); linear in between.
    end_zone_deg : float
        Width of the zone below ``angle_max_deg`` with extra variance (deg).
    end_zone_extra_sd : float
        Extra SD inside the end zone (counts), added in quadrature.
    quantize : bool
        Round readings to whole ADC counts.
    sample_period_s : float
        Time between two samples (s).
    """

    servos: int = 6
    sweeps_per_servo: int = 3
    angle_min_deg: float = 0.0
    angle_max_deg: float = 180.0
    step_deg: float = 1.0
    reading_at_min: float = 69.33
    reading_at_max: float = 206.23
    bow: float = 4.0
    servo_offset_sd: float = 1.0
    servo_gain_sd: float = 0.01
    hysteresis: float = 1.5
    sd_at_min: float = 1.96
    sd_at_max: float = 5.09
    end_zone_deg: float = 10.0
    end_zone_extra_sd: float = 2.0
    quantize: bool = True
    sample_period_s: float = 0.02

    def __post_init__(self) -> None:
        if self.servos < 1 or self.sweeps_per_servo < 1:
            raise ModelError(
                f"servos and sweeps_per_servo must be >= 1, got {self.servos}, "
                f"{self.sweeps_per_servo}"
            )
        if not self.angle_max_deg > self.angle_min_deg or self.step_deg <= 0:
            raise ModelError(
                f"need angle_max_deg > angle_min_deg and step_deg > 0, got "
                f"{self.angle_min_deg}, {self.angle_max_deg}, {self.step_deg}"
            )
        if min(self.sd_at_min, self.sd_at_max) < 0 or self.end_zone_extra_sd < 0:
            raise ModelError("noise standard deviations must be >= 0")

    def _unit(self, angle_deg: ArrayLike) -> NDArray[np.float64]:
        span = self.angle_max_deg - self.angle_min_deg
        return (np.asarray(angle_deg, dtype=float) - self.angle_min_deg) / span

    def mean_reading(self, angle_deg: ArrayLike) -> NDArray[np.float64]:
        """Nominal mean reading (counts) at ``angle_deg`` (deg), no servo or direction effect."""
        s = self._unit(angle_deg)
        span = self.reading_at_max - self.reading_at_min
        return self.reading_at_min + span * s + 4.0 * self.bow * s * (1.0 - s)

    def reading_sd(self, angle_deg: ArrayLike) -> NDArray[np.float64]:
        """Reading SD (counts) at ``angle_deg`` (deg), linear trend plus the end zone."""
        a = np.asarray(angle_deg, dtype=float)
        base = self.sd_at_min + (self.sd_at_max - self.sd_at_min) * self._unit(a)
        zone = a > self.angle_max_deg - self.end_zone_deg
        return np.sqrt(base**2 + np.where(zone, self.end_zone_extra_sd**2, 0.0))

    def linear_sd(self, angle_deg: ArrayLike) -> NDArray[np.float64]:
        """The linear part of the SD (counts) at ``angle_deg`` (deg), without the end zone."""
        return self.sd_at_min + (self.sd_at_max - self.sd_at_min) * self._unit(angle_deg)


def _noisy(config: SynthSweepConfig, mean: NDArray, angle: NDArray, rng: np.random.Generator):
    reading = mean + rng.normal(0.0, 1.0, size=mean.shape) * config.reading_sd(angle)
    return np.round(reading) if config.quantize else reading


def synthesize_sweeps(config: SynthSweepConfig | None = None, seed: int = 0) -> SweepData:
    """Generate calibration sweeps min -> max -> min for several servos.

    Parameters
    ----------
    config : SynthSweepConfig, optional
        The potentiometer model; thesis-like defaults.
    seed : int
        Seed of the :class:`numpy.random.Generator`.

    Returns
    -------
    SweepData
        Servos named ``"0"``, ``"1"``, ...; time restarts at 0 s for each servo.
    """
    config = config or SynthSweepConfig()
    rng = np.random.default_rng(seed)
    n_steps = int(round((config.angle_max_deg - config.angle_min_deg) / config.step_deg))
    up = config.angle_min_deg + config.step_deg * np.arange(n_steps + 1)
    down = up[::-1]
    parts: dict[str, list] = {k: [] for k in ("servo", "direction", "angle", "reading", "time")}
    for servo in range(config.servos):
        offset = rng.normal(0.0, config.servo_offset_sd)
        gain = 1.0 + rng.normal(0.0, config.servo_gain_sd)
        t0 = 0.0
        for _ in range(config.sweeps_per_servo):
            for direction, angles in (("up", up), ("down", down)):
                shift = (-0.5 if direction == "up" else 0.5) * config.hysteresis
                nominal = config.mean_reading(angles)
                mean = config.reading_at_min + gain * (nominal - config.reading_at_min)
                parts["reading"].append(_noisy(config, mean + offset + shift, angles, rng))
                parts["angle"].append(angles)
                parts["servo"].append(np.full(angles.size, str(servo)))
                parts["direction"].append(np.full(angles.size, direction))
                parts["time"].append(t0 + config.sample_period_s * np.arange(angles.size))
                t0 += config.sample_period_s * angles.size
    return SweepData(
        servo=np.concatenate(parts["servo"]),
        direction=np.concatenate(parts["direction"]),
        angle_deg=np.concatenate(parts["angle"]).astype(float),
        reading=np.concatenate(parts["reading"]).astype(float),
        time_s=np.concatenate(parts["time"]),
    )


@dataclass(frozen=True)
class SineMotion:
    """A sinusoidal joint trajectory theta(t) = A sin(2 pi f t + phi) + O.

    Parameters
    ----------
    amplitude_deg : float
        Amplitude A (deg).
    frequency_hz : float
        Frequency f (Hz).
    phase_rad : float
        Phase phi (rad).
    offset_deg : float
        Offset O (deg).
    """

    amplitude_deg: float = 40.0
    frequency_hz: float = 0.5
    phase_rad: float = 0.0
    offset_deg: float = 90.0

    @property
    def omega(self) -> float:
        """Angular frequency (rad/s)."""
        return 2.0 * np.pi * self.frequency_hz

    def angle(self, time_s: ArrayLike) -> NDArray[np.float64]:
        """Angle (deg) at ``time_s`` (s)."""
        t = np.asarray(time_s, dtype=float)
        return self.amplitude_deg * np.sin(self.omega * t + self.phase_rad) + self.offset_deg


_TRACE_BYTES_PER_SAMPLE = 128  # time, angle, noise, reading, servo id and temporaries


def synthesize_trace(
    motion: SineMotion | None = None,
    config: SynthSweepConfig | None = None,
    *,
    duration_s: float = 10.0,
    dt_s: float = 0.02,
    seed: int = 0,
) -> TraceData:
    """Generate potentiometer readings of a servo following a sinusoid.

    Parameters
    ----------
    motion : SineMotion, optional
        The true trajectory.
    config : SynthSweepConfig, optional
        The potentiometer model (nominal servo, no hysteresis).
    duration_s, dt_s : float
        Length and sample period of the trace (s).
    seed : int
        Seed of the :class:`numpy.random.Generator`.

    Returns
    -------
    TraceData
        Readings with the true angle in ``angle_deg``, servo ``"0"``.

    Raises
    ------
    ModelError
        ``dt_s`` not in ``(0, duration_s)``.
    loco_io.ResourceLimitError
        The trace would not fit in the available memory.
    """
    motion = motion or SineMotion()
    config = config or SynthSweepConfig()
    if dt_s <= 0 or duration_s <= dt_s:
        raise ModelError(f"need 0 < dt_s < duration_s, got dt_s={dt_s}, duration_s={duration_s}")
    n = duration_s / dt_s
    check_memory(_TRACE_BYTES_PER_SAMPLE * n, f"a trace of {duration_s:g} s at {dt_s:g} s steps")
    rng = np.random.default_rng(seed)
    t = dt_s * np.arange(int(round(duration_s / dt_s)))
    angle = motion.angle(t)
    reading = _noisy(config, config.mean_reading(angle), angle, rng)
    return TraceData(
        time_s=t, reading=reading, servo=np.full(t.size, "0"), angle_deg=angle.astype(float)
    )
