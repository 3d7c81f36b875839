"""Byte channels for the frame protocol and a frame link over them.

Two real channels: :class:`SerialChannel` (any pyserial port or URL -- a device such as
``/dev/ttyUSB0``, ``loop://``, ``socket://host:port``) and :class:`PtyChannel` (the master side
of a pseudo-terminal from :func:`os.openpty`; its :attr:`PtyChannel.device` is a real tty that
pyserial opens like a USB adapter). Both read with "return as soon as something arrived, or at
the timeout" semantics. :class:`FrameLink` sends :class:`~hardware.protocol.Frame` objects and
decodes the incoming stream with :class:`~hardware.protocol.FrameDecoder`.
"""

from __future__ import annotations

import os
import select
import socket
import time
import tty
from typing import Protocol

import serial

from hardware.errors import TransportError
from hardware.protocol import Frame, FrameDecoder, encode_frame

BAUDRATE = 115200
READ_CHUNK = 4096


class ByteChannel(Protocol):
    """What :class:`FrameLink` needs from a channel."""

    name: str

    def read(self, size: int, timeout_s: float) -> bytes:
        """Up to ``size`` bytes; waits at most ``timeout_s`` for the first one (b"" if none)."""
        ...

    def write(self, data: bytes) -> None:
        """Send all of ``data``."""
        ...

    def close(self) -> None:
        """Release the channel."""
        ...


class SerialChannel:
    """A pyserial port (device path or URL), 8N1.

    Parameters
    ----------
    url : str
        Device or pyserial URL (``loop://``, ``socket://host:port``, ``/dev/pts/3`` ...).
    baudrate : int
        Bits per second (the thesis's link: 115200).
    write_timeout_s : float
        Longest a write may block (s).

    Raises
    ------
    TransportError
        The port cannot be opened (names ``url``).
    """

    def __init__(self, url: str, *, baudrate: int = BAUDRATE, write_timeout_s: float = 1.0):
        self.name = url
        try:
            self.port = serial.serial_for_url(
                url,
                baudrate=baudrate,
                bytesize=serial.EIGHTBITS,
                parity=serial.PARITY_NONE,
                stopbits=serial.STOPBITS_ONE,
                timeout=0.0,
                write_timeout=write_timeout_s,
            )
        except (serial.SerialException, ValueError, OSError) as exc:
            raise TransportError(f"cannot open serial port {url!r}: {exc}") from None

    def read(self, size: int, timeout_s: float) -> bytes:
        """Up to ``size`` bytes, waiting at most ``timeout_s`` (s) for the first."""
        try:
            timeout_s = max(0.0, timeout_s)
            if self.port.timeout != timeout_s:  # (re)configuring a tty costs a system call
                self.port.timeout = timeout_s
            first = self.port.read(1)
            if not first:
                return b""
            # bytes already waiting are returned at once, whatever the timeout
            waiting = min(size - 1, self.port.in_waiting)
            return first + (self.port.read(waiting) if waiting > 0 else b"")
        except (serial.SerialException, OSError) as exc:
            raise TransportError(f"reading serial port {self.name!r} failed: {exc}") from None

    def write(self, data: bytes) -> None:
        """Send all of ``data``."""
        try:
            self.port.write(data)
            self.port.flush()
        except (serial.SerialException, OSError) as exc:
            raise TransportError(f"writing serial port {self.name!r} failed: {exc}") from None

    def close(self) -> None:
        """Close the port."""
        self.port.close()


class PtyChannel:
    """Master side of a raw pseudo-terminal; open :attr:`device` with pyserial on the other side.

    Writes never block: when the other side does not read and the kernel buffer is full, the
    remaining bytes are dropped and counted in :attr:`dropped_bytes` (as a UART would overrun).
    """

    def __init__(self) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)  # no echo, no line editing, no CR/LF translation
        os.set_blocking(master, False)
        self._master, self._slave = master, slave
        self.device = os.ttyname(slave)
        self.name = f"pty master of {self.device}"
        self.dropped_bytes = 0
        self._closed = False

    def read(self, size: int, timeout_s: float) -> bytes:
        """Up to ``size`` bytes, waiting at most ``timeout_s`` (s) for the first."""
        if self._closed:
            raise TransportError(f"{self.name} is closed")
        ready, _, _ = select.select([self._master], [], [], max(0.0, timeout_s))
        if not ready:
            return b""
        try:
            return os.read(self._master, size)
        except BlockingIOError:
            return b""
        except OSError as exc:  # EIO once every slave descriptor is closed
            raise TransportError(f"reading {self.name} failed: {exc}") from None

    def write(self, data: bytes) -> None:
        """Send ``data``; bytes the full buffer cannot take are dropped (counted)."""
        if self._closed:
            raise TransportError(f"{self.name} is closed")
        view = memoryview(data)
        while view:
            try:
                sent = os.write(self._master, view)
            except BlockingIOError:
                self.dropped_bytes += len(view)
                return
            except OSError as exc:
                raise TransportError(f"writing {self.name} failed: {exc}") from None
            view = view[sent:]

    def close(self) -> None:
        """Close both ends."""
        if not self._closed:
            self._closed = True
            os.close(self._master)
            os.close(self._slave)


