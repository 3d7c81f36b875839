"""Hardware side of the robot: the PC <-> board serial protocol and a simulated board.

Subpackages and modules: :mod:`hardware.protocol` (ASCII frames of thesis 5.2.2 with an added
CRC-16, codec, streaming decoder), :mod:`hardware.errors` (exception hierarchy). See
``docs/hardware.md``. Depends on :mod:`identification` only (servo calibration).
"""

from hardware.errors import (
    HardwareError,
    LinkError,
    MarkerNotFoundError,
    ProtocolError,
    TransportError,
    VisionError,
)

__all__ = [
    "HardwareError",
    "LinkError",
    "MarkerNotFoundError",
    "ProtocolError",
    "TransportError",
    "VisionError",
]
