"""Servo calibration routine: sweep servos through known angles and record the potentiometer.

The board must report raw readings (a real board in its calibration mode, or
``BoardConfig(report="counts")`` for the simulated one). Each sweep commands every angle of the
plan in increasing then decreasing order (thesis 5.1.1: up and down sweeps), waits
``settle_s`` for the servo to get there and requests the positions. The result is an
:class:`identification.io.SweepData` (one row per servo and commanded angle), ready for
:func:`identification.io.write_sweeps_csv` and :func:`identification.calibration.fit_calibration`.

Command line::

    python -m hardware.sweeps PORT --addresses 0,1,2 -o sweeps.csv [--step 5] [--sweeps 2]
        [--settle 300ms] [--timeout 1s]

then ``python -m identification.calibrate sweeps.csv -o calibration.json``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import loco_io
from hardware.board.config import parse_addresses
from hardware.client import BoardClient
from hardware.errors import ConfigError, HardwareError
from hardware.protocol import elapsed_us
from identification import IdentificationError
from identification.io import SweepData, write_sweeps_csv
from loco_io import (
    LocoIOError,
    check_output_file,
    clean_stale_temporaries,
    duration_argument,
    integer_argument,
    number_argument,
)


@dataclass(frozen=True)
class SweepPlan:
    """Angles and timing of a calibration run.

    Parameters
    ----------
    angles_deg : tuple of float
        Commanded angles (deg), strictly increasing; swept up, then down.
    sweeps : int
        Number of up + down pairs.
    settle_s : float
        Wait after each command before reading (s).
    """

    angles_deg: tuple[float, ...] = tuple(float(a) for a in range(0, 181, 5))
    sweeps: int = 2
    settle_s: float = 0.3

    def __post_init__(self) -> None:
        angles = tuple(float(a) for a in self.angles_deg)
        object.__setattr__(self, "angles_deg", angles)
        if len(angles) < 2 or np.any(np.diff(angles) <= 0) or not np.all(np.isfinite(angles)):
            raise ConfigError(
                f"SweepPlan.angles_deg must hold >= 2 finite, strictly increasing angles: {angles}"
            )
        if isinstance(self.sweeps, bool) or not isinstance(self.sweeps, int) or self.sweeps < 1:
            raise ConfigError(f"SweepPlan.sweeps must be an int >= 1: {self.sweeps!r}")
        if not self.settle_s >= 0:
            raise ConfigError(f"SweepPlan.settle_s must be >= 0 s: {self.settle_s}")

    @classmethod
    def uniform(
        cls, step_deg: float, lo_deg: float = 0.0, hi_deg: float = 180.0, **kw
    ) -> SweepPlan:
        """Angles ``lo, lo + step, ...`` up to ``hi`` (deg)."""
        if not step_deg > 0:
            raise ConfigError(f"SweepPlan step must be > 0 deg: {step_deg}")
        count = int(np.floor((hi_deg - lo_deg) / step_deg + 1e-9)) + 1
        return cls(tuple(lo_deg + step_deg * np.arange(count)), **kw)


def record_sweeps(client: BoardClient, addresses: Sequence[int], plan: SweepPlan) -> SweepData:
    """Run the sweeps of ``plan`` on ``addresses`` and return the readings.

    Parameters
    ----------
    client : BoardClient
        Link to a board that reports raw readings.
    addresses : sequence of int
        Servos to calibrate (all move together).
    plan : SweepPlan
        Angles, number of sweeps, settling time.

    Returns
    -------
    identification.io.SweepData
        Rows grouped by servo (``str(address)``), in time order; ``time_s`` from the board
        clock (read time of each potentiometer, unwrapped, 0 at the first reading).

    Raises
    ------
    LinkError
        The board stopped answering.
    """
    addresses = tuple(addresses)
    if not addresses:
        raise ConfigError("record_sweeps needs at least one servo address")
    rows: dict[int, list[tuple[str, float, float, int]]] = {a: [] for a in addresses}
    for _ in range(plan.sweeps):
        for direction, angles in (("up", plan.angles_deg), ("down", plan.angles_deg[::-1])):
            for angle in angles:
                client.actuate(dict.fromkeys(addresses, angle))
                time.sleep(plan.settle_s)
                reading = client.read_positions(addresses)
                for a in addresses:
                    read_us = (reading.time_us + reading.read_offsets_us[a]) % 2**32
                    rows[a].append((direction, angle, reading.positions[a], read_us))
    first = rows[addresses[0]][0][3]
    flat = [(str(a), *row) for a in addresses for row in rows[a]]
    return SweepData(
        servo=np.array([r[0] for r in flat]),
        direction=np.array([r[1] for r in flat]),
        angle_deg=np.array([r[2] for r in flat], dtype=float),
        reading=np.array([r[3] for r in flat], dtype=float),
        time_s=_unwrapped_seconds([r[4] for r in flat], first),
    )


def _unwrapped_seconds(times_us: Sequence[int], origin_us: int) -> np.ndarray:
    """Seconds since ``origin_us`` of 32-bit board times (each within 35 min of the origin)."""
    return np.array([elapsed_us(t, origin_us) * 1e-6 for t in times_us])


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the sweep recorder."""
    parser = loco_io.ArgumentParser(
        prog="python -m hardware.sweeps", description=__doc__.splitlines()[0]
    )
    parser.add_argument("port", help="serial device or pyserial URL of the board")
    parser.add_argument("--addresses", required=True, help="comma-separated servo addresses")
    parser.add_argument("-o", "--output", default="sweeps.csv", help="sweeps CSV to write")
    parser.add_argument(
        "--step", type=number_argument(0.0, exclusive_minimum=True), default=5.0,
        help="angle step (deg)",
    )
    parser.add_argument(
        "--min-angle", type=number_argument(), default=0.0, help="first angle (deg)"
    )
    parser.add_argument(
        "--max-angle", type=number_argument(), default=180.0, help="last angle (deg)"
    )
    parser.add_argument("--sweeps", type=integer_argument(1), default=2, help="up+down pairs")
    parser.add_argument(
        "--settle",
        type=duration_argument(),
        default=0.3,
        help="wait per angle, e.g. 300ms (default 300ms)",
    )
    parser.add_argument(
        "--timeout",
        type=duration_argument(),
        default=1.0,
        help="reply timeout, e.g. 1s (default 1s)",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on bad input or a failed link)."""
    args = build_parser().parse_args(argv)
    try:
        check_output_file(args.output, "-o/--output")
        clean_stale_temporaries(Path(args.output).parent)
        addresses = list(parse_addresses(args.addresses))
        plan = SweepPlan.uniform(
            args.step, args.min_angle, args.max_angle, sweeps=args.sweeps, settle_s=args.settle
        )
        with BoardClient(args.port, timeout_s=args.timeout) as client:
            data = record_sweeps(client, addresses, plan)
        path = write_sweeps_csv(data, args.output)
    except (HardwareError, IdentificationError, LocoIOError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path} ({len(data)} readings of servos {data.servos})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
