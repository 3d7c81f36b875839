import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from identification import calibrate, synth
from identification import filter as filter_cli


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    path = tmp_path_factory.mktemp("cli")
    assert (
        synth.main(
            [
                "-o",
                str(path / "sweeps.csv"),
                "--trace",
                str(path / "trace.csv"),
                "--duration",
                "6s",
                "--sweeps",
                "2",
            ]
        )
        == 0
    )
    return path


def test_calibrate_then_filter(workdir, capsys):
    cal = workdir / "calibration.json"
    assert calibrate.main([str(workdir / "sweeps.csv"), "-o", str(cal)]) == 0
    out = capsys.readouterr().out
    assert "test RMSE" in out and "noise model (linear" in out and "Breusch-Pagan" in out
    data = json.loads(cal.read_text())
    assert data["degree"] == 4 and data["split_seed"] == 0
    assert 2.0 < data["test_rmse_deg"] < 8.0
    png = cal.with_suffix(".png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    filtered = workdir / "filtered.csv"
    assert (
        filter_cli.main(
            [str(workdir / "trace.csv"), "--calibration", str(cal), "-o", str(filtered)]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "mean NIS" in out
    with filtered.open() as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 300
    truth = np.array([float(r["angle_deg"]) for r in rows])
    raw = np.array([float(r["raw_angle_deg"]) for r in rows])
    filt = np.array([float(r["filtered_angle_deg"]) for r in rows])
    assert np.sqrt(np.mean((filt - truth) ** 2)) < 0.4 * np.sqrt(np.mean((raw - truth) ** 2))
    assert filtered.with_suffix(".png").is_file()


def test_filter_cli_constant_velocity_without_tuning(workdir, capsys):
    cal = workdir / "cal_cv.json"
    assert (
        calibrate.main(
            [
                str(workdir / "sweeps.csv"),
                "-o",
                str(cal),
                "--no-plot",
                "--degree",
                "auto",
                "--per-servo",
                "--method",
                "forward",
            ]
        )
        == 0
    )
    assert not cal.with_suffix(".png").exists()
    code = filter_cli.main(
        [
            str(workdir / "trace.csv"),
            "--calibration",
            str(cal),
            "--model",
            "constant_velocity",
            "--no-tune",
            "--qc",
            "5000",
            "-o",
            str(workdir / "cv.csv"),
        ]
    )
    assert code == 0
    assert "constant_velocity" in capsys.readouterr().out


def test_cli_errors_are_reported(workdir, capsys):
    bad = workdir / "bad.csv"
    bad.write_text("servo,direction,angle_deg,reading,time_s\n0,up,0,seventy,0\n")
    assert calibrate.main([str(bad), "-o", str(workdir / "x.json")]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "row 2" in err and "'reading'" in err
    with pytest.raises(SystemExit) as info:  # argparse: exit status 2, one line naming it
        calibrate.main([str(workdir / "sweeps.csv"), "--degree", "four"])
    assert info.value.code == 2 and "--degree" in capsys.readouterr().err
    assert (
        filter_cli.main(
            [str(workdir / "trace.csv"), "--calibration", str(workdir / "missing.json")]
        )
        == 2
    )
    assert "not found" in capsys.readouterr().err


def test_module_entry_points(tmp_path):
    """``python -m identification.calibrate`` then ``... .filter`` in fresh interpreters."""

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", *args], capture_output=True, text=True, timeout=120, check=False
        )

    args = ["-o", str(tmp_path / "s.csv"), "--trace", str(tmp_path / "t.csv")]
    assert synth.main([*args, "--sweeps", "1", "--duration", "3s"]) == 0  # in-process (fixture)
    done = run(
        "identification.calibrate",
        str(tmp_path / "s.csv"),
        "-o",
        str(tmp_path / "c.json"),
        "--no-plot",
    )
    assert done.returncode == 0, done.stderr
    assert "weights w0..w4" in done.stdout and "wrote" in done.stdout
    assert (tmp_path / "c.json").is_file()
    done = run(
        "identification.filter",
        str(tmp_path / "t.csv"),
        "--calibration",
        str(tmp_path / "c.json"),
        "--model",
        "sinusoidal_offset",
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "t_filtered.csv").is_file() and (tmp_path / "t_filtered.png").is_file()
