"""Encode and decode single message frames (grammar in :mod:`hardware.protocol._frame`).

Checksum (R, an addition to the thesis grammar): ``*HHHH`` between the data segment's ``}`` and
the frame end ``$``: CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection,
check value 0x29B1 for ``b"123456789"``) of every byte from ``#`` through ``}``, as four
upper-case hex digits. Encoding writes it by default; decoding verifies it when present and,
with ``require_checksum=True``, rejects frames without it.
"""

from __future__ import annotations

import binascii
import re

from hardware.errors import ProtocolError
from hardware.protocol._frame import DataField, Frame, MessageType, validate_frame

BEGIN, END = b"#", b"$"
_UINT = re.compile(rb"[0-9]+")
_INT = re.compile(rb"[+-]?[0-9]+")
_FLOAT = re.compile(rb"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
CHECKSUM = b"*"
_HEX4 = re.compile(rb"[0-9A-Fa-f]{4}")
MAX_DIGITS = 24


def frame_checksum(body: bytes) -> int:
    """CRC-16/CCITT-FALSE of ``body`` (the frame from ``#`` through ``}``)."""
    return binascii.crc_hqx(body, 0xFFFF)


def encode_frame(frame: Frame, *, checksum: bool = True) -> bytes:
    """ASCII bytes of ``frame``, from ``#`` to ``$``.

    Floats are written with Python's shortest round-trip representation, so
    ``decode_frame(encode_frame(f)) == f`` exactly.

    Parameters
    ----------
    frame : Frame
        The frame (validated again here).
    checksum : bool
        Append the ``*HHHH`` CRC-16 before ``$``; ``False`` gives the thesis's plain frame.

    Returns
    -------
    bytes
        The encoded frame.
    """
    validate_frame(frame)
    addresses = "-".join(str(a) for a in frame.addresses)
    data = "".join(f"({float(f.value)!r}/{f.aux})" for f in frame.data)
    body = f"#!{frame.id};%{int(frame.type)};[{addresses}]<{frame.time_us}>{{{data}}}".encode(
        "ascii"
    )
    if checksum:
        body += b"*%04X" % frame_checksum(body)
    return body + END


class _Cursor:
    """Position-tracking reader over one frame's bytes."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0

    def fail(self, message: str, field: str) -> ProtocolError:
        return ProtocolError(message, field=field, offset=self.pos)

    def expect(self, tag: bytes, field: str, what: str) -> None:
        got = self.data[self.pos : self.pos + 1]
        if got != tag:
            shown = repr(got.decode("latin-1")) if got else "end of frame"
            raise self.fail(f"expected {what} {tag.decode()!r}, got {shown}", field)
        self.pos += 1

    def peek(self) -> bytes:
        return self.data[self.pos : self.pos + 1]

    def number(self, pattern: re.Pattern[bytes], field: str, what: str) -> bytes:
        match = pattern.match(self.data, self.pos)
        if match is None:
            got = self.data[self.pos : self.pos + 8].decode("latin-1")
            raise self.fail(f"expected {what}, got {got!r}", field)
        if len(match.group()) > MAX_DIGITS:
            raise self.fail(f"{what} has more than {MAX_DIGITS} characters", field)
        self.pos = match.end()
        return match.group()

    def uint(self, bits: int, field: str, what: str) -> int:
        start = self.pos
        value = int(self.number(_UINT, field, what))
        if value >= 2**bits:
            self.pos = start
            raise self.fail(f"{what} {value} exceeds the unsigned {bits}-bit range", field)
        return value


def _addresses(cur: _Cursor) -> tuple[int, ...]:
    cur.expect(b"[", "address", "address list begin")
    out: list[int] = []
    if cur.peek() != b"]":
        while True:
            start = cur.pos
            a = cur.uint(8, "address", "an address (0-255)")
            if a in out:
                cur.pos = start
                raise cur.fail(f"address {a} appears twice", "address")
            out.append(a)
            if cur.peek() != b"-":
                break
            cur.pos += 1
    cur.expect(b"]", "address", "address separator '-' or list end")
    return tuple(out)


def _data(cur: _Cursor) -> tuple[DataField, ...]:
    cur.expect(b"{", "data", "data segment begin")
    out: list[DataField] = []
    while cur.peek() == b"(":
        cur.pos += 1
        value = float(cur.number(_FLOAT, "data", "a float subfield"))
        cur.expect(b"/", "data", "subfield separator")
        start = cur.pos
        aux = int(cur.number(_INT, "data", "an int subfield"))
        if not -(2**31) <= aux < 2**31:
            cur.pos = start
            raise cur.fail(f"int subfield {aux} exceeds the signed 32-bit range", "data")
        cur.expect(b")", "data", "data field end")
        out.append(DataField(value, aux))
    cur.expect(b"}", "data", "data field begin '(' or segment end")
    return tuple(out)


def decode_frame(data: bytes, *, require_checksum: bool = False) -> Frame:
    """Parse one complete frame (``#`` ... ``$``, nothing before or after).

    Parameters
    ----------
    data : bytes
        The frame's bytes.
    require_checksum : bool
        Reject a frame without the ``*HHHH`` checksum (one that has it is always verified).

    Returns
    -------
    Frame
        The decoded frame.

    Raises
    ------
    ProtocolError
        Naming the field and the byte offset (from ``#``) of the first problem.
    """
    if not data.isascii():
        bad = next(i for i, b in enumerate(data) if b > 127)
        raise ProtocolError(f"non-ASCII byte 0x{data[bad]:02x}", field="frame", offset=bad)
    cur = _Cursor(bytes(data))
    cur.expect(BEGIN, "frame", "frame begin")
    cur.expect(b"!", "id", "message ID begin")
    ident = cur.uint(32, "id", "a message ID")
    cur.expect(b";", "id", "message ID end")
    cur.expect(b"%", "type", "message type begin")
    type_pos = cur.pos
    code = cur.uint(8, "type", "a message type")
    try:
        kind = MessageType(code)
    except ValueError:
        raise ProtocolError(
            f"unknown message type {code}; known types are 0-6", field="type", offset=type_pos
        ) from None
    cur.expect(b";", "type", "message type end")
    addr_pos = cur.pos
    addresses = _addresses(cur)
    cur.expect(b"<", "time", "time begin")
    time_us = cur.uint(32, "time", "a time in microseconds")
    cur.expect(b">", "time", "time end")
    data_pos = cur.pos
    fields = _data(cur)
    body_end = cur.pos
    if cur.peek() == CHECKSUM:
        cur.pos += 1
        digits = cur.number(_HEX4, "checksum", "four hex digits of the CRC-16")
        expected = frame_checksum(cur.data[:body_end])
        if int(digits, 16) != expected:
            cur.pos = body_end
            raise cur.fail(
                f"CRC-16 {digits.decode()} does not match the frame's {expected:04X}",
                "checksum",
            )
    elif require_checksum:
        raise cur.fail("frame has no '*HHHH' checksum, which is required", "checksum")
    cur.expect(END, "frame", "checksum '*' or frame end")
    if cur.pos != len(cur.data):
        raise cur.fail(f"{len(cur.data) - cur.pos} byte(s) after the frame end", "frame")
    try:
        return Frame(ident, kind, time_us, addresses, fields)
    except ProtocolError as exc:
        offset = addr_pos if exc.field == "address" else data_pos
        raise ProtocolError(str(exc).split(": ", 1)[1], field=exc.field, offset=offset) from None