class SocketServerChannel:
    """A TCP server end for pyserial's ``socket://host:port`` URL (one client at a time).

    Listens on ``host:port`` (port 0 picks a free one, see :attr:`url`); the first read
    accepts a waiting client. When the client disconnects, the next read waits for another;
    writes without a client are dropped and counted in :attr:`dropped_bytes`.
    """

    def __init__(self, host: str = "127.0.0.1", port: int = 0) -> None:
        try:
            self._server = socket.create_server((host, port))
        except OSError as exc:
            raise TransportError(f"cannot listen on {host}:{port}: {exc}") from None
        self.host, self.port = self._server.getsockname()[:2]
        self.url = f"socket://{self.host}:{self.port}"
        self.name = f"TCP server {self.host}:{self.port}"
        self._conn: socket.socket | None = None
        self.dropped_bytes = 0

    def read(self, size: int, timeout_s: float) -> bytes:
        """Up to ``size`` bytes, waiting at most ``timeout_s`` (s) for a client and a byte."""
        source = self._conn or self._server
        ready, _, _ = select.select([source], [], [], max(0.0, timeout_s))
        if not ready:
            return b""
        if self._conn is None:
            self._conn, _ = self._server.accept()
            self._conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            return b""
        try:
            data = self._conn.recv(size)
        except OSError:
            data = b""
        if not data:  # the client went away
            self._conn.close()
            self._conn = None
        return data

    def write(self, data: bytes) -> None:
        """Send ``data`` to the client (dropped, counted, when there is none)."""
        if self._conn is None:
            self.dropped_bytes += len(data)
            return
        try:
            self._conn.sendall(data)
        except OSError:
            self.dropped_bytes += len(data)
            self._conn.close()
            self._conn = None

    def close(self) -> None:
        """Close the client connection and the listening socket."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None
        self._server.close()


class FrameLink:
    """Frames over a byte channel.

    Parameters
    ----------
    channel : ByteChannel
        The channel (closed by :meth:`close`).
    checksum : bool
        Append the CRC-16 to sent frames.
    require_checksum : bool
        Reject received frames without one.
    """

    def __init__(
        self, channel: ByteChannel, *, checksum: bool = True, require_checksum: bool = False
    ) -> None:
        self.channel = channel
        self.checksum = checksum
        self.decoder = FrameDecoder(require_checksum=require_checksum)
        self.sent = 0

    @property
    def name(self) -> str:
        """The channel's name (port, URL or pty)."""
        return self.channel.name

    def send(self, frame: Frame) -> None:
        """Encode and write one frame."""
        self.channel.write(encode_frame(frame, checksum=self.checksum))
        self.sent += 1

    def poll(self, timeout_s: float) -> list[Frame]:
        """Frames completed by the bytes that arrive within ``timeout_s`` (s).

        Returns as soon as one read brought a complete frame, or at the timeout.
        """
        deadline = time.monotonic() + timeout_s
        while True:
            chunk = self.channel.read(READ_CHUNK, max(0.0, deadline - time.monotonic()))
            frames = self.decoder.feed(chunk) if chunk else []
            if frames or time.monotonic() >= deadline:
                return frames

    def close(self) -> None:
        """Close the channel."""
        self.channel.close()


def check_channel(
    near: ByteChannel, far: ByteChannel | None = None, *, timeout_s: float = 2.0
) -> None:
    """Check that a channel (pair) carries bytes the way :class:`FrameLink` needs.

    Shipped so every new transport is tested alike. Checks, in order: a read with nothing
    pending returns ``b""`` and waits about its timeout; every byte value 0-255 passes unchanged
    ``near -> far`` and ``far -> near`` (no echo, no CR/LF translation, no flow-control bytes
    swallowed); a 4 KiB burst arrives complete and in order; ``read(size)`` never returns more
    than ``size`` bytes.

    Parameters
    ----------
    near, far : ByteChannel
        The two ends; ``far=None`` for a loopback channel (``loop://``) that reads back its
        own writes.
    timeout_s : float
        Longest wait for data to arrive (s).

    Raises
    ------
    TransportError
        Naming the channel and the property that failed.
    """
    far = near if far is None else far
    pairs = [(near, far)] if far is near else [(near, far), (far, near)]

    def fail(what: str) -> TransportError:
        return TransportError(f"channel check {near.name!r} -> {far.name!r}: {what}")

    started = time.monotonic()
    if far.read(16, 0.05):
        raise fail("an idle channel returned data")
    if time.monotonic() - started < 0.04:
        raise fail("an idle read returned before its timeout")
    payload = bytes(range(256)) * 2
    burst = bytes((i * 7 + 3) % 256 for i in range(4096))
    for source, sink in pairs:
        for name, data in (("all byte values", payload), ("a 4 KiB burst", burst)):
            source.write(data)
            got = bytearray()
            deadline = time.monotonic() + timeout_s
            while len(got) < len(data) and time.monotonic() < deadline:
                chunk = sink.read(1000, max(0.0, deadline - time.monotonic()))
                if len(chunk) > 1000:
                    raise fail(f"read(1000) returned {len(chunk)} bytes")
                got += chunk
            if bytes(got) != data:
                raise fail(
                    f"{name} from {source.name!r}: sent {len(data)} bytes, received {len(got)}"
                    + ("" if len(got) != len(data) else " with different content")
                )
            if sink.read(16, 0.05) or (source is not sink and source.read(16, 0.0)):
                raise fail(f"extra bytes after {name} (echo?)")
