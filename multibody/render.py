"""Command line: render a short clip of a robot configuration (headless).

Examples
--------
``python -m multibody.render ybot --duration 3s -o ybot.gif``
``python -m multibody.render path/to/robot.toml --duration 2 --still -o frames/``
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from multibody._contact import CONTACT_MODELS
from multibody._gaits import SineGait, demo_gait
from multibody._loader import load_morphology
from multibody._render import RenderSettings, render_clip
from multibody._settings import SimSettings
from multibody.errors import MultibodyError, SettingsError


def parse_duration(text: str) -> float:
    """``"3s"``, ``"3 s"``, ``"2.5"`` or ``"500ms"`` -> seconds."""
    t = text.strip().lower().replace(" ", "")
    scale = 1.0
    if t.endswith("ms"):
        t, scale = t[:-2], 1e-3
    elif t.endswith("s"):
        t = t[:-1]
    try:
        value = float(t) * scale
    except ValueError:
        raise SettingsError(
            f"--duration: cannot read {text!r} as a time (e.g. 3s, 500ms)"
        ) from None
    if not value > 0:
        raise SettingsError(f"--duration must be > 0 s, got {text!r}")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    ap = argparse.ArgumentParser(
        prog="python -m multibody.render",
        description="Simulate a robot configuration and render it to a GIF, MP4 or PNG frames.",
    )
    ap.add_argument("robot", help="registered morphology name (e.g. ybot) or a TOML/YAML file")
    ap.add_argument("-o", "--output", required=True, help="clip.gif, clip.mp4 or a folder")
    ap.add_argument("--duration", default="3s", help="simulated time, e.g. 3s (default 3s)")
    ap.add_argument("--still", action="store_true", help="zero set-points instead of a gait")
    ap.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    ap.add_argument("--cof", type=float, default=0.8, help="ground friction coefficient")
    ap.add_argument("--contact", default="default", choices=CONTACT_MODELS.names())
    args = ap.parse_args(argv)
    try:
        morph = load_morphology(args.robot)
        gait = demo_gait(morph)
        if args.still:
            n = len(morph.joint_names)
            gait = SineGait((0.0,) * n, (0.0,) * n, name="still")
        rec = render_clip(
            morph,
            args.output,
            parse_duration(args.duration),
            gait,
            SimSettings(cof=args.cof, contact=args.contact),
            RenderSettings(fps=args.fps),
        )
    except MultibodyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.output} ({len(rec)} frames of {morph.name}, gait {gait.name!r})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
