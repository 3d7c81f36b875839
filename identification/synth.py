"""Command line: write synthetic calibration sweeps (and a sinusoidal trace) to try the tools.

Usage::

    python -m identification.synth -o sweeps.csv [--trace trace.csv] [--seed 0]
        [--servos 6] [--sweeps 3] [--amplitude 40] [--offset 90] [--frequency 0.5]
        [--duration 10s] [--dt 20ms]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import loco_io
from identification.errors import IdentificationError
from identification.io.sweeps import write_sweeps_csv
from identification.io.synth import (
    SineMotion,
    SynthSweepConfig,
    synthesize_sweeps,
    synthesize_trace,
)
from identification.io.trace import write_trace_csv
from loco_io import (
    LocoIOError,
    check_output_file,
    clean_stale_temporaries,
    duration_argument,
    integer_argument,
    number_argument,
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the synth command."""
    parser = loco_io.ArgumentParser(
        prog="python -m identification.synth", description=__doc__.splitlines()[0]
    )
    parser.add_argument("-o", "--output", type=Path, default=Path("sweeps.csv"))
    parser.add_argument("--trace", type=Path, default=None, help="also write a trace CSV")
    parser.add_argument("--seed", type=integer_argument(0), default=0)
    parser.add_argument("--servos", type=integer_argument(1), default=6)
    parser.add_argument(
        "--sweeps", type=integer_argument(1), default=3, help="round trips per servo"
    )
    parser.add_argument(
        "--amplitude",
        type=number_argument(0.0),
        default=40.0,
        help="trace amplitude (deg)",
    )
    parser.add_argument(
        "--offset", type=number_argument(), default=90.0, help="trace offset (deg)"
    )
    parser.add_argument(
        "--frequency",
        type=number_argument(0.0, exclusive_minimum=True),
        default=0.5,
        help="trace frequency (Hz)",
    )
    parser.add_argument(
        "--duration",
        type=duration_argument(),
        default=10.0,
        help="trace length, e.g. 10s (default 10s)",
    )
    parser.add_argument(
        "--dt",
        type=duration_argument(),
        default=0.02,
        help="trace sample period, e.g. 20ms (default 20ms)",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; returns the exit status (0 ok, 2 on bad input)."""
    args = build_parser().parse_args(argv)
    try:
        for path, what in ((args.output, "-o/--output"), (args.trace, "--trace")):
            if path is not None:
                check_output_file(path, what)
                clean_stale_temporaries(path.parent)
        config = SynthSweepConfig(servos=args.servos, sweeps_per_servo=args.sweeps)
        data = synthesize_sweeps(config, seed=args.seed)
        trace = None
        if args.trace is not None:  # made before anything is written: no partial output
            motion = SineMotion(args.amplitude, args.frequency, 0.0, args.offset)
            trace = synthesize_trace(
                motion, config, duration_s=args.duration, dt_s=args.dt, seed=args.seed + 1
            )
        write_sweeps_csv(data, args.output)
        print(f"wrote {args.output} ({len(data)} samples, {args.servos} servos)")
        if trace is not None:
            write_trace_csv(trace, args.trace)
            print(f"wrote {args.trace} ({len(trace)} samples)")
    except (IdentificationError, LocoIOError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
