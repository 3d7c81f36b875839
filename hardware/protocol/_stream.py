"""Streaming decoder: bytes in arbitrary chunks -> frames, resynchronising on garbage."""

from __future__ import annotations

from collections.abc import Callable

from hardware.errors import ProtocolError
from hardware.protocol._codec import decode_frame
from hardware.protocol._frame import Frame

DEFAULT_MAX_FRAME = 4096


class FrameDecoder:
    """Incremental decoder of a byte stream.

    Bytes outside ``#`` ... ``$`` are skipped (and counted); a ``#`` inside an unfinished frame
    abandons that partial frame and starts a new one; a frame longer than ``max_frame_bytes``
    is abandoned. Malformed frames become :class:`ProtocolError` objects whose ``offset`` is
    counted from the start of the stream; they are kept in :attr:`errors` (the last
    ``max_errors``) and passed to ``on_error``, and decoding continues with the next frame.

    Parameters
    ----------
    max_frame_bytes : int
        Longest accepted frame (bytes).
    on_error : callable, optional
        Called with each :class:`ProtocolError`.
    max_errors : int
        How many recent errors :attr:`errors` keeps.
    require_checksum : bool
        Reject frames without the ``*HHHH`` checksum (see :func:`decode_frame`).
    """

    def __init__(
        self,
        max_frame_bytes: int = DEFAULT_MAX_FRAME,
        on_error: Callable[[ProtocolError], None] | None = None,
        max_errors: int = 100,
        *,
        require_checksum: bool = False,
    ) -> None:
        if isinstance(max_frame_bytes, bool) or not isinstance(max_frame_bytes, int):
            raise ProtocolError(
                f"max_frame_bytes must be an int, got {max_frame_bytes!r}", field="frame"
            )
        if max_frame_bytes < 8:
            raise ProtocolError(
                f"max_frame_bytes must be >= 8, got {max_frame_bytes}", field="frame"
            )
        self.require_checksum = require_checksum
        self.max_frame_bytes = max_frame_bytes
        self.on_error = on_error
        self.max_errors = max_errors
        self.errors: list[ProtocolError] = []
        self.error_count = 0
        self.skipped_bytes = 0
        self.frame_count = 0
        self._buf = bytearray()
        self._buf_start = 0  # stream offset of _buf[0]
        self._offset = 0  # stream offset of the next byte fed

    def _error(self, exc: ProtocolError) -> None:
        self.error_count += 1
        self.errors.append(exc)
        del self.errors[: -self.max_errors]
        if self.on_error is not None:
            self.on_error(exc)

    def _abandon(self, reason: str) -> None:
        self._error(ProtocolError(reason, field="frame", offset=self._buf_start))
        self._buf.clear()

    def feed(self, chunk: bytes) -> list[Frame]:
        """Consume ``chunk`` and return the frames it completed, in order."""
        frames: list[Frame] = []
        for i, byte in enumerate(chunk):
            pos = self._offset + i
            if byte == 0x23:  # '#'
                if self._buf:
                    self._abandon("frame interrupted by a new frame begin '#' (partial frame)")
                self._buf.append(byte)
                self._buf_start = pos
            elif not self._buf:
                self.skipped_bytes += 1
            else:
                self._buf.append(byte)
                if byte == 0x24:  # '$'
                    frame = self._finish()
                    if frame is not None:
                        frames.append(frame)
                elif len(self._buf) > self.max_frame_bytes:
                    self._abandon(f"frame longer than {self.max_frame_bytes} bytes without '$'")
        self._offset += len(chunk)
        return frames

    def _finish(self) -> Frame | None:
        raw, start = bytes(self._buf), self._buf_start
        self._buf.clear()
        try:
            frame = decode_frame(raw, require_checksum=self.require_checksum)
        except ProtocolError as exc:
            message = str(exc).split(": ", 1)[1]
            self._error(ProtocolError(message, field=exc.field, offset=start + (exc.offset or 0)))
            return None
        self.frame_count += 1
        return frame

    @property
    def pending_bytes(self) -> int:
        """Bytes of an unfinished frame held in the buffer."""
        return len(self._buf)
