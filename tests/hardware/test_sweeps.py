"""Calibration routine end to end: simulated board on a pty -> sweeps CSV -> fitted calibration."""

import json

import numpy as np
import pytest

from hardware import sweeps
from hardware.board import BoardConfig, SimulatedBoard
from hardware.client import BoardClient
from hardware.errors import ConfigError
from hardware.sweeps import SweepPlan, record_sweeps
from identification import calibrate as calibrate_cli
from identification.calibration import Calibration, CalibrationConfig, fit_calibration
from identification.io import read_sweeps_csv, synthesize_sweeps
from identification.servo import ServoModel

SLOW = 3.0  # reply timeout (s), generous for a loaded machine
FAST = ServoModel(wn=300.0, zeta=1.0, rate_limit=5000.0)  # settles in ~20 ms


@pytest.fixture(scope="module")
def truth():
    return fit_calibration(synthesize_sweeps(seed=7), CalibrationConfig(method="forward"))


def test_cli_records_sweeps_that_recover_the_board_calibration(tmp_path, truth, capsys):
    config = BoardConfig(addresses=(4, 6), servo=FAST, report="counts", seed=1)
    csv_path = tmp_path / "sweeps.csv"
    with SimulatedBoard.on_pty(config, calibration=truth) as board:
        args = [board.device, "--addresses", "4,6", "-o", str(csv_path), "--step", "10"]
        assert sweeps.main([*args, "--sweeps", "2", "--settle", "80ms", "--timeout", "3s"]) == 0
    assert "wrote" in capsys.readouterr().out
    data = read_sweeps_csv(csv_path)  # the CSV reader's segment checks pass
    assert data.servos == ["4", "6"] and len(data) == 2 * 2 * 2 * 19
    one = data.for_servo(4)
    assert list(one.direction[:19]) == ["up"] * 19 and list(one.direction[19:38]) == ["down"] * 19
    np.testing.assert_array_equal(one.angle_deg[:19], np.arange(0.0, 181.0, 10.0))
    assert np.all(np.diff(one.time_s) > 0.07)  # board read times, at least the settling apart
    assert np.all(one.reading == np.round(one.reading))

    out = tmp_path / "calibration.json"
    args = [str(csv_path), "-o", str(out), "--no-plot", "--method", "forward"]
    assert calibrate_cli.main(args) == 0
    fitted = Calibration.load(out)
    assert json.loads(out.read_text())["degree"] == 4
    angles = np.linspace(15.0, 165.0, 31)
    recovered = fitted.reading_to_angle(truth.angle_to_reading(angles))
    np.testing.assert_allclose(recovered, angles, atol=3.0)


def test_record_sweeps_in_memory_and_plan_validation(truth):
    config = BoardConfig(addresses=(1,), servo=FAST, report="counts", seed=2)
    plan = SweepPlan((30.0, 60.0, 90.0), sweeps=1, settle_s=0.03)
    with SimulatedBoard.on_pty(config, calibration=truth) as board:
        with BoardClient(board.device, timeout_s=SLOW) as client:
            data = record_sweeps(client, (1,), plan)
    assert list(data.angle_deg) == [30.0, 60.0, 90.0, 90.0, 60.0, 30.0]
    expected = truth.angle_to_reading(data.angle_deg)
    sd = truth.reading_sd(data.angle_deg)
    assert np.all(np.abs(data.reading - expected) < 5 * sd + 1)
    assert SweepPlan.uniform(45.0).angles_deg == (0.0, 45.0, 90.0, 135.0, 180.0)
    with pytest.raises(ConfigError, match="strictly increasing"):
        SweepPlan((10.0, 10.0))
    with pytest.raises(ConfigError, match="sweeps"):
        SweepPlan(sweeps=0)
    with pytest.raises(ConfigError, match="step"):
        SweepPlan.uniform(0.0)


def test_cli_errors(capsys):
    assert sweeps.main(["loop://", "--addresses", "a,b"]) == 2
    assert "--addresses" in capsys.readouterr().err
    assert sweeps.main(["/dev/no-such-board", "--addresses", "1"]) == 2
    assert "/dev/no-such-board" in capsys.readouterr().err
    assert sweeps.main(["loop://", "--addresses", "1", "--settle", "0s", "--timeout", "100ms"]) == 2
    assert "no position reply" in capsys.readouterr().err
    for option, bad in (("--settle", "0.3"), ("--timeout", "-1s")):
        with pytest.raises(SystemExit) as info:
            sweeps.main(["loop://", "--addresses", "1", f"{option}={bad}"])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert option in err and repr(bad) in err
