"""PC side of the serial link: commands and requests to a (real or simulated) board."""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from hardware.errors import LinkError
from hardware.protocol import PC_FIRST_ID, DataField, Frame, IdCounter, MessageType
from hardware.transport import BAUDRATE, ByteChannel, FrameLink, SerialChannel


@dataclass(frozen=True)
class PositionReading:
    """Positions from one position frame.

    Attributes
    ----------
    time_us : int
        Board send time (us, uint32, wraps).
    positions : dict of int to float
        Position per address (deg, or counts from a board reporting raw readings).
    read_offsets_us : dict of int to int
        Read time minus send time per address (us, <= 0).
    frame : Frame
        The frame itself.
    """

    time_us: int
    positions: dict[int, float]
    read_offsets_us: dict[int, int]
    frame: Frame

    @classmethod
    def from_frame(cls, frame: Frame) -> PositionReading:
        """Unpack a position frame."""
        if frame.type != MessageType.POSITION:
            raise LinkError(f"expected a POSITION frame, got {frame.type.name} (id {frame.id})")
        return cls(
            frame.time_us,
            dict(zip(frame.addresses, frame.values, strict=True)),
            dict(zip(frame.addresses, frame.aux, strict=True)),
            frame,
        )


class BoardClient:
    """Talks to a board over a serial port, pyserial URL or any byte channel.

    Parameters
    ----------
    port : str or ByteChannel
        Device path or pyserial URL (opened at ``baudrate``, 8N1), or an open channel.
    timeout_s : float
        How long requests wait for the reply (s).
    checksum : bool
        Append the CRC-16 to sent frames.
    require_checksum : bool
        Reject received frames without one.
    baudrate : int
        Bits per second when ``port`` is a string.
    backlog : int
        How many unrequested frames (e.g. streamed positions) are kept for
        :meth:`stream_readings`; older ones are dropped.
    """

    def __init__(
        self,
        port: str | ByteChannel,
        *,
        timeout_s: float = 0.5,
        checksum: bool = True,
        require_checksum: bool = False,
        baudrate: int = BAUDRATE,
        backlog: int = 1000,
    ) -> None:
        channel = SerialChannel(port, baudrate=baudrate) if isinstance(port, str) else port
        self.link = FrameLink(channel, checksum=checksum, require_checksum=require_checksum)
        self.timeout_s = timeout_s
        self._ids = IdCounter(PC_FIRST_ID)
        self._backlog: deque[Frame] = deque(maxlen=backlog)

    def close(self) -> None:
        """Close the port."""
        self.link.close()

    def __enter__(self) -> BoardClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _send(
        self, kind: MessageType, addresses: Sequence[int] = (), values: Sequence[float] = ()
    ) -> Frame:
        data = tuple(DataField(float(v)) for v in values)
        frame = Frame(self._ids(), kind, 0, tuple(addresses), data)
        self.link.send(frame)
        return frame

    def _wait(self, accept: Callable[[Frame], bool], what: str, timeout_s: float | None) -> Frame:
        """First received frame that ``accept`` takes; others go to the backlog."""
        timeout_s = self.timeout_s if timeout_s is None else timeout_s
        deadline = time.monotonic() + timeout_s
        while True:
            for frame in self.link.poll(max(0.0, deadline - time.monotonic())):
                if accept(frame):
                    return frame
                self._backlog.append(frame)
            if time.monotonic() >= deadline:
                raise LinkError(f"no {what} from the board on {self.link.name} in {timeout_s} s")

    # -- the protocol's messages -----------------------------------------------------------
    def actuate(self, targets: Mapping[int, float]) -> Frame:
        """Command servo angles ``{address: deg}`` (no reply); returns the sent frame."""
        if not targets:
            raise LinkError("actuate needs at least one {address: angle} target")
        return self._send(MessageType.ACTUATE, list(targets), list(targets.values()))

    def read_positions(
        self, addresses: Sequence[int] = (), *, timeout_s: float | None = None
    ) -> PositionReading:
        """Request and return positions of ``addresses`` (empty: every servo of the board).

        The reply is the first position frame after the request with exactly the requested
        addresses (any position frame when all were requested).

        Raises
        ------
        LinkError
            No such reply within the timeout (e.g. an unknown address).
        """
        wanted = tuple(addresses)
        self._send(MessageType.POSITION_REQUEST, wanted)

        def accept(f: Frame) -> bool:
            return f.type == MessageType.POSITION and (not wanted or f.addresses == wanted)

        what = f"position reply for addresses {list(wanted) or 'all'}"
        return PositionReading.from_frame(self._wait(accept, what, timeout_s))

    def board_time_us(self, *, timeout_s: float | None = None) -> int:
        """The board clock (us, uint32, wraps)."""
        self._send(MessageType.TIME_REQUEST)
        frame = self._wait(lambda f: f.type == MessageType.TIME, "time reply", timeout_s)
        return frame.time_us

    def start_stream(self) -> None:
        """Ask the board to stream position frames."""
        self._send(MessageType.START_STREAM)

    def stop_stream(self) -> None:
        """Ask the board to stop streaming."""
        self._send(MessageType.STOP_STREAM)

    def stream_readings(
        self, count: int, *, timeout_s: float | None = None
    ) -> list[PositionReading]:
        """The next ``count`` position frames (backlog first), waiting up to ``timeout_s`` for all.

        Raises
        ------
        LinkError
            Fewer than ``count`` frames arrived in time.
        """
        timeout_s = self.timeout_s if timeout_s is None else timeout_s
        deadline = time.monotonic() + timeout_s
        out: list[PositionReading] = []
        while self._backlog and len(out) < count:
            frame = self._backlog.popleft()
            if frame.type == MessageType.POSITION:
                out.append(PositionReading.from_frame(frame))
        while len(out) < count:
            left = deadline - time.monotonic()
            if left <= 0:
                raise LinkError(
                    f"only {len(out)} of {count} streamed position frames arrived on "
                    f"{self.link.name} in {timeout_s} s"
                )
            out += [
                PositionReading.from_frame(f)
                for f in self.link.poll(left)
                if f.type == MessageType.POSITION
            ]
        self._backlog.extendleft(reversed([r.frame for r in out[count:]]))
        return out[:count]

    def drain(self, quiet_s: float = 0.05) -> int:
        """Discard incoming frames until none arrived for ``quiet_s`` (s); returns how many."""
        self._backlog.clear()
        count = 0
        while frames := self.link.poll(quiet_s):
            count += len(frames)
        return count
