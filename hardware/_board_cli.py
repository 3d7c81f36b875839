"""Command line of the simulated board (``python -m hardware.board``)."""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Sequence

from hardware._board_config import REPORTS, BoardConfig
from hardware.errors import ConfigError, HardwareError
from hardware.transport import PtyChannel, SocketServerChannel
from identification import Calibration, IdentificationError

USAGE = """Run a simulated servo board until interrupted (Ctrl-C / SIGTERM) or --duration ends.

Prints one line, ``board on <device or URL>``, then serves. Open the device with pyserial (or
``python -m hardware.sweeps <device> ...``); a --socket board is reached at
``socket://127.0.0.1:<port>``.
"""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the simulated board."""
    parser = argparse.ArgumentParser(prog="python -m hardware.board", description=USAGE)
    parser.add_argument("--addresses", default="0,1,2,3,4,5", help="comma-separated addresses")
    parser.add_argument(
        "--socket",
        type=int,
        default=None,
        metavar="PORT",
        help="serve on TCP PORT (0: any free port) instead of a pseudo-terminal",
    )
    parser.add_argument("--calibration", default=None, help="calibration JSON of the pots")
    parser.add_argument("--report", choices=REPORTS, default="deg")
    parser.add_argument("--noise-sd", type=float, default=0.0, help="deg, without calibration")
    parser.add_argument("--stream-period", type=float, default=0.02, help="s")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--duration", type=float, default=None, help="stop after this many s")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on bad arguments)."""
    args = build_parser().parse_args(argv)
    from hardware.board import SimulatedBoard

    try:
        try:
            addresses = tuple(int(a) for a in args.addresses.split(","))
        except ValueError:
            raise ConfigError(
                f"--addresses must be integers like 0,1,2: {args.addresses!r}"
            ) from None
        config = BoardConfig(
            addresses=addresses,
            report=args.report,
            noise_sd_deg=args.noise_sd,
            stream_period_s=args.stream_period,
            seed=args.seed,
        )
        calibration = Calibration.load(args.calibration) if args.calibration else None
        channel = PtyChannel() if args.socket is None else SocketServerChannel(port=args.socket)
        board = SimulatedBoard(channel, config, calibration=calibration)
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
