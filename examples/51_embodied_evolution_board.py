"""Thesis 5.3.2: embodied evolution of the Y-bot's sine gait through its serial board and camera.

The PC side is the code that would run against the real Y1: evaluations are driven in real
time over a serial link (pseudo-terminal, thesis frames with CRC) and measured by the overhead
camera (three-disc marker, HSV filter, pinhole floor model). Here the board is the simulated
one backed by the Exudyn Y-bot (``cosim.board``) and the camera renders the simulated marker.

Thesis settings: 13 sinusoidal parameters, population 20, 15 generations, 25 s evaluations,
servos zeroed before each evaluation, fitness d / d_max, state saved after every evaluation
(the full run takes about 2.3 h of wall time, as on the robot: resume it with the same
``--out``). Before each evaluation the operator hook puts the robot back at the start when it
has wandered more than 0.5 m (it would leave the camera's view), as the thesis's operator did.

Writes embodied_history.csv, embodied.png, embodied.json and embodied_checkpoint.json.

Run: python examples/51_embodied_evolution_board.py [--short] [--out DIR]
"""

from __future__ import annotations

import math
from pathlib import Path

from _common import cli, save_evolution_history, save_json

from cosim.adapters.board_plant import RobotCamera, RobotServoPlant
from cosim.learning.embodied import BoardEvaluator
from cosim.learning.evolution import EvolutionSettings, evolve, sine_gait_space
from hardware.board import BoardConfig, SimulatedBoard
from hardware.client import BoardClient
from multibody import build_robot, load_morphology

D_MAX = 0.1  # m per second of evaluation: fitness 1 = 10 cm/s (R: the thesis's d_max is not given)


def run(out_dir: str | Path, short: bool = False) -> dict:
    """Evolve over the serial link (or resume); write CSV/PNG/JSON; return the summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    duration, settle = (2.0, 0.5) if short else (25.0, 2.0)
    settings = (
        EvolutionSettings(population=3, elites=1, generations=2, seed=0)
        if short
        else EvolutionSettings(population=20, elites=2, generations=15, seed=0)
    )
    sim = build_robot(load_morphology("ybot"))
    plant = RobotServoPlant(sim)
    camera = RobotCamera(plant)
    space = sine_gait_space(sim.joint_names)
    moved = []

    def operator(generation: int, index: int, genome) -> str:
        pose = plant.floor_pose()
        if math.hypot(pose.x_m, pose.y_m) > 0.5:
            plant.reset()  # the operator carries the robot back under the camera
            moved.append((generation, index))
        return "run"

    board = SimulatedBoard.on_pty(BoardConfig(addresses=plant.addresses), plant=plant)
    with board, BoardClient(board.device, timeout_s=3.0) as pc:
        evaluate = BoardEvaluator(
            pc,
            plant.addresses,
            camera,
            camera.camera,
            duration_s=duration,
            settle_s=settle,
            d_max=D_MAX * duration,
        )

        def fitness(genome) -> float:
            broken = len(plant.failures)
            f = evaluate(genome)
            return 0.0 if len(plant.failures) > broken else f  # the robot "fell": fitness 0

        res = evolve(
            fitness,
            space,
            settings,
            checkpoint=out / "embodied_checkpoint.json",
            before=operator,
            progress=not short,
        )
        board_errors = board.error_count
    history = save_evolution_history(
        out, "embodied", res.history, "fitness d / d_max", "Embodied evolution, Y-bot"
    )
    summary = {
        "short": short,
        "settings": settings.__dict__,
        "evaluation_s": duration,
        "d_max_m": D_MAX * duration,
        "evaluations_this_run": len(evaluate.log),
        "evaluations": res.evaluations,
        "best_fitness": res.best_fitness,
        "best_speed_cm_s": 100 * res.best_fitness * D_MAX,
        "best_genome": dict(zip(space.names, res.best_genome.tolist(), strict=True)),
        "distances_m": [e["distance_m"] for e in evaluate.log],
        "marker_lost": evaluate.lost_marker,
        "robot_moved_back_before": moved,
        "board_errors": board_errors,
        "simulation_failures": plant.failures,
        "simulation_dropped_s": plant.dropped_s,
        "history": history,
    }
    save_json(out / "embodied.json", summary)
    return summary


if __name__ == "__main__":
    cli(run, __doc__.splitlines()[0])
