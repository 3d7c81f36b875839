"""Settings of the simulated board and the servos it drives."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

from hardware.errors import ConfigError
from hardware.protocol import UINT32_MOD
from identification.servo import ServoModel

__all__ = ["REPORTS", "BoardConfig", "ServoBank", "ServoPlant", "parse_addresses"]

REPORTS = ("deg", "counts")


def parse_addresses(text: str, option: str = "--addresses") -> tuple[int, ...]:
    """Servo addresses from a comma-separated command-line value such as ``"0,1,2"``.

    Raises
    ------
    ConfigError
        A value that is not a comma-separated list of integers (naming ``option``).
    """
    try:
        return tuple(int(a) for a in text.split(","))
    except ValueError:
        raise ConfigError(f"{option} must be integers like 0,1,2: {text!r}") from None


@dataclass(frozen=True)
class BoardConfig:
    """Settings of a :class:`SimulatedBoard`.

    Parameters
    ----------
    addresses : tuple of int
        Servo addresses (unique, 0-255).
    servo : identification.servo.ServoModel
        Dynamics of every servo (rate limit in deg/s).
    initial_angle_deg : float
        Angle of every servo at start (deg), also the first target.
    angle_limits_deg : tuple of float
        Commands are clipped to this range (deg).
    stream_period_s : float
        Period of streamed position frames (s).
    read_time_us : int
        Potentiometer read (ADC) time per servo (us).
    report : str
        ``"deg"``: positions converted with the calibration (or the true angle plus
        ``noise_sd_deg`` without one); ``"counts"``: raw readings (needs a calibration).
    noise_sd_deg : float
        Measurement noise SD without a calibration (deg).
    clock_start_us : int
        Board clock at start (us), e.g. near 2**32 to exercise the rollover.
    seed : int
        Seed of the measurement noise.
    checksum : bool
        Append the CRC-16 to sent frames.
    require_checksum : bool
        Reject received frames without it.
    """

    addresses: tuple[int, ...] = (0, 1, 2, 3, 4, 5)
    servo: ServoModel = field(default_factory=ServoModel)
    initial_angle_deg: float = 90.0
    angle_limits_deg: tuple[float, float] = (0.0, 180.0)
    stream_period_s: float = 0.02
    read_time_us: int = 150
    report: str = "deg"
    noise_sd_deg: float = 0.0
    clock_start_us: int = 0
    seed: int = 0
    checksum: bool = True
    require_checksum: bool = False

    def __post_init__(self) -> None:
        addresses = tuple(self.addresses)
        object.__setattr__(self, "addresses", addresses)
        if not addresses or len(set(addresses)) != len(addresses):
            raise ConfigError(f"BoardConfig.addresses must be unique and non-empty: {addresses}")
        for a in addresses:
            if isinstance(a, bool) or not isinstance(a, int) or not 0 <= a <= 255:
                raise ConfigError(f"BoardConfig.addresses: {a!r} is not an address 0-255")
        lo, hi = self.angle_limits_deg
        if not lo < hi or not lo <= self.initial_angle_deg <= hi:
            raise ConfigError(
                f"BoardConfig needs angle_limits_deg lo < hi containing initial_angle_deg, got "
                f"{self.angle_limits_deg} and {self.initial_angle_deg}"
            )
        if not self.stream_period_s > 0:
            raise ConfigError(f"BoardConfig.stream_period_s must be > 0 s: {self.stream_period_s}")
        if not 0 <= self.read_time_us < 10**6:
            raise ConfigError(f"BoardConfig.read_time_us must be 0..1e6 us: {self.read_time_us}")
        if self.report not in REPORTS:
            raise ConfigError(f"BoardConfig.report must be one of {REPORTS}: {self.report!r}")
        if not self.noise_sd_deg >= 0:
            raise ConfigError(f"BoardConfig.noise_sd_deg must be >= 0 deg: {self.noise_sd_deg}")
        if not 0 <= self.clock_start_us < UINT32_MOD:
            raise ConfigError(f"BoardConfig.clock_start_us must be uint32: {self.clock_start_us}")


class ServoPlant(Protocol):
    """What the board drives: servos addressed by int."""

    def command(self, address: int, angle_deg: float) -> None:
        """Set the target of one servo (deg)."""
        ...

    def advance(self, dt_s: float) -> None:
        """Move every servo on by ``dt_s`` (s)."""
        ...

    def angle(self, address: int) -> float:
        """Current angle of one servo (deg)."""
        ...


class ServoBank:
    """Independent :class:`identification.servo.ServoModel` servos, commands held between updates.

    Parameters
    ----------
    addresses : sequence of int
        Servo addresses.
    model : identification.servo.ServoModel
        Dynamics of each servo.
    initial_angle_deg : float
        Start angle and target (deg), at rest.
    """

    def __init__(self, addresses: Sequence[int], model: ServoModel, initial_angle_deg: float):
        self.model = model
        self._state = {a: [float(initial_angle_deg), 0.0] for a in addresses}
        self._target = dict.fromkeys(addresses, float(initial_angle_deg))

    def command(self, address: int, angle_deg: float) -> None:
        """Set the target of one servo (deg)."""
        self._target[address] = float(angle_deg)

    def advance(self, dt_s: float) -> None:
        """Integrate every servo over ``dt_s`` (s) with its current target held."""
        for a, state in self._state.items():
            state[0], state[1] = self.model.advance(state[0], state[1], self._target[a], dt_s)

    def angle(self, address: int) -> float:
        """Current angle (deg)."""
        return self._state[address][0]
