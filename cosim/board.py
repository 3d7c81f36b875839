"""``python -m cosim.board ROBOT``: the simulated servo board, backed by the multibody robot.

The same board as ``python -m hardware.board`` (frames, stream, calibration, pty or socket),
but its servos are the hinges of an Exudyn robot simulated in real time
(:class:`cosim.adapters.board_plant.RobotServoPlant`): actuate frames set the servo targets,
position frames report the simulated hinge angles (0-180 deg, 90 = straight).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from hardware.board.cli import build_parser, serve
from loco_io import number_argument

USAGE = """Serve a simulated servo board whose servos are a simulated robot's hinges.

Prints one line, ``board on <device or URL>``, then serves until Ctrl-C / SIGTERM or
--duration. Board addresses default to 0 .. n_joints - 1 in the robot's joint order; angles are
0-180 deg with 90 deg for a straight hinge.
"""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on bad arguments)."""
    parser = build_parser("python -m cosim.board", USAGE, default_addresses=None)
    parser.add_argument("robot", help="built-in morphology (ybot, minibot, ...) or a file")
    parser.add_argument(
        "--cof", type=number_argument(0.0), default=0.8, help="coefficient of friction (>= 0)"
    )
    args = parser.parse_args(argv)

    from cosim.adapters.board_plant import RobotServoPlant
    from multibody import MultibodyError, SimSettings, build_robot, load_morphology

    try:
        sim = build_robot(load_morphology(args.robot), SimSettings(cof=args.cof))
    except MultibodyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.addresses is None:
        args.addresses = ",".join(str(i) for i in range(sim.n_joints))
    print(f"robot {sim.morphology.name}: joints {', '.join(sim.joint_names)}", flush=True)
    return serve(args, make_plant=lambda addresses: RobotServoPlant(sim, addresses))


if __name__ == "__main__":
    sys.exit(main())
