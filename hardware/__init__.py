"""Hardware side of the robot: the PC <-> board serial protocol and a simulated board.

Modules: :mod:`hardware.protocol` (ASCII frames of thesis 5.2.2 with an added CRC-16, codec,
streaming decoder), :mod:`hardware.transport` (pyserial ports/URLs, pseudo-terminals, frame
link), :mod:`hardware.board` (simulated board on a thread behind a real serial channel),
:mod:`hardware.client` (PC side), :mod:`hardware.sweeps` (servo calibration routine and its
command line), :mod:`hardware.errors` (exception hierarchy). They are
imported on demand (``import hardware.board``); this module exports the errors only. See
``docs/hardware.md``. Depends on :mod:`identification` only (servo model, calibration).
"""

from hardware.errors import (
    ConfigError,
    HardwareError,
    LinkError,
    MarkerNotFoundError,
    ProtocolError,
    TransportError,
    VisionError,
)

__all__ = [
    "ConfigError",
    "HardwareError",
    "LinkError",
    "MarkerNotFoundError",
    "ProtocolError",
    "TransportError",
    "VisionError",
]
