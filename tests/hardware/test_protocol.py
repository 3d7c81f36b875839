"""Frame codec and streaming decoder of the PC <-> board protocol (SPEC section 6)."""

import binascii

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hardware.errors import HardwareError, ProtocolError
from hardware.protocol import (
    BOARD_FIRST_ID,
    PC_FIRST_ID,
    UINT32_MOD,
    DataField,
    Frame,
    FrameDecoder,
    IdCounter,
    MessageType,
    decode_frame,
    elapsed_us,
    encode_frame,
    frame_checksum,
)

UINT32 = st.integers(0, UINT32_MOD - 1)
FIELDS = st.builds(
    DataField,
    st.floats(allow_nan=False, allow_infinity=False),
    st.integers(-(2**31), 2**31 - 1),
)


@st.composite
def frames(draw):
    kind = draw(st.sampled_from(list(MessageType)))
    addresses = ()
    data = ()
    if kind in (MessageType.ACTUATE, MessageType.POSITION_REQUEST, MessageType.POSITION):
        addresses = tuple(draw(st.lists(st.integers(0, 255), max_size=12, unique=True)))
    if kind in (MessageType.ACTUATE, MessageType.POSITION):
        data = tuple(draw(st.lists(FIELDS, min_size=len(addresses), max_size=len(addresses))))
    return Frame(draw(UINT32), kind, draw(UINT32), addresses, data)


def test_encoding_of_a_known_frame():
    frame = Frame(4, MessageType.ACTUATE, 1500, (3, 7), (DataField(90.0), DataField(-12.5, 3)))
    plain = b"#!4;%0;[3-7]<1500>{(90.0/0)(-12.5/3)}"
    crc = binascii.crc_hqx(plain, 0xFFFF)
    assert encode_frame(frame, checksum=False) == plain + b"$"
    assert encode_frame(frame) == plain + b"*%04X$" % crc
    assert decode_frame(plain + b"$") == frame
    assert decode_frame(b"#!1;%3;[]<0>{}$") == Frame(1, MessageType.TIME_REQUEST)


def test_checksum_is_crc16_ccitt_false():
    assert frame_checksum(b"123456789") == 0x29B1  # the catalogued check value
    assert frame_checksum(b"") == 0xFFFF


@settings(max_examples=150, deadline=None)
@given(frame=frames(), checksum=st.booleans())
def test_round_trip(frame, checksum):
    data = encode_frame(frame, checksum=checksum)
    assert data.isascii() and data[:1] == b"#" and data[-1:] == b"$"
    assert data.count(b"#") == 1 and data.count(b"$") == 1
    back = decode_frame(data, require_checksum=checksum)
    assert back == frame
    assert encode_frame(back, checksum=checksum) == data


@settings(max_examples=100, deadline=None)
@given(frame=frames(), data=st.data())
def test_any_single_byte_corruption_is_detected(frame, data):
    raw = bytearray(encode_frame(frame))
    # corrupt one byte of the checksummed body (not '#'), keeping the frame ASCII
    index = data.draw(st.integers(1, raw.rindex(b"*") - 1))
    new = data.draw(st.integers(32, 126).filter(lambda b: b != raw[index]))
    raw[index] = new
    with pytest.raises(ProtocolError):
        decode_frame(bytes(raw))


@pytest.mark.parametrize(
    ("data", "field", "offset", "fragment"),
    [
        (b"!1;%3;[]<0>{}$", "frame", 0, "frame begin"),
        (b"#!x;%3;[]<0>{}$", "id", 2, "message ID"),
        (b"#!4294967296;%3;[]<0>{}$", "id", 2, "unsigned 32-bit"),
        (b"#!1;%9;[]<0>{}$", "type", 5, "unknown message type 9"),
        (b"#!1;%0;[1-1]<0>{(1.0/0)(2.0/0)}$", "address", 10, "appears twice"),
        (b"#!1;%0;[256]<0>{(1.0/0)}$", "address", 8, "0-255"),
        (b"#!1;%0;[1]<0>{}$", "data", 13, "one data field per address"),
        (b"#!1;%3;[2]<0>{}$", "address", 7, "carries no addresses"),
        (b"#!1;%0;[1]<0>{(abc/0)}$", "data", 15, "float subfield"),
        (b"#!1;%0;[1]<0>{(1.0/2147483648)}$", "data", 19, "signed 32-bit"),
        (b"#!1;%3;[]<-5>{}$", "time", 10, "microseconds"),
        (b"#!1;%3;[]<0>{}*12$", "checksum", 15, "hex digits"),
        (b"#!1;%3;[]<0>{}*0000$", "checksum", 14, "does not match"),
        (b"#!1;%3;[]<0>{}$x", "frame", 15, "after the frame end"),
        (b"#!1;%3;[]<0>{}\xff$", "frame", 14, "non-ASCII"),
    ],
)
def test_malformed_frames_name_field_and_offset(data, field, offset, fragment):
    with pytest.raises(ProtocolError) as info:
        decode_frame(data)
    assert (info.value.field, info.value.offset) == (field, offset)
    assert fragment in str(info.value) and repr(field) in str(info.value)


