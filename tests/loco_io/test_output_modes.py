"""Every file a run writes has the one mode 0644, whatever the umask (issue 12, item 4)."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_cosim_run_outputs_share_mode_0644_under_umask_077(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    stale = out / ".loco-tmp-999999999-summary.json.abc.json"  # left by a killed earlier run
    stale.write_text("{")
    code = (
        "import os, sys; os.umask(0o077); from cosim.run import main; "
        f"sys.exit(main(['minibot', '--duration', '0.2s', '--out', {str(out)!r}, '--quiet']))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code],
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    files = sorted(p for p in out.iterdir() if p.is_file())
    kinds = {p.suffix for p in files}
    assert {".csv", ".npz", ".json", ".png"} <= kinds, files
    assert {p.name: oct(p.stat().st_mode & 0o777) for p in files} == {
        p.name: "0o644" for p in files
    }
    assert not stale.exists()
