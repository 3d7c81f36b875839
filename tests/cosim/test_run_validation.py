"""Bad input to ``python -m cosim.run``: exit 2, one line naming the value, no output left."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(args, cwd):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "cosim.run", *args], capture_output=True, text=True, env=env,
        cwd=cwd, timeout=300,
    )


def _files(tmp_path):
    (tmp_path / "a_file").write_text("x")
    (tmp_path / "nan_gait.toml").write_text(
        "[gait]\nfrequency = nan\namplitude = [0.1, 0.1, 0.2, 0.3]\n"
    )
    (tmp_path / "neg_gain.toml").write_text(
        "[gait]\nfrequency = 1.0\namplitude = [0.1, 0.1, 0.2, 0.3]\na_r = -20\n"
    )
    (tmp_path / "text_gait.toml").write_text(
        '[gait]\nfrequency = 1.0\namplitude = [0.1, "x", 0.2, 0.3]\n'
    )
    (tmp_path / "latin1.toml").write_bytes("[gait]\n# caf\xe9\n".encode("latin-1"))
    (tmp_path / "binary.toml").write_bytes(bytes(range(256)))
    (tmp_path / "a_folder.toml").mkdir()


CASES = [
    # class: output folder that cannot be created
    (["--out", "a_file"], "'a_file' is an existing file"),
    (["--out", "a_file/inside"], "'a_file' is a file, not a folder"),
    # class: gait parameters out of range
    (["--params", "nan_gait.toml"], "frequency must be a finite number, got nan"),
    (["--params", "neg_gain.toml"], "a_r must be > 0"),
    (["--params", "text_gait.toml"], "amplitude[1] must be a number, got 'x'"),
    # class: input files that are not UTF-8 text, or not files
    (["--params", "latin1.toml"], "not UTF-8 (byte"),
    (["--params", "binary.toml"], "not UTF-8 (byte"),
    (["--params", "a_folder.toml"], "is a folder"),
    # class: numeric options that make no sense
    (["--seed", "-1"], "seed must be an integer >= 0, got -1"),
    (["--cof", "nan"], "cof must be a finite number >= 0"),
    (["--duration", "1e9s"], "TiB of memory"),
    # class: durations
    (["--delay", "-5ms"], "cannot be negative, got '-5ms'"),
    (["--delay", "1e-400s"], "too small to represent"),
    (["--delay", "2s", "--duration", "1s"], "not shorter than the run"),
    (["--plant-step", "0ms"], "plant_step must be a finite duration > 0"),
]


@pytest.mark.parametrize(("args", "needle"), CASES, ids=[" ".join(c[0]) for c in CASES])
def test_bad_input_is_refused_before_any_work(args, needle, tmp_path):
    _files(tmp_path)
    before = set(os.listdir(tmp_path))
    r = _run(["ybot", "--duration", "1s", *args] if "--duration" not in args else ["ybot", *args],
             tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert needle in lines[0]
    assert "Traceback" not in r.stderr
    assert set(os.listdir(tmp_path)) == before  # no output folder, no runs/
    assert r.stdout == ""


def test_exudyn_banner_stays_off_stdout(tmp_path):
    r = _run(["ybot", "--duration", "0.1s", "--quiet", "--no-plot", "--out", "o"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "exudyn" not in r.stdout.lower()
    assert r.stdout.startswith("robot ybot")