def test_required_checksum():
    plain = encode_frame(Frame(1, MessageType.TIME_REQUEST), checksum=False)
    with pytest.raises(ProtocolError, match="required") as info:
        decode_frame(plain, require_checksum=True)
    assert info.value.field == "checksum"


def test_frame_validation_errors():
    with pytest.raises(ProtocolError, match="unknown message type 7"):
        Frame(0, 7)
    with pytest.raises(ProtocolError, match="unsigned 32-bit") as info:
        Frame(-1, MessageType.TIME)
    assert info.value.field == "id"
    with pytest.raises(ProtocolError, match="not finite"):
        Frame(0, MessageType.ACTUATE, 0, (1,), (DataField(float("nan")),))
    with pytest.raises(ProtocolError, match="must be a number"):
        Frame(0, MessageType.ACTUATE, 0, (1,), (DataField("90"),))
    with pytest.raises(ProtocolError, match="signed 32-bit"):
        Frame(0, MessageType.POSITION, 0, (1,), (DataField(1.0, 2**31),))
    with pytest.raises(ProtocolError, match="must be an int"):
        Frame(0, MessageType.TIME, True)
    assert Frame(0, MessageType.POSITION_REQUEST, 0, [1, 2]).addresses == (1, 2)
    assert issubclass(ProtocolError, HardwareError)


def test_id_counters_and_clock_rollover():
    pc, board = IdCounter(PC_FIRST_ID), IdCounter(BOARD_FIRST_ID)
    assert [pc() for _ in range(3)] == [0, 2, 4]
    assert [board() for _ in range(3)] == [1, 3, 5]
    wrap = IdCounter(UINT32_MOD - 2)
    assert [wrap(), wrap()] == [UINT32_MOD - 2, 0]
    assert elapsed_us(5, UINT32_MOD - 5) == 10
    assert elapsed_us(UINT32_MOD - 5, 5) == -10


@settings(max_examples=80, deadline=None)
@given(
    items=st.lists(st.tuples(frames(), st.binary(max_size=12)), max_size=8),
    cuts=st.lists(st.integers(0, 2000), max_size=10),
)
def test_stream_decoder_recovers_frames_from_garbage_and_any_chunking(items, cuts):
    # garbage between frames never contains the frame begin '#'
    stream = b"".join(g.replace(b"#", b"?") + encode_frame(f) for f, g in items)
    stream += b"trailing garbage"
    bounds = sorted({c % (len(stream) + 1) for c in cuts} | {0, len(stream)})
    decoder = FrameDecoder()
    out = []
    for a, b in zip(bounds, bounds[1:], strict=False):
        out += decoder.feed(stream[a:b])
    assert out == [f for f, _ in items]
    assert decoder.frame_count == len(items)
    assert decoder.pending_bytes == 0


def test_stream_decoder_reports_and_skips_bad_frames():
    seen = []
    decoder = FrameDecoder(on_error=seen.append, max_frame_bytes=64)
    good = encode_frame(Frame(3, MessageType.TIME, 77))
    corrupt = bytearray(good)
    corrupt[good.index(b"77")] = ord("8")
    stream = (
        b"xx#!1;%3;[]"  # partial frame, interrupted by the next '#'
        + bytes(corrupt)  # checksum mismatch
        + b"#"
        + b"1" * 80  # runaway frame without '$'
        + good
    )
    frames_out = decoder.feed(stream)
    assert frames_out == [Frame(3, MessageType.TIME, 77)]
    assert [e.field for e in seen] == ["frame", "checksum", "frame"]
    assert seen[0].offset == 2 and "partial frame" in str(seen[0])
    start = 2 + len(b"#!1;%3;[]")
    assert seen[1].offset == start + good.index(b"*")
    assert "longer than 64 bytes" in str(seen[2])
    assert decoder.error_count == 3 and decoder.skipped_bytes >= 2
    strict = FrameDecoder(require_checksum=True)
    assert strict.feed(encode_frame(Frame(1, MessageType.TIME), checksum=False)) == []
    assert strict.errors[0].field == "checksum"
    with pytest.raises(ProtocolError, match="max_frame_bytes"):
        FrameDecoder(max_frame_bytes=4)
