"""Command line: fit a potentiometer calibration from sweeps.

Usage::

    python -m identification.calibrate sweeps.csv -o calibration.json [--degree 4|auto]
        [--per-servo] [--hysteresis] [--method direct|forward] [--test-fraction 0.2]
        [--seed 0] [--noise-degree 1] [--plot fit.png | --no-plot]

Prints the train/test errors and costs and the noise model, writes the calibration JSON and a
PNG of data + fit + residual SD (default: next to the JSON, same stem).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import loco_io
from identification.calibration.fit import CalibrationConfig, fit_calibration
from identification.calibration.model import Calibration
from identification.errors import IdentificationError
from identification.io.sweeps import read_sweeps_csv
from loco_io import (
    LocoIOError,
    check_output_file,
    clean_stale_temporaries,
    integer_argument,
    number_argument,
)


def _degree(text: str) -> int | None:
    """``--degree``: an integer >= 1, or ``auto`` (None: chosen by cross-validation)."""
    if text.strip().lower() == "auto":
        return None
    try:
        return integer_argument(1)(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"expected an integer >= 1 or 'auto', got {text!r}"
        ) from None


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the calibrate command."""
    parser = loco_io.ArgumentParser(
        prog="python -m identification.calibrate", description=__doc__.splitlines()[0]
    )
    parser.add_argument("sweeps", type=Path, help="sweeps CSV (servo,direction,angle_deg,...)")
    parser.add_argument("-o", "--output", type=Path, default=Path("calibration.json"))
    parser.add_argument(
        "--degree", type=_degree, default=4, help="polynomial degree (>= 1) or 'auto' (CV)"
    )
    parser.add_argument("--per-servo", action="store_true", help="one map per servo")
    parser.add_argument("--hysteresis", action="store_true", help="fit a direction term")
    parser.add_argument("--method", choices=("direct", "forward"), default="direct")
    parser.add_argument(
        "--test-fraction",
        type=number_argument(0.0, 1.0, exclusive_minimum=True, exclusive_maximum=True),
        default=0.2,
        help="held-out share, in (0, 1)",
    )
    parser.add_argument(
        "--seed", type=integer_argument(0), default=0, help="train/test split seed"
    )
    parser.add_argument("--noise-degree", type=integer_argument(0), default=1)
    parser.add_argument("--plot", type=Path, default=None, help="PNG path")
    parser.add_argument("--no-plot", action="store_true")
    return parser


def report(calibration: Calibration) -> str:
    """Human-readable summary of a calibration."""
    noise = calibration.noise
    lines = [
        f"degree {calibration.degree}, split seed {calibration.split_seed}, "
        f"test fraction {calibration.test_fraction}",
        f"train RMSE {calibration.train_rmse_deg:.3f} deg, test RMSE "
        f"{calibration.test_rmse_deg:.3f} deg",
        f"train cost {calibration.train_cost:.5f}, test cost {calibration.test_cost:.5f} "
        "(scaled, thesis: 0.001 / 0.002)",
        f"noise model ({noise.kind}, counts vs {noise.variable}): coefficients "
        + ", ".join(f"{c:.5g}" for c in noise.coefficients),
    ]
    if calibration.pooled:
        weights = calibration.maps["pooled"].unscaled_coefficients
        lines.append(
            f"weights w0..w{len(weights) - 1} of S = sum w_k P^k (thesis eq. 5.1): "
            + ", ".join(f"{w:.6g}" for w in weights)
        )
    het = calibration.heteroscedasticity
    if het is not None:
        lines.append(
            f"Breusch-Pagan: LM {het.statistic:.2f}, p {het.p_value:.3g} -> "
            + ("heteroscedastic" if het.heteroscedastic else "no evidence of heteroscedasticity")
        )
    for key, stats in calibration.servo_stats.items():
        lines.append(
            f"  {key}: train {stats['train_rmse_deg']:.3f} deg, test {stats['test_rmse_deg']:.3f}"
            f" deg ({stats['n_train']}/{stats['n_test']} samples)"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; returns the exit status (0 ok, 2 on bad input)."""
    args = build_parser().parse_args(argv)
    try:
        check_output_file(args.output, "-o/--output")
        png = None if args.no_plot else args.plot or args.output.with_suffix(".png")
        if png is not None:
            check_output_file(png, "--plot")
        config = CalibrationConfig(
            degree=args.degree,
            test_fraction=args.test_fraction,
            split_seed=args.seed,
            per_servo=args.per_servo,
            hysteresis=args.hysteresis,
            noise_degree=args.noise_degree,
            method=args.method,
        )
        data = read_sweeps_csv(args.sweeps)
        clean_stale_temporaries(args.output.parent)
        calibration = fit_calibration(data, config, source=str(args.sweeps))
        calibration.save(args.output)
        print(report(calibration))
        print(f"wrote {args.output}")
        if png is not None:
            from identification.plots import plot_calibration

            plot_calibration(data, calibration, png)
            print(f"wrote {png}")
    except (IdentificationError, LocoIOError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
