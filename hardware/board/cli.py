"""Command line of the simulated board (``python -m hardware.board``), reusable by other CLIs.

:func:`build_parser` and :func:`serve` are public so that a command serving the same board with
other servos (``python -m cosim.board``, backed by the multibody robot) adds its own options
and plant without copying this one. Durations take the syntax of every CLI (``5s``, ``250ms``).
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Sequence

import loco_io
from hardware.board.config import REPORTS, BoardConfig, parse_addresses
from hardware.board.simulated import SimulatedBoard
from hardware.errors import HardwareError
from hardware.transport import PtyChannel, SocketServerChannel
from identification import IdentificationError
from identification.calibration import Calibration
from loco_io import duration_argument, integer_argument, number_argument

__all__ = ["USAGE", "build_parser", "main", "serve"]

USAGE = """Run a simulated servo board until interrupted (Ctrl-C / SIGTERM) or --duration ends.

Prints one line, ``board on <device or URL>``, then serves. Open the device with pyserial (or
``python -m hardware.sweeps <device> ...``); a --socket board is reached at
``socket://127.0.0.1:<port>``.
"""


def _port(text: str) -> int:
    """``--socket``: a TCP port, 0 (any free one) to 65535."""
    port = integer_argument(0)(text)
    if port > 65535:
        raise argparse.ArgumentTypeError(f"expected a TCP port 0-65535, got {text!r}")
    return port


def build_parser(
    prog: str = "python -m hardware.board",
    description: str = USAGE,
    default_addresses: str | None = "0,1,2,3,4,5",
) -> argparse.ArgumentParser:
    """The argument parser of a simulated board (also used by ``python -m cosim.board``)."""
    parser = loco_io.ArgumentParser(prog=prog, description=description)
    parser.add_argument("--addresses", default=default_addresses, help="comma-separated addresses")
    parser.add_argument(
        "--socket",
        type=_port,
        default=None,
        metavar="PORT",
        help="serve on TCP PORT (0: any free port) instead of a pseudo-terminal",
    )
    parser.add_argument("--calibration", default=None, help="calibration JSON of the pots")
    parser.add_argument("--report", choices=REPORTS, default="deg")
    parser.add_argument(
        "--noise-sd", type=number_argument(0.0), default=0.0, help="deg, without calibration"
    )
    parser.add_argument(
        "--stream-period",
        type=duration_argument(),
        default=0.02,
        help="period of streamed position frames, e.g. 20ms (default 20ms)",
    )
    parser.add_argument("--seed", type=integer_argument(0), default=0)
    parser.add_argument(
        "--duration",
        type=duration_argument(),
        default=None,
        help="stop after this long, e.g. 5s or 250ms (default: until interrupted)",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on bad arguments)."""
    return serve(build_parser().parse_args(argv))


def serve(args: argparse.Namespace, make_plant=None) -> int:
    """Serve a board configured by parsed ``args`` until interrupted or ``--duration`` ends.

    ``make_plant(addresses)``, if given, returns the ``ServoPlant`` that replaces the board's
    own servo models (e.g. a multibody robot; its ``HardwareError`` is reported like a bad
    argument). Returns the exit status (2 on bad arguments).
    """
    try:
        addresses = parse_addresses(args.addresses)
        config = BoardConfig(
            addresses=addresses,
            report=args.report,
            noise_sd_deg=args.noise_sd,
            stream_period_s=args.stream_period,
            seed=args.seed,
        )
        calibration = Calibration.load(args.calibration) if args.calibration else None
        channel = PtyChannel() if args.socket is None else SocketServerChannel(port=args.socket)
        plant = None if make_plant is None else make_plant(addresses)
        board = SimulatedBoard(channel, config, calibration=calibration, plant=plant)
    except (HardwareError, IdentificationError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    done = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    board.start()
    print(f"board on {getattr(channel, 'device', None) or channel.url}", flush=True)
    try:
        done.wait(args.duration)
    except KeyboardInterrupt:
        pass
    board.stop()
    print(f"stopped after {board.frames_received} frames, {board.error_count} errors", flush=True)
    return 0
