import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from oscillators.demo import main

ROOT = Path(__file__).resolve().parents[2]


def _lags(out: str) -> list[float]:
    return [float(line.split(":")[1].split("rad")[0]) for line in out.splitlines()
            if line.strip().startswith("phi_")]


def test_demo_runs_and_reports_lags(tmp_path, capsys):
    png = tmp_path / "ring.png"
    assert main(["--graph", "ring", "-n", "4", "--seconds", "8", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "period 4.0000 s" in out and "desired +1.5708" in out
    np.testing.assert_allclose(_lags(out), [np.pi / 2] * 4, atol=1e-3)
    assert png.stat().st_size > 10_000


def test_readme_demo_reaches_the_wanted_pattern(capsys):
    # the README's command: ring of 6, default seed and start
    assert main(["--graph", "ring", "-n", "6"]) == 0
    out = capsys.readouterr().out
    np.testing.assert_allclose(_lags(out), [2 * np.pi / 6] * 6, atol=1e-3)
    assert "pattern: locked to the wanted phase pattern" in out


def test_random_start_on_a_ring_of_six_warns_of_another_pattern(capsys):
    # seed 0 from uniformly random phases locks to the in-phase state (winding -1)
    assert main(["--graph", "ring", "-n", "6", "--start", "random"]) == 0
    out = capsys.readouterr().out
    np.testing.assert_allclose(_lags(out), [0.0] * 6, atol=1e-3)
    assert "WARNING: locked to another phase pattern" in out and "[-1]" in out


@pytest.mark.parametrize(
    ("args", "names"),
    [
        (["--gain", "-1"], "a_r must be finite and > 0"),
        (["-n", "0"], "-n 0"),
        (["--graph", "ring", "-n", "2"], "-n 2"),
        (["--seed", "-1"], "--seed -1"),
        (["--seconds", "1e9"], "--seconds 1e+09"),
        (["--seconds", "nan"], "--seconds nan"),
        (["--dt", "0"], "--dt 0"),
    ],
)
def test_demo_bad_input_is_a_one_line_error_from_the_real_cli(args, names, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    png = tmp_path / "x.png"
    r = subprocess.run(
        [sys.executable, "-m", "oscillators", *args, "--plot", str(png)],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120,
    )
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and names in lines[0] and "Traceback" not in r.stderr
    assert not png.exists()
