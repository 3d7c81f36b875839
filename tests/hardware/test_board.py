"""The simulated board end to end: a pseudo-terminal, pyserial on the PC side, real frames."""

import subprocess
import sys
import time

import numpy as np
import pytest

from hardware.board import BoardConfig, SimulatedBoard
from hardware.board import cli as board_cli
from hardware.client import BoardClient
from hardware.errors import ConfigError, LinkError
from hardware.protocol import (
    UINT32_MOD,
    DataField,
    Frame,
    MessageType,
    elapsed_us,
    encode_frame,
)
from hardware.transport import SocketServerChannel
from identification.calibration import CalibrationConfig, fit_calibration
from identification.io import synthesize_sweeps
from identification.servo import ServoModel

SLOW = 3.0  # reply timeout (s): generous, the suite shares two cores with other work


@pytest.fixture
def board_and_client(request):
    config = getattr(request, "param", BoardConfig(addresses=(2, 5, 7)))
    board = SimulatedBoard.on_pty(config).start()
    client = BoardClient(board.device, timeout_s=SLOW)
    yield board, client
    client.close()
    board.stop()


@pytest.fixture(scope="module")
def calibration():
    return fit_calibration(synthesize_sweeps(seed=3), CalibrationConfig(method="forward"))


def test_time_requests_follow_the_wall_clock_across_the_rollover():
    config = BoardConfig(addresses=(1,), clock_start_us=UINT32_MOD - 150_000)
    with (
        SimulatedBoard.on_pty(config) as board,
        BoardClient(board.device, timeout_s=SLOW) as client,
    ):
        before_1 = time.monotonic()
        first = client.board_time_us()
        after_1 = time.monotonic()
        time.sleep(0.3)
        before_2 = time.monotonic()
        second = client.board_time_us()
        after_2 = time.monotonic()
    assert second < first  # the 32-bit clock wrapped
    # each board time was taken between its request and its reply, whatever the load
    elapsed = elapsed_us(second, first) * 1e-6
    assert before_2 - after_1 - 1e-3 <= elapsed <= after_2 - before_1 + 1e-3


def test_positions_in_request_order_with_read_offsets(board_and_client):
    board, client = board_and_client
    reading = client.read_positions((7, 2))
    assert reading.frame.addresses == (7, 2) and reading.frame.id % 2 == 1  # board ids odd
    assert reading.positions == {7: 90.0, 2: 90.0}
    assert reading.read_offsets_us == {7: -300, 2: -150}
    assert set(client.read_positions().positions) == {2, 5, 7}  # empty request = every servo


def test_actuate_moves_the_servo_no_faster_than_its_rate_limit():
    servo = ServoModel(wn=40.0, zeta=0.9, rate_limit=100.0)
    config = BoardConfig(addresses=(3, 4), servo=servo)
    with (
        SimulatedBoard.on_pty(config) as board,
        BoardClient(board.device, timeout_s=SLOW) as client,
    ):
        client.actuate({3: 30.0, 4: 250.0})  # 250 deg is clipped to the 180 deg limit
        readings = []
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            readings.append(client.read_positions((3, 4)))
            last = readings[-1].positions
            if abs(last[3] - 30.0) < 0.05 and abs(last[4] - 180.0) < 0.05:
                break
            time.sleep(0.03)
        assert last == pytest.approx({3: 30.0, 4: 180.0}, abs=0.05)
        assert board.angles() == pytest.approx({3: 30.0, 4: 180.0}, abs=0.05)
    # the servo passed through intermediate angles, never faster than 100 deg/s (board clock)
    angle = np.array([r.positions[3] for r in readings])
    t_s = np.array([elapsed_us(r.time_us, readings[0].time_us) for r in readings]) * 1e-6
    assert np.any((angle > 35.0) & (angle < 85.0))
    assert np.all(np.abs(np.diff(angle)) <= 100.0 * np.diff(t_s) + 1e-3)  # stamps = plant times


def test_stream_starts_and_stops(board_and_client):
    board, client = board_and_client
    client.start_stream()
    readings = client.stream_readings(15, timeout_s=3.0)
    client.stop_stream()
    assert all(r.frame.addresses == (2, 5, 7) for r in readings)
    periods = np.diff([r.time_us for r in readings]) * 1e-6
    assert np.all(periods > 0)
    assert np.median(periods) == pytest.approx(0.02, abs=0.01)
    time.sleep(0.1)
    client.drain()
    assert client.link.poll(0.15) == []  # stopped
    assert not board.streaming


def test_board_survives_garbage_and_bad_frames(board_and_client):
    board, client = board_and_client
    good = encode_frame(Frame(100, MessageType.TIME_REQUEST))
    corrupt = bytearray(good)
    corrupt[2] = ord("7")  # id digit changed: the CRC no longer matches
    channel = client.link.channel
    channel.write(b"\x00\xffnoise$$" + bytes(corrupt) + b"#!1;%0;[1]<0>{(")  # partial frame
    channel.write(encode_frame(Frame(102, MessageType.ACTUATE, 0, (9,), (DataField(10.0),))))
    channel.write(encode_frame(Frame(104, MessageType.TIME, 5)))
    assert client.board_time_us() >= 0  # still answering
    with pytest.raises(LinkError, match=r"addresses \[9\]"):
        client.read_positions((9,), timeout_s=0.3)
    text = "\n".join(board.errors)
    assert "checksum" in text and "partial frame" in text
    assert "unknown address 9" in text and "does not accept TIME" in text
    assert board.error_count >= 5


