"""The simulated board backed by the Exudyn robot (SPEC 6), end to end over real channels.

A PC-side :class:`hardware.client.BoardClient` talks frames over a pseudo-terminal to a
:class:`hardware.board.SimulatedBoard` whose servos are a :class:`multibody.RobotSim`'s hinges;
the overhead camera renders the simulated marker and the PC measures it with the vision code.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time

import numpy as np
import pytest

from cosim.adapters.board_plant import RobotCamera, RobotServoPlant
from cosim.board import main as board_main
from hardware.board import BoardConfig, SimulatedBoard
from hardware.client import BoardClient
from hardware.errors import ConfigError
from hardware.vision import distance_travelled, find_marker
from multibody import build_robot, load_morphology, validation_gaits

SLOW = 3.0  # reply timeout (s): the suite shares two cores


def _board(robot: str, addresses=None):
    sim = build_robot(load_morphology(robot))
    plant = RobotServoPlant(sim, addresses)
    board = SimulatedBoard.on_pty(BoardConfig(addresses=plant.addresses), plant=plant)
    return sim, plant, board  # `with board` starts it


def test_hinge_follows_an_actuate_frame_at_the_servo_speed():
    sim, plant, board = _board("ybot", (10, 11, 12, 13))
    with board, BoardClient(board.device, timeout_s=SLOW) as pc:
        start = pc.read_positions().positions
        assert start == pytest.approx(dict.fromkeys((10, 11, 12, 13), 90.0), abs=0.5)
        t0 = time.monotonic()
        pc.actuate({12: 130.0})  # the spine hinge to +40 deg
        trace = []
        while time.monotonic() - t0 < 2.0:
            reading = pc.read_positions((12,))
            trace.append((time.monotonic() - t0, reading.positions[12]))
            time.sleep(0.02)
    times, angles = np.array(trace).T
    # reaches the set-point (servo dead band 0.5 deg, gravity load on the hinge)
    assert abs(angles[-1] - 130.0) < 2.0
    # not faster than the servo's no-load speed: 40 deg at 261 deg/s takes >= 0.15 s of
    # simulated time, and simulated time never runs ahead of the wall clock
    speed = np.diff(angles) / np.diff(times)
    assert np.max(speed) < 1.2 * math.degrees(sim._sys.servos[2].no_load_speed)
    assert angles[times < 0.1].max() < 125.0
    assert sim.time <= times[-1] + 0.2  # the plant follows the board's wall clock
    assert board.error_count == 0


def test_a_gait_sent_over_serial_crawls_and_the_camera_measures_it():
    sim, plant, board = _board("ybot")
    camera = RobotCamera(plant)
    gait = validation_gaits("ybot")[2]
    cam = camera.camera
    with board, BoardClient(board.device, timeout_s=SLOW) as pc:
        first = cam.floor_pose(find_marker(camera.read()))
        true_first = plant.floor_pose()
        t0 = time.monotonic()
        while (t := time.monotonic() - t0) < 4.0:  # the PC's control loop, 50 Hz
            q = gait.targets(t, ramp=min(1.0, t))
            pc.actuate({a: 90.0 + math.degrees(v) for a, v in zip(plant.addresses, q, strict=True)})
            time.sleep(0.02)
        last = cam.floor_pose(find_marker(camera.read()))
        true_last = plant.floor_pose()
    measured = distance_travelled(first, last)
    true = distance_travelled(true_first, true_last)
    assert true > 0.03  # the robot crawled (11.0 cm measured)
    # the camera sees what the simulation did: two detections, each within about one 2.9 mm
    # pixel (3.0 mm difference measured)
    assert measured == pytest.approx(true, abs=0.006)
    # the plant follows the wall clock; on a loaded machine it may fall behind and drop time
    assert sim.time + plant.dropped_s == pytest.approx(time.monotonic() - t0, abs=0.5)
    assert sim.time > 2.0
    assert board.error_count == 0


def test_plant_rejects_addresses_that_do_not_match_the_joints():
    sim = build_robot(load_morphology("minibot"))
    with pytest.raises(ConfigError, match="has 2 joints .* needs 2 distinct board addresses"):
        RobotServoPlant(sim, (1, 2, 3))
    with pytest.raises(ConfigError, match="distinct"):
        RobotServoPlant(sim, (4, 4))
    with pytest.raises(ConfigError, match="max_lag_s >= step_s"):
        RobotServoPlant(sim, step_s=0.01, max_lag_s=0.001)


def test_backlog_beyond_the_lag_limit_is_dropped_not_simulated_in_a_burst():
    sim = build_robot(load_morphology("minibot"))
    plant = RobotServoPlant(sim, max_lag_s=0.05)
    plant.advance(0.005)  # less than a set-point step: nothing simulated yet
    assert sim.time == 0.0
    plant.advance(0.007)  # 12 ms in all: one 10 ms step
    assert sim.time == pytest.approx(0.01)
    plant.advance(1.0)  # a stall: only the 50 ms limit is simulated
    assert sim.time == pytest.approx(0.06)
    assert plant.dropped_s == pytest.approx(1.0 - 0.05 + 0.002, abs=1e-9)


def test_board_command_line_serves_a_simulated_robot():
    proc = subprocess.Popen(
        [sys.executable, "-m", "cosim.board", "minibot", "--duration", "60s"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        lines = []
        while len(lines) < 5 and not (lines and lines[-1].startswith("board on ")):
            lines.append(proc.stdout.readline())  # exudyn's import note, the robot, the board
        board_line = next((ln for ln in lines if ln.startswith("board on ")), None)
        assert board_line, "".join(lines) + proc.stderr.read()
        assert any("joints head_hinge, tail_hinge" in ln for ln in lines), lines
        with BoardClient(board_line.split()[-1], timeout_s=SLOW) as pc:
            assert pc.read_positions().positions == pytest.approx({0: 90.0, 1: 90.0}, abs=0.5)
            pc.actuate({0: 60.0})
            time.sleep(1.0)
            assert pc.read_positions((0,)).positions[0] == pytest.approx(60.0, abs=2.0)
        proc.terminate()
        out, err = proc.communicate(timeout=20)
        assert proc.returncode == 0, err
        assert "stopped after 3 frames, 0 errors" in out
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_board_command_line_rejects_a_bad_robot_or_addresses(capsys):
    assert board_main(["nosuch", "--duration", "0s"]) == 2
    assert "unknown morphology 'nosuch'" in capsys.readouterr().err
    assert board_main(["minibot", "--addresses", "0,1,2", "--duration", "0s"]) == 2
    assert "needs 2 distinct board addresses" in capsys.readouterr().err


def test_a_diverged_simulation_is_recorded_and_the_robot_reset():
    from multibody import SimSettings

    settings = SimSettings(max_speed=0.05)
    sim = build_robot(load_morphology("minibot"), settings)
    plant = RobotServoPlant(sim)
    plant.command(0, 170.0)  # a fast swing: the half-module passes the tight 5 cm/s limit
    for _ in range(50):
        plant.advance(0.01)
    assert plant.failures and "limit 0.05 m/s" in plant.failures[0]
    assert sim.time < 0.5  # it was reset to the start after the failure
    assert plant.angle(0) == pytest.approx(90.0, abs=0.5)
