"""A simulated servo board behind a real serial channel, and its command line.

:class:`SimulatedBoard` stands in for the thesis's board (5.2.2): one servo per address, the
frame protocol of :mod:`hardware.protocol` over a pseudo-terminal or a TCP socket, so PC-side
code is tested against the same bytes as on the robot. Settings are :class:`BoardConfig`;
the servos follow :class:`ServoBank` (the identified servo model) or any :class:`ServoPlant`.
``python -m hardware.board`` serves one (:mod:`hardware.board.cli`).
"""

from hardware.board.config import REPORTS, BoardConfig, ServoBank, ServoPlant, parse_addresses
from hardware.board.simulated import SimulatedBoard

__all__ = ["REPORTS", "BoardConfig", "ServoBank", "ServoPlant", "SimulatedBoard", "parse_addresses"]
