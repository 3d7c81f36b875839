"""Message frames of the PC <-> board serial protocol (thesis section 5.2.2, SPEC section 6).

A frame is ASCII text::

    #!<id>;%<type>;[<a>-<a>-...]<<time>>{(<float>/<int>)(<float>/<int>)...}$

The thesis fixes ``#`` (frame begin), ``$`` (frame end), ``!`` (ID begin), ``%`` (type begin),
``-`` (address separator) and ``/`` (data subfield separator); the text extraction lost the
other tags, so these are reconstructions (R), chosen among printable ASCII characters that never
occur in a number:

========  ==========================  ========  ==========================
tag       meaning                     tag       meaning
========  ==========================  ========  ==========================
``#``     frame begin                 ``$``     frame end
``!``     message ID begin            ``;``     ID end / type end
``%``     message type begin          ``-``     address separator
``[``     address list begin          ``]``     address list end
``<``     time begin                  ``>``     time end
``{``     data segment begin          ``}``     data segment end
``(``     data field begin            ``)``     data field end
``/``     data subfield separator
========  ==========================  ========  ==========================

Field types follow the thesis table 5.8: ID unsigned 32-bit, type unsigned 8-bit, each address
unsigned 8-bit (unique), time unsigned 32-bit microseconds (rolls over every 2**32 us, about
71.6 min), each data field a float and a signed 32-bit int (the AVR's ``int`` is 16-bit; the
wider range leaves room for microsecond read-time offsets, (R)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

from hardware.errors import ProtocolError

UINT32_MOD = 2**32
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
MAX_ADDRESS = 255
PC_FIRST_ID = 0
BOARD_FIRST_ID = 1
ID_STEP = 2


class MessageType(IntEnum):
    """Message types of thesis table 5.9."""

    ACTUATE = 0
    POSITION_REQUEST = 1
    POSITION = 2
    TIME_REQUEST = 3
    TIME = 4
    START_STREAM = 5
    STOP_STREAM = 6


#: Types whose frames carry addresses, and those that also carry one data field per address.
ADDRESSED_TYPES = frozenset(
    {MessageType.ACTUATE, MessageType.POSITION_REQUEST, MessageType.POSITION}
)
DATA_TYPES = frozenset({MessageType.ACTUATE, MessageType.POSITION})


@dataclass(frozen=True)
class DataField:
    """One data field: a float and a signed int subfield.

    Parameters
    ----------
    value : float
        Desired position (actuate, deg) or measured position (position frame; potentiometer
        counts or deg, see :class:`hardware.board.BoardConfig`).
    aux : int
        Unused (0) in actuate frames; in position frames the read-time offset (us), read time
        minus the frame's send time (<= 0).
    """

    value: float
    aux: int = 0


@dataclass(frozen=True)
class Frame:
    """A decoded or to-be-encoded message frame.

    Parameters
    ----------
    id : int
        Message ID (unsigned 32-bit); even from the PC, odd from the board.
    type : MessageType
        Message type.
    time_us : int
        Send time (us, unsigned 32-bit, wraps).
    addresses : tuple of int
        Module addresses (unique, 0-255); only for actuate, position request and position.
    data : tuple of DataField
        One field per address for actuate and position frames, empty otherwise.
    """

    id: int
    type: MessageType
    time_us: int = 0
    addresses: tuple[int, ...] = ()
    data: tuple[DataField, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "addresses", tuple(self.addresses))
        object.__setattr__(self, "data", tuple(self.data))
        validate_frame(self)

    @property
    def values(self) -> tuple[float, ...]:
        """The float subfields, one per data field."""
        return tuple(f.value for f in self.data)

    @property
    def aux(self) -> tuple[int, ...]:
        """The int subfields, one per data field."""
        return tuple(f.aux for f in self.data)


def _article(kind: MessageType) -> str:
    name = kind.name.lower()
    return ("an " if name[0] in "aeiou" else "a ") + name


def _check_uint(value: object, bits: int, field: str) -> None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ProtocolError(f"must be an int, got {value!r}", field=field)
    if not 0 <= value < 2**bits:
        raise ProtocolError(
            f"{value} is outside the unsigned {bits}-bit range 0..{2**bits - 1}", field=field
        )


def validate_frame(frame: Frame) -> None:
    """Check field ranges and the per-type structure rules; raise :class:`ProtocolError`."""
    _check_uint(frame.id, 32, "id")
    if not isinstance(frame.type, MessageType):
        try:
            object.__setattr__(frame, "type", MessageType(frame.type))
        except ValueError:
            raise ProtocolError(
                f"unknown message type {frame.type!r}; known types are 0-6 "
                f"({', '.join(t.name.lower() for t in MessageType)})",
                field="type",
            ) from None
    _check_uint(frame.time_us, 32, "time")
    for a in frame.addresses:
        _check_uint(a, 8, "address")
    if len(set(frame.addresses)) != len(frame.addresses):
        raise ProtocolError(
            f"addresses must be unique, got {list(frame.addresses)}", field="address"
        )
    for f in frame.data:
        if not isinstance(f, DataField):
            raise ProtocolError(f"data entries must be DataField, got {f!r}", field="data")
        if isinstance(f.value, bool) or not isinstance(f.value, int | float):
            raise ProtocolError(f"float subfield must be a number, got {f.value!r}", field="data")
        if not math.isfinite(f.value):
            raise ProtocolError(f"float subfield {f.value!r} is not finite", field="data")
        if (
            isinstance(f.aux, bool)
            or not isinstance(f.aux, int)
            or not INT32_MIN <= f.aux <= INT32_MAX
        ):
            raise ProtocolError(f"int subfield {f.aux!r} is not a signed 32-bit int", field="data")
    kind = frame.type
    if kind not in ADDRESSED_TYPES and frame.addresses:
        raise ProtocolError(f"{_article(kind)} frame carries no addresses", field="address")
    if kind in DATA_TYPES:
        if len(frame.data) != len(frame.addresses):
            raise ProtocolError(
                f"{_article(kind)} frame needs one data field per address, got "
                f"{len(frame.data)} fields for {len(frame.addresses)} addresses",
                field="data",
            )
    elif frame.data:
        raise ProtocolError(f"{_article(kind)} frame carries no data fields", field="data")


class IdCounter:
    """Message-ID generator: starts at 0 (PC) or 1 (board), +2 per frame, wraps at 2**32.

    Parameters
    ----------
    start : int
        First ID; :data:`PC_FIRST_ID` or :data:`BOARD_FIRST_ID`.
    """

    def __init__(self, start: int = PC_FIRST_ID) -> None:
        _check_uint(start, 32, "id")
        self._next = start

    def __call__(self) -> int:
        """Return the next ID."""
        out = self._next
        self._next = (self._next + ID_STEP) % UINT32_MOD
        return out


def elapsed_us(later_us: int, earlier_us: int) -> int:
    """Microseconds from ``earlier_us`` to ``later_us`` on the wrapping 32-bit clock.

    Correct across one rollover; the result is in ``[-2**31, 2**31)`` us.
    """
    diff = (later_us - earlier_us) % UINT32_MOD
    return diff - UINT32_MOD if diff >= 2**31 else diff
