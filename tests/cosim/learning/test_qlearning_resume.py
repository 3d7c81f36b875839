import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
ARGS = ["minibot", "--seed", "3", "--period", "8", "--episode", "1", "--eval-every", "3",
        "--eval-duration", "1"]


def _learn(out: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen(
        [sys.executable, "-m", "cosim.learning.qlearning", "learn", *ARGS, "--out", str(out)],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )


def _episode(ckpt: Path) -> int:
    try:
        with np.load(ckpt) as z:
            return json.loads(bytes(z["meta"]).decode())["episode"]
    except (OSError, ValueError, KeyError):
        return -1


def test_sigkilled_run_resumes_exactly(tmp_path):
    ref = _learn(tmp_path / "ref")
    killed = _learn(tmp_path / "killed")
    ckpt = tmp_path / "killed" / "checkpoint.npz"
    deadline = time.monotonic() + 300
    while _episode(ckpt) < 3:
        assert killed.poll() is None, killed.communicate()[0]
        assert time.monotonic() < deadline
        time.sleep(0.02)
    killed.send_signal(signal.SIGKILL)
    killed.wait()
    at_kill = _episode(ckpt)
    assert killed.returncode == -signal.SIGKILL
    assert 3 <= at_kill < 8  # killed mid-run
    resumed = _learn(tmp_path / "killed")
    out, _ = resumed.communicate(timeout=600)
    assert resumed.returncode == 0, out
    assert f"episode {at_kill} " in out and "episode 0 " not in out  # it continued
    out_ref, _ = ref.communicate(timeout=600)
    assert ref.returncode == 0, out_ref
    with np.load(tmp_path / "ref" / "checkpoint.npz") as a, np.load(ckpt) as b:
        for k in ("table", "visits", "episodes", "evals"):
            assert np.array_equal(a[k], b[k]), k
        ma, mb = json.loads(bytes(a["meta"]).decode()), json.loads(bytes(b["meta"]).decode())
    assert ma == mb and ma["episode"] >= 8
    ea = (tmp_path / "ref" / "qlearning_episodes.csv").read_text()
    assert ea == (tmp_path / "killed" / "qlearning_episodes.csv").read_text()
