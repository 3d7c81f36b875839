"""``python -m cosim.run ybot --delay 50ms``: run one robot experiment from the command line.

A thin CLI: it parses the arguments into a :class:`cosim.experiment.RunConfig` (starting from
a scenario file when the target is one) and calls :func:`cosim.experiment.run_experiment`.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import replace

from loco_io import ArgumentParser, duration_argument

from .durations import ACCEPTED_FORMS
from .errors import CosimError
from .experiment import CONTROLLERS, Outputs, RunConfig, run_experiment
from .gait import load_gait
from .links import POLICIES, LinkSettings
from .registry import PLUGIN_ENV, PLUGIN_GROUP, load_plugins
from .scenario import is_scenario_file, load_scenario

__all__ = ["build_parser", "config_from_args", "format_summary", "main"]


#: ``type=`` of every duration option: the one duration parser of every CLI (``loco_io``).
_duration = duration_argument()


def _probability(text: str) -> float:
    try:
        v = float(text.rstrip("%")) / (100 if text.endswith("%") else 1)
    except ValueError as e:
        raise argparse.ArgumentTypeError(
            f"invalid probability {text!r}; give a number in [0, 1] or a percentage like 5%"
        ) from e
    if not 0 <= v <= 1:
        raise argparse.ArgumentTypeError(f"probability {text!r} is outside [0, 1]")
    return v


def _window(text: str) -> tuple[float, float]:
    start, sep, end = text.partition(":")
    if not sep:
        raise argparse.ArgumentTypeError(f"invalid window {text!r}; give START:END, e.g. 15s:20s")
    a, b = _duration(start), _duration(end)
    if not a < b:
        raise argparse.ArgumentTypeError(f"invalid window {text!r}: START must be before END")
    return (a, b)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m cosim.run``."""
    p = ArgumentParser(
        prog="python -m cosim.run",
        description="Co-simulate a modular robot with a distributed CPG over lossy, delayed "
        "links on the Exudyn plant, and write time series, a JSON summary and plots.",
        epilog=f"Durations: {ACCEPTED_FORMS}.",
    )
    p.add_argument(
        "target",
        help="built-in morphology (ybot, yamor_snake, ...), a morphology "
        "file, or a scenario file (.toml/.yaml with an [experiment] table)",
    )
    p.add_argument("--duration", type=_duration, help="simulated time (default 20s)")
    p.add_argument("--delay", type=_duration, help="link delay (default 0ms)")
    p.add_argument(
        "--comm-period",
        type=_duration,
        help="communication period of every link (default: every control step)",
    )
    p.add_argument("--jitter", type=_duration, help="random extra delay, up to this much")
    p.add_argument("--loss", type=_probability, help="i.i.d. packet loss probability")
    p.add_argument(
        "--policy",
        choices=POLICIES.names(),
        help=f"between messages: {', '.join(POLICIES.names())} (default hold)",
    )
    p.add_argument(
        "--controller",
        choices=CONTROLLERS.accepted(),
        metavar="NAME",
        help=f"controller: {', '.join(CONTROLLERS.names())} (default cpg)",
    )
    p.add_argument("--params", metavar="FILE", help="gait parameters (TOML/JSON)")
    p.add_argument("--cof", type=float, help="coefficient of friction (default 0.8)")
    p.add_argument("--seed", type=int, help="random seed (default 0)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/<timestamp>)")
    p.add_argument(
        "--plot",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="write PNG plots (default on)",
    )
    p.add_argument(
        "--video", action="store_true", default=None, help="write an animated top view (GIF)"
    )
    p.add_argument(
        "--control-step", type=_duration, help="step of the module controllers (default 10ms)"
    )
    p.add_argument("--plant-step", type=_duration, help="macro step of the plant (default 10ms)")
    p.add_argument(
        "--initial-phases",
        choices=("random", "zero"),
        help="CPG start: seeded random phases (default) or all zero",
    )
    p.add_argument(
        "--plot-window",
        type=_window,
        metavar="START:END",
        help="time window of the time-series plots, e.g. 15s:20s (default the whole run)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--plugin",
        action="append",
        default=[],
        metavar="MODULE",
        help=f"import MODULE first (it may register controllers or link policies); also "
        f"${PLUGIN_ENV} (comma separated) and the entry-point group {PLUGIN_GROUP}",
    )
    return p


