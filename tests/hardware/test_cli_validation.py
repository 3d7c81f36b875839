"""Bad input to the hardware commands: exit 2, one line naming the value, nothing written."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

CASES = [
    (["hardware.board", "--duration", "-5ms"], "--duration: a duration cannot be negative"),
    (["hardware.board", "--duration", "60"], "cannot read '60' as a duration"),
    (["hardware.board", "--calibration", "."], ".: is a folder"),
    (["hardware.board", "--socket", "70000"], "--socket: expected a TCP port 0-65535"),
    (["hardware.sweeps", "loop://", "--addresses", "1", "-o", "out/s.csv"], "'out' of"),
    (["hardware.sweeps", "loop://", "--addresses", "1", "--settle", "0.3"], "'0.3'"),
]


@pytest.mark.parametrize("args, needle", CASES)
def test_bad_input_exits_2_with_one_line(tmp_path, args, needle):
    done = subprocess.run(
        [sys.executable, "-m", *args],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 2, done.stdout + done.stderr
    assert "Traceback" not in done.stderr and done.stdout == ""
    errors = [ln for ln in done.stderr.splitlines() if "error: " in ln]
    assert len(errors) == 1 and needle in errors[0], done.stderr
    assert list(tmp_path.iterdir()) == []
