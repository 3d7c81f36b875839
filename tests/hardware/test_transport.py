"""Byte channels: pyserial URLs and a real pseudo-terminal opened with pyserial."""

import pytest
import serial

from hardware.errors import TransportError
from hardware.protocol import DataField, Frame, MessageType
from hardware.transport import (
    FrameLink,
    PtyChannel,
    SerialChannel,
    SocketServerChannel,
    check_channel,
)


def test_frames_through_pyserial_loop_url():
    link = FrameLink(SerialChannel("loop://"))
    sent = [
        Frame(0, MessageType.ACTUATE, 10, (1, 2), (DataField(30.5), DataField(-4.25))),
        Frame(2, MessageType.START_STREAM, 11),
    ]
    for frame in sent:
        link.send(frame)
    got = []
    while len(got) < 2:
        frames = link.poll(1.0)
        assert frames, "loop:// returned nothing within 1 s"
        got += frames
    assert got == sent and link.poll(0.05) == []
    link.close()


def test_unopenable_port_names_it():
    with pytest.raises(TransportError, match="/dev/no-such-tty"):
        SerialChannel("/dev/no-such-tty")
    with pytest.raises(TransportError, match="nonsense://x"):
        SerialChannel("nonsense://x")


def test_pty_is_raw_both_ways():
    pty = PtyChannel()
    port = serial.Serial(pty.device, 115200, timeout=1.0)
    try:
        payload = bytes(range(256)) + b"\r\n#$\x03\x04"  # control bytes pass untouched
        port.write(payload)
        got = b""
        while len(got) < len(payload):
            chunk = pty.read(4096, 1.0)
            assert chunk, "nothing arrived on the pty master"
            got += chunk
        assert got == payload
        pty.write(payload)
        assert port.read(len(payload)) == payload
        assert pty.read(10, 0.05) == b""  # no echo of what the master wrote
    finally:
        port.close()
        pty.close()
    with pytest.raises(TransportError, match="closed"):
        pty.read(1, 0.0)


def test_pty_writes_never_block_and_count_overrun():
    pty = PtyChannel()
    try:
        pty.write(b"x" * 2_000_000)  # nobody reads the slave: the kernel buffer fills up
        assert 0 < pty.dropped_bytes < 2_000_000
    finally:
        pty.close()


def test_channel_checker_passes_the_real_channels():
    check_channel(SerialChannel("loop://"))
    pty = PtyChannel()
    port = SerialChannel(pty.device)
    try:
        check_channel(pty, port)
    finally:
        port.close()
        pty.close()


class _Echoing(SerialChannel):
    """A loop:// port that also echoes every write, as a cooked tty would."""

    def write(self, data):
        super().write(data + data)


class _Translating(SerialChannel):
    def write(self, data):
        super().write(data.replace(b"\n", b"\r\n"))


@pytest.mark.parametrize(("cls", "fragment"), [(_Echoing, "received"), (_Translating, "received")])
def test_channel_checker_catches_faults(cls, fragment):
    with pytest.raises(TransportError, match=fragment):
        check_channel(cls("loop://"), timeout_s=0.3)


def test_socket_server_channel_with_pyserial_socket_url():
    server = SocketServerChannel()
    client = SerialChannel(server.url)
    try:
        server.write(b"lost")  # no client accepted yet: dropped, counted
        assert server.dropped_bytes == 4
        assert server.read(10, 0.5) == b""  # accepts the waiting client
        check_channel(server, client)
    finally:
        client.close()
        server.close()
