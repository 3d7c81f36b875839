"""Bad input to the identification commands: exit 2, one line naming the value, nothing written.

Each case runs the real command line in a subprocess (issue 12, item 4).
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from identification import calibrate, synth

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("validation")
    (d / "binary.csv").write_bytes(bytes(range(256)) * 4)
    (d / "latin1.csv").write_bytes(
        b"servo,direction,angle_deg,reading,time_s\n0,up,1,\xe9t\xe9,0\n"
    )
    (d / "huge_field.csv").write_text(
        "servo,direction,angle_deg,reading,time_s\n0,up,1," + "1" * 200_000 + ",0\n"
    )
    (d / "folder.csv").mkdir()
    (d / "a_file").write_text("x")
    assert synth.main(["-o", str(d / "s.csv"), "--trace", str(d / "t.csv"), "--sweeps", "1"]) == 0
    assert calibrate.main([str(d / "s.csv"), "-o", str(d / "c.json"), "--no-plot"]) == 0
    return d


def run(cwd, *args):
    out = cwd / "out"
    done = subprocess.run(
        [sys.executable, "-m", *args],
        cwd=cwd,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    return done, out


def SLOW(*case):  # noqa: N802  (more cases of a class already covered by a fast one)
    return pytest.param(*case, marks=pytest.mark.slow)


CASES = [
    # (command and arguments, text the one-line message must contain)
    (["identification.calibrate", "binary.csv", "-o", "new.json"], "row 2: not UTF-8 (byte 0x80"),
    SLOW(["identification.calibrate", "latin1.csv", "-o", "new.json"], "latin1.csv, row 2"),
    (["identification.calibrate", "huge_field.csv", "-o", "new.json"], "row 2: cannot read it as"),
    (["identification.calibrate", "folder.csv", "-o", "new.json"], "folder.csv: is a folder"),
    SLOW(["identification.calibrate", "missing.csv", "-o", "new.json"], "file not found"),
    (["identification.calibrate", "s.csv", "-o", "out/sub/c.json"], "'out/sub' of"),
    SLOW(["identification.calibrate", "s.csv", "-o", "a_file/c.json"], "'a_file' is a file"),
    SLOW(["identification.calibrate", "s.csv", "-o", "folder.csv"], "'folder.csv' is a folder"),
    SLOW(["identification.calibrate", "s.csv", "--plot", "out/p.png"], "--plot: the folder 'out'"),
    (["identification.calibrate", "s.csv", "--seed", "-1"], "--seed: expected an integer >= 0"),
    SLOW(["identification.calibrate", "s.csv", "--degree", "0"], "--degree: expected an integer"),
    (["identification.filter", "t.csv", "--calibration", "binary.csv"], "binary.csv, row 2"),
    SLOW(["identification.filter", "t.csv", "--calibration", "folder.csv"], "is a folder"),
    (["identification.filter", "t.csv", "--calibration", "c.json", "--qc", "nan"], "'nan'"),
    SLOW(["identification.filter", "t.csv", "--calibration", "c.json", "-o", "out/f.csv"], "'out'"),
    SLOW(["identification.synth", "-o", "out/s.csv"], "'out' of 'out/s.csv' does not exist"),
    (["identification.synth", "--servos", "0"], "--servos: expected an integer >= 1, got '0'"),
    (["identification.synth", "--trace", "new.csv", "--duration", "-5s"], "cannot be negative"),
    SLOW(["identification.synth", "--duration", "10"], "cannot read '10' as a duration"),
    (
        ["identification.synth", "-o", "new.csv", "--trace", "new2.csv", "--duration", "1e9s"],
        "would need about",
    ),
]


@pytest.mark.parametrize("args, needle", CASES)
def test_bad_input_exits_2_with_one_line_and_writes_nothing(files, args, needle):
    before = sorted(p.name for p in files.iterdir())
    done, out = run(files, *args)
    assert done.returncode == 2, done.stdout + done.stderr
    assert "Traceback" not in done.stderr, done.stderr
    errors = [ln for ln in done.stderr.splitlines() if "error: " in ln]  # argparse adds usage
    assert len(errors) == 1 and errors[0] == done.stderr.strip().splitlines()[-1], done.stderr
    assert needle in errors[0], errors[0]
    assert done.stdout == ""
    assert sorted(p.name for p in files.iterdir()) == before and not out.exists()