def config_from_args(args: argparse.Namespace) -> RunConfig:
    """Merge a scenario file (if given) with the command-line options."""
    if is_scenario_file(args.target):
        cfg = load_scenario(args.target)
    else:
        cfg = RunConfig(morphology=args.target)
    link = cfg.link
    changes = {
        "delay": args.delay,
        "period": args.comm_period,
        "jitter": args.jitter,
        "loss": args.loss,
        "policy": args.policy,
    }
    changes = {k: v for k, v in changes.items() if v is not None}
    if changes:
        link = replace(link, **changes)
    timing = {
        k: getattr(args, k) for k in ("control_step", "plant_step") if getattr(args, k) is not None
    }
    if timing:
        cfg = replace(cfg, timing=replace(cfg.timing, **timing))
    if link.period is None:
        link = replace(link, period=cfg.timing.control_step)
    link = LinkSettings(**{f: getattr(link, f) for f in link.__dataclass_fields__})
    out = cfg.outputs
    out = Outputs(
        folder=args.out if args.out is not None else out.folder,
        plot=out.plot if args.plot is None else args.plot,
        video=out.video if args.video is None else args.video,
        plot_window=out.plot_window if args.plot_window is None else args.plot_window,
    )
    kw = {"link": link, "outputs": out}
    for name in ("duration", "controller", "cof", "seed", "initial_phases"):
        if getattr(args, name) is not None:
            kw[name] = getattr(args, name)
    if args.params is not None:
        kw["gait"] = load_gait(args.params)
    return replace(cfg, **kw)


def _seconds(value: float | None) -> str:
    """A link duration (s) as printed."""
    return "none" if value is None else f"{value:g}"


def format_summary(summary: dict) -> str:
    """Human-readable summary lines."""
    r, s = summary["results"], summary["settings"]
    ln = s["link"]
    lines = [
        f"robot {summary['info']['morphology']} ({', '.join(summary['info']['modules'])}), "
        f"controller {s['controller']}, {s['duration']:g} s simulated in "
        f"{r['wall_time_s']:.1f} s ({r['real_time_factor']:.1f}x real time)",
        f"links: period {_seconds(ln['period'])} s, delay {_seconds(ln['delay'])} s, "
        f"jitter {_seconds(ln['jitter'])} s, "
        f"loss {ln['loss']}, policy {ln['policy']}",
        f"net displacement {100 * r['distance_m']:.1f} cm, speed {r['speed_cm_s']:.2f} cm/s, "
        f"{'upright' if r['upright_at_end'] else 'FLIPPED'} at the end",
        f"path {100 * r['path']['path_length_m']:.1f} cm, speed along the heading "
        f"{r['path']['speed_along_heading_cm_s']:.2f} cm/s, lateral drift "
        f"{100 * r['path']['lateral_drift_m']:.1f} cm "
        f"({100 * r['path']['lateral_drift_ratio']:.0f} % of the distance), heading drift "
        f"{r['path']['heading_drift_rad']:+.2f} rad",
    ]
    if "phase_lag" in r:
        pl = r["phase_lag"]
        lines.append(
            f"phase-lag error over {pl['window_s'][0]:.1f}-{pl['window_s'][1]:.1f} s: mean "
            f"{pl['mean_abs_error_rad']:.3f} rad, max {pl['max_abs_error_rad']:.3f} rad"
        )
        if "pattern" in pl:
            lines.append(f"phase pattern: {pl['pattern']['description']}")
    lk = r["links"]
    lines.append(
        f"messages: {lk['sent']} sent, {lk['delivered']} delivered, {lk['lost']} lost "
        f"({100 * lk['loss_ratio']:.1f} %), {lk['stale']} stale"
    )
    ps = r.get("plant_solver")
    if ps:
        lines.append(
            f"plant solver: {ps['steps']} steps, {ps['newton_iterations']} Newton iterations, "
            f"{ps['jacobians']} Jacobians, {ps['recoveries']} re-solve"
            f"{'' if ps['recoveries'] == 1 else 's'} of a failed interval"
        )
    if summary.get("files"):
        lines.append(f"output: {summary['files']['summary'].rsplit('/', 1)[0]}")
    return "\n".join(lines)


def _load_plugins(argv: Sequence[str] | None) -> None:
    """Import the plugins before the parser is built (their names become valid choices)."""
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--plugin", action="append", default=[])
    known, _ = pre.parse_known_args(argv)
    try:
        load_plugins(known.plugin)
    except CosimError as e:
        build_parser().exit(2, f"python -m cosim.run: error: {e}\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    _load_plugins(argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.controller is not None and args.controller not in CONTROLLERS.names():
        new = CONTROLLERS.canonical(args.controller)  # a deprecated alias: say so
        old = args.controller
        print(f"{parser.prog}: --controller {old} is deprecated, use {new}", file=sys.stderr)
        args.controller = new
    try:
        cfg = config_from_args(args)
        summary = run_experiment(cfg, progress=False if args.quiet else None)
    except CosimError as e:
        parser.exit(2, f"{parser.prog}: error: {e}\n")
    except Exception as e:  # multibody errors (unknown morphology, diverged) end here
        from multibody import MultibodyError

        if isinstance(e, MultibodyError):
            parser.exit(2, f"{parser.prog}: error: {e}\n")
        raise
    print(format_summary(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
