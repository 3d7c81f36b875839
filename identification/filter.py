"""Command line: Kalman filter a recorded potentiometer trace with a calibration.

Usage::

    python -m identification.filter trace.csv --calibration calibration.json
        [-o filtered.csv] [--plot nis.png] [--model sinusoidal|sinusoidal_offset|
        constant_velocity|constant_acceleration] [--frequency HZ] [--offset DEG] [--qc Q]
        [--no-tune] [--servo ID]

The trace CSV has the columns ``time_s, reading[, servo][, angle_deg]``. Writes a CSV with
``time_s, reading, raw_angle_deg, filtered_angle_deg, filtered_velocity_deg_s,
filtered_sd_deg, smoothed_angle_deg, nis`` (plus ``angle_deg`` when given) and a PNG of the
positions and the NIS with its chi-square band.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

import loco_io
from identification.calibration.model import Calibration
from identification.errors import IdentificationError
from identification.io.trace import read_trace_csv, write_table_csv
from identification.kalman.trace_filter import MODELS, TraceFilterConfig, filter_trace
from loco_io import (
    LocoIOError,
    check_output_file,
    clean_stale_temporaries,
    number_argument,
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the filter command."""
    parser = loco_io.ArgumentParser(
        prog="python -m identification.filter", description=__doc__.splitlines()[0]
    )
    parser.add_argument("trace", type=Path, help="trace CSV (time_s, reading[, servo])")
    parser.add_argument("--calibration", type=Path, required=True, help="calibration JSON")
    parser.add_argument("-o", "--output", type=Path, default=None, help="filtered CSV")
    parser.add_argument("--plot", type=Path, default=None, help="PNG path")
    parser.add_argument("--model", choices=MODELS, default="sinusoidal")
    parser.add_argument(
        "--frequency",
        type=number_argument(0.0, exclusive_minimum=True),
        default=None,
        help="controller frequency (Hz, > 0); default: estimated from the trace",
    )
    parser.add_argument(
        "--offset",
        type=number_argument(),
        default=None,
        help="sinusoid offset (deg); default: the mean angle",
    )
    parser.add_argument(
        "--qc", type=number_argument(0.0), default=1.0, help="process noise density"
    )
    parser.add_argument("--no-tune", action="store_true", help="keep --qc and R as given")
    parser.add_argument("--servo", default=None, help="servo id in the calibration")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; returns the exit status (0 ok, 2 on bad input)."""
    args = build_parser().parse_args(argv)
    output = args.output or args.trace.with_name(args.trace.stem + "_filtered.csv")
    png = args.plot or output.with_suffix(".png")
    try:
        check_output_file(output, "-o/--output")
        check_output_file(png, "--plot")
        trace = read_trace_csv(args.trace)
        calibration = Calibration.load(args.calibration)
        config = TraceFilterConfig(
            model=args.model,
            frequency_hz=args.frequency,
            offset_deg=args.offset,
            qc=args.qc,
            tune=not args.no_tune,
            servo=args.servo,
        )
        result = filter_trace(trace, calibration, config)
    except (IdentificationError, LocoIOError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    columns = {
        "time_s": result.time_s,
        "reading": trace.reading,
        "raw_angle_deg": result.raw_angle_deg,
        "filtered_angle_deg": result.filtered.position,
        "filtered_velocity_deg_s": result.filtered.x_post[:, 1],
        "filtered_sd_deg": result.filtered.position_sd,
        "smoothed_angle_deg": result.smoothed.position,
        "nis": result.filtered.nis,
    }
    if trace.angle_deg is not None:
        columns["angle_deg"] = trace.angle_deg
    clean_stale_temporaries(output.parent)
    write_table_csv(output, columns)
    from identification.plots import plot_filter

    plot_filter(result, png, truth_deg=trace.angle_deg)
    nis = result.nis
    freq = "" if result.frequency_hz is None else f", frequency {result.frequency_hz:.4g} Hz"
    print(
        f"model {result.model.name}{freq}, qc {result.model.qc:.4g}, R scale {result.r_scale:.4g}"
    )
    print(
        f"mean NIS {nis.mean:.4f}, 95% band [{nis.lower:.4f}, {nis.upper:.4f}] -> "
        + ("consistent" if nis.consistent else "NOT consistent")
    )
    if trace.angle_deg is not None:
        for name in ("raw_angle_deg", "filtered_angle_deg", "smoothed_angle_deg"):
            rmse = float(np.sqrt(np.mean((columns[name] - trace.angle_deg) ** 2)))
            print(f"RMSE {name}: {rmse:.3f} deg")
    print(f"wrote {output}")
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