@pytest.mark.parametrize(
    "board_and_client", [BoardConfig(addresses=(1,), checksum=False)], indirect=True
)
def test_plain_thesis_frames_without_checksum(board_and_client):
    board, client = board_and_client
    client.link.checksum = False
    assert client.read_positions((1,)).positions == {1: 90.0}
    assert board.error_count == 0


def test_required_checksums_reject_plain_frames():
    config = BoardConfig(addresses=(1,), require_checksum=True)
    with (
        SimulatedBoard.on_pty(config) as board,
        BoardClient(board.device, timeout_s=SLOW) as client,
    ):
        client.link.checksum = False
        with pytest.raises(LinkError):
            client.board_time_us(timeout_s=0.3)
        client.link.checksum = True
        assert client.board_time_us() >= 0
    assert "required" in "\n".join(board.errors)


def test_calibrated_readings_carry_the_potentiometer_noise(calibration):
    config = BoardConfig(addresses=(0,), report="counts", initial_angle_deg=120.0, seed=4)
    with SimulatedBoard.on_pty(config, calibration=calibration) as board:
        with BoardClient(board.device, timeout_s=SLOW) as client:
            counts = np.array([client.read_positions().positions[0] for _ in range(60)])
    assert np.all(counts == np.round(counts))  # whole ADC counts
    mean, sd = calibration.angle_to_reading(120.0), calibration.reading_sd(120.0)
    assert counts.mean() == pytest.approx(mean, abs=4 * sd / np.sqrt(counts.size) + 0.5)
    assert counts.std(ddof=1) == pytest.approx(sd, rel=0.35)
    config = BoardConfig(addresses=(0,), report="deg", initial_angle_deg=120.0, seed=5)
    with SimulatedBoard.on_pty(config, calibration=calibration) as board:
        with BoardClient(board.device, timeout_s=SLOW) as client:
            angles = np.array([client.read_positions().positions[0] for _ in range(60)])
    expected_sd = calibration.measurement_sd_deg(120.0)
    assert angles.mean() == pytest.approx(120.0, abs=4 * expected_sd / np.sqrt(60) + 0.5)
    assert angles.std(ddof=1) == pytest.approx(expected_sd, rel=0.35)


def test_bad_configuration(calibration):
    with pytest.raises(ConfigError, match="addresses"):
        BoardConfig(addresses=(1, 1))
    with pytest.raises(ConfigError, match="300"):
        BoardConfig(addresses=(300,))
    with pytest.raises(ConfigError, match="report"):
        BoardConfig(report="volts")
    with pytest.raises(ConfigError, match="initial_angle_deg"):
        BoardConfig(initial_angle_deg=200.0)
    with pytest.raises(ConfigError, match="needs a calibration"):
        SimulatedBoard.on_pty(BoardConfig(report="counts"))
    per_servo = fit_calibration(synthesize_sweeps(seed=3), CalibrationConfig(per_servo=True))
    with pytest.raises(ConfigError, match=r"board addresses \[7\]"):
        SimulatedBoard.on_pty(BoardConfig(addresses=(0, 7)), calibration=per_servo)
    with BoardClient("loop://") as client, pytest.raises(LinkError, match="at least one"):
        client.actuate({})


def test_board_behind_a_socket_url():
    channel = SocketServerChannel()
    with SimulatedBoard(channel, BoardConfig(addresses=(1,))) as board:
        with BoardClient(channel.url, timeout_s=SLOW) as client:
            assert client.read_positions().positions == {1: 90.0}
    assert board.frames_received == 1


def test_board_command_line_serves_another_process():
    proc = subprocess.Popen(
        [sys.executable, "-m", "hardware.board", "--addresses", "3,4", "--duration", "60s"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline()
        assert line.startswith("board on "), line + proc.stderr.read()
        with BoardClient(line.split()[-1], timeout_s=2.0) as client:
            assert client.read_positions((4, 3)).positions == {4: 90.0, 3: 90.0}
        proc.terminate()
        out, err = proc.communicate(timeout=20)
        assert proc.returncode == 0, err
        assert "stopped after 1 frames, 0 errors" in out
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_board_command_line_rejects_bad_arguments(capsys):
    assert board_cli.main(["--addresses", "1,x"]) == 2
    assert "--addresses" in capsys.readouterr().err
    assert board_cli.main(["--report", "counts"]) == 2
    assert "needs a calibration" in capsys.readouterr().err


def test_board_duration_takes_the_syntax_of_every_cli(capsys):
    parser = board_cli.build_parser()
    assert parser.parse_args(["--duration", "250ms"]).duration == pytest.approx(0.25)
    assert parser.parse_args(["--duration", "2min"]).duration == pytest.approx(120.0)
    assert parser.parse_args(["--stream-period", "5ms"]).stream_period == pytest.approx(0.005)
    assert parser.parse_args([]).stream_period == pytest.approx(0.02)
    for bad, why in (("60", "accepted forms"), ("-5s", "cannot be negative"), ("5 sec", "50ms")):
        with pytest.raises(SystemExit) as info:
            board_cli.main([f"--duration={bad}"])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert "--duration" in err and repr(bad) in err and why in err
        assert "Traceback" not in err


def test_board_serves_for_the_given_duration(capsys):
    assert board_cli.main(["--addresses", "1", "--duration", "100ms"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("board on ") and "stopped after 0 frames, 0 errors" in out
