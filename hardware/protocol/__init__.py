"""Serial message protocol of the PC <-> board link (thesis 5.2.2): frames, codec, stream decoder.

See :mod:`hardware.protocol._frame` for the frame grammar and the reconstructed tags.
"""

from hardware.protocol._codec import decode_frame, encode_frame, frame_checksum
from hardware.protocol._frame import (
    BOARD_FIRST_ID,
    ID_STEP,
    PC_FIRST_ID,
    UINT32_MOD,
    DataField,
    Frame,
    IdCounter,
    MessageType,
    elapsed_us,
    validate_frame,
)
from hardware.protocol._stream import FrameDecoder

__all__ = [
    "BOARD_FIRST_ID",
    "DataField",
    "Frame",
    "FrameDecoder",
    "ID_STEP",
    "IdCounter",
    "MessageType",
    "PC_FIRST_ID",
    "UINT32_MOD",
    "decode_frame",
    "elapsed_us",
    "encode_frame",
    "frame_checksum",
    "validate_frame",
]
