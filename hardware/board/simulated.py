"""The simulated servo board: speaks the frame protocol over a real serial channel.

It stands in for the thesis's board (5.2.2): it drives one servo per address, reads every
servo's potentiometer, converts the readings with the calibration and answers or streams
position frames. It runs on its own thread behind a :class:`~hardware.transport.ByteChannel`;
:meth:`SimulatedBoard.on_pty` puts it behind a pseudo-terminal whose slave device a PC-side
program opens with pyserial exactly like the real board's USB serial port.

Behaviour (R where the thesis is silent):

- actuate (type 0): each addressed servo gets the new target, clipped to the angle limits; no
  reply. Unknown addresses are ignored (counted in :attr:`SimulatedBoard.errors`).
- position request (1): one position frame (2) for the requested known addresses, in the
  requested order; an empty address list means every servo. The potentiometers are read one
  after another, ``read_time_us`` each, ending at the send time: the int subfield of field
  ``i`` of ``n`` is the read-time offset ``-(n - i) * read_time_us`` (us, <= 0).
- time request (3): a time frame (4) with the board clock (us since start + ``clock_start_us``,
  wrapping at 2**32).
- start/stop stream (5/6): while streaming, a position frame of every servo each
  ``stream_period_s``.
- Frames the board cannot decode, and position/time frames sent to it, are counted and skipped.

The servos follow :class:`identification.servo.ServoModel` (rate-limited second order) by default;
any object with the :class:`ServoPlant` methods can replace them (e.g. a multibody simulation
driven by a caller that may import it).
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Sequence

import numpy as np

from hardware.board.config import BoardConfig, ServoBank, ServoPlant
from hardware.errors import ConfigError, HardwareError
from hardware.protocol import (
    BOARD_FIRST_ID,
    UINT32_MOD,
    DataField,
    Frame,
    IdCounter,
    MessageType,
)
from hardware.transport import ByteChannel, FrameLink, PtyChannel
from identification.calibration import Calibration

__all__ = ["SimulatedBoard"]


class SimulatedBoard:
    """The board on a background thread, serving one byte channel.

    Parameters
    ----------
    channel : ByteChannel
        Board side of the serial link (closed by :meth:`stop`).
    config : BoardConfig
        Settings.
    calibration : identification.calibration.Calibration, optional
        Potentiometer model: readings are ``calibration.simulate_readings(angle)`` and, with
        ``report="deg"``, converted back with ``calibration.reading_to_angle``. A per-servo
        calibration is looked up by ``str(address)``.
    plant : ServoPlant, optional
        The servos; default a :class:`ServoBank` of ``config.servo``.
    """

    def __init__(
        self,
        channel: ByteChannel,
        config: BoardConfig | None = None,
        *,
        calibration: Calibration | None = None,
        plant: ServoPlant | None = None,
    ) -> None:
        self.config = config or BoardConfig()
        try:
            if self.config.report == "counts" and calibration is None:
                raise ConfigError("BoardConfig.report='counts' needs a calibration")
            if calibration is not None and not calibration.pooled:
                missing = [a for a in self.config.addresses if str(a) not in calibration.maps]
                if missing:
                    raise ConfigError(
                        f"the per-servo calibration has servos {calibration.servos}, not the "
                        f"board addresses {missing}; calibrate them or use a pooled calibration"
                    )
        except ConfigError:
            channel.close()  # the board owns the channel, also when it cannot start
            raise
        self.calibration = calibration
        self.plant = plant or ServoBank(
            self.config.addresses, self.config.servo, self.config.initial_angle_deg
        )
        self.link = FrameLink(
            channel, checksum=self.config.checksum, require_checksum=self.config.require_checksum
        )
        self._errors: deque[str] = deque(maxlen=200)  # the most recent problems
        self.error_count = 0
        self.frames_received = 0
        self.streaming = False
        self._ids = IdCounter(BOARD_FIRST_ID)
        self._rng = np.random.default_rng(self.config.seed)
        self._lock = threading.RLock()  # re-entered: _handle -> _known -> _error
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._failure: BaseException | None = None
        self._t0 = time.monotonic()
        self._last = self._t0

    @classmethod
    def on_pty(
        cls,
        config: BoardConfig | None = None,
        *,
        calibration: Calibration | None = None,
        plant: ServoPlant | None = None,
    ) -> SimulatedBoard:
        """A board behind a new pseudo-terminal; open :attr:`device` with pyserial."""
        return cls(PtyChannel(), config, calibration=calibration, plant=plant)

    @property
    def device(self) -> str:
        """The serial device a PC program opens (pseudo-terminal slave)."""
        device = getattr(self.link.channel, "device", None)
        if device is None:
            raise HardwareError(f"{self.link.name} has no device path")
        return device

    # -- lifecycle -------------------------------------------------------------------------
    def start(self) -> SimulatedBoard:
        """Start serving on a daemon thread; returns ``self``."""
        if self._thread is not None:
            raise HardwareError("the simulated board is already running")
        self._t0 = self._last = time.monotonic()
        self._thread = threading.Thread(target=self._serve, name="simulated-board", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop the thread and close the channel; re-raise a failure of the board thread."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        self.link.close()
        if self._failure is not None:
            raise HardwareError(f"the simulated board failed: {self._failure!r}") from (
                self._failure
            )

    def __enter__(self) -> SimulatedBoard:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- state seen from outside -----------------------------------------------------------
    @property
    def errors(self) -> list[str]:
        """The most recent problems (up to 200), oldest first; see also :attr:`error_count`."""
        with self._lock:
            return list(self._errors)

    def angles(self) -> dict[int, float]:
        """True servo angles now (deg), for tests and monitoring."""
        with self._lock:
            return {a: self.plant.angle(a) for a in self.config.addresses}

    def clock_us(self, at: float | None = None) -> int:
        """Board clock (us, wrapping at 2**32) now, or at the ``time.monotonic()`` value ``at``."""
        elapsed = int(((time.monotonic() if at is None else at) - self._t0) * 1e6)
        return (self.config.clock_start_us + elapsed) % UINT32_MOD

    # -- the board's loop ------------------------------------------------------------------
    def _serve(self) -> None:
        period = self.config.stream_period_s
        next_stream = time.monotonic()
        try:
            while not self._stop.is_set():
                now = time.monotonic()
                wait = min(0.01, max(0.0, next_stream - now)) if self.streaming else 0.01
                frames = self.link.poll(wait)
                self._advance()
                for frame in frames:
                    self.frames_received += 1
                    self._handle(frame)
                if self.streaming and time.monotonic() >= next_stream:
                    self._send_positions(self.config.addresses)
                    next_stream = max(next_stream + period, time.monotonic() - period)
                elif not self.streaming:
                    next_stream = time.monotonic()
                for exc in self.link.decoder.errors:
                    self._error(f"bad frame: {exc}")
                self.link.decoder.errors.clear()
        except BaseException as exc:  # reported by stop()
            if not self._stop.is_set():
                self._failure = exc

    def _advance(self) -> float:
        """Move the servos on to now; returns now (``time.monotonic()``)."""
        now = time.monotonic()
        with self._lock:
            self.plant.advance(now - self._last)
        self._last = now
        return now

    def _handle(self, frame: Frame) -> None:
        kind = frame.type
        if kind == MessageType.ACTUATE:
            lo, hi = self.config.angle_limits_deg
            with self._lock:
                for a, value in zip(frame.addresses, frame.values, strict=True):
                    if self._known(a, frame):
                        self.plant.command(a, min(hi, max(lo, value)))
        elif kind == MessageType.POSITION_REQUEST:
            wanted = frame.addresses or self.config.addresses
            known = tuple(a for a in wanted if self._known(a, frame))
            if known:
                self._send_positions(known)
        elif kind == MessageType.TIME_REQUEST:
            self.link.send(Frame(self._ids(), MessageType.TIME, self.clock_us()))
        elif kind == MessageType.START_STREAM:
            self.streaming = True
        elif kind == MessageType.STOP_STREAM:
            self.streaming = False
        else:
            self._error(f"frame id {frame.id}: a board does not accept {kind.name} frames")

    def _known(self, address: int, frame: Frame) -> bool:
        if address in self.config.addresses:
            return True
        self._error(
            f"frame id {frame.id} ({frame.type.name}): unknown address {address}; the board "
            f"has {list(self.config.addresses)}"
        )
        return False

    def _error(self, message: str) -> None:
        with self._lock:
            self.error_count += 1
            self._errors.append(message)

    def _send_positions(self, addresses: Sequence[int]) -> None:
        now = self._advance()  # the angles read below are those at `now`: stamp them with it
        values = self._measure(addresses)
        n, dt = len(addresses), self.config.read_time_us
        data = tuple(DataField(v, -(n - i) * dt) for i, v in enumerate(values))
        stamp = self.clock_us(now)
        self.link.send(Frame(self._ids(), MessageType.POSITION, stamp, addresses, data))

    def _measure(self, addresses: Sequence[int]) -> list[float]:
        with self._lock:
            angles = [self.plant.angle(a) for a in addresses]
        cal = self.calibration
        if cal is None:
            noise = self._rng.normal(0.0, self.config.noise_sd_deg, len(angles))
            return [float(a + e) for a, e in zip(angles, noise, strict=True)]
        out = []
        for a, angle in zip(addresses, angles, strict=True):
            servo = None if cal.pooled else str(a)
            counts = float(cal.simulate_readings(angle, self._rng, servo))
            out.append(
                counts
                if self.config.report == "counts"
                else float(cal.reading_to_angle(counts, servo))
            )
        return out

