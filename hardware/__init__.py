"""Hardware side of the robot: serial board protocol, simulated board, camera tracking.

Modules (imported on demand, e.g. ``import hardware.board``):

- :mod:`hardware.protocol`: ASCII frames of thesis 5.2.2 with an added CRC-16, codec,
  streaming decoder;
- :mod:`hardware.transport`: pyserial ports/URLs, pseudo-terminals, frame link, channel checker;
- :mod:`hardware.board`: simulated board on a thread behind a real serial channel; its command
  line ``python -m hardware.board`` is :mod:`hardware.board.cli`;
- :mod:`hardware.client`: the PC side of the link;
- :mod:`hardware.sweeps`: servo calibration routine and its command line;
- :mod:`hardware.vision`: camera marker tracking (position and heading on the floor);
- :mod:`hardware.camera`: camera calibration from checkerboard images, tilted cameras, pixel <->
  floor (``python -m hardware.camera``, ``docs/camera.md``);
- :mod:`hardware.errors`: the exception hierarchy (exported here).

See ``docs/hardware.md``. Depends on :mod:`identification` (servo model, calibration) and
:mod:`loco_io` (files, durations) only.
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
