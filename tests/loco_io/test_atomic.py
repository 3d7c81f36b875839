import json
import os
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from loco_io import (
    FILE_MODE,
    TEMP_PREFIX,
    atomic_path,
    clean_stale_temporaries,
    move_into_place,
    open_atomic,
    save_figure,
    write_bytes,
    write_json,
    write_npz,
    write_text,
)


@pytest.fixture
def umask_077():
    old = os.umask(0o077)
    yield
    os.umask(old)


def _mode(path: Path) -> int:
    return path.stat().st_mode & 0o777


def _figure():
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [0, 1])
    return fig


WRITERS = {
    "text": lambda p: write_text(p, "a,b\n1,2\n"),
    "bytes": lambda p: write_bytes(p, b"\x00\x01"),
    "json": lambda p: write_json(p, {"x": np.float64(1.5), "v": np.arange(3), "p": Path("a")}),
    "npz": lambda p: write_npz(p, {"a": np.arange(4)}),
    "figure": lambda p: save_figure(_figure(), p, dpi=50),
}


@pytest.mark.parametrize("kind", sorted(WRITERS))
def test_every_writer_gives_mode_0644_under_umask_077(tmp_path, umask_077, kind):
    path = tmp_path / f"out.{ 'png' if kind == 'figure' else kind}"
    assert WRITERS[kind](path) == path
    assert _mode(path) == FILE_MODE == 0o644
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_contents_round_trip(tmp_path):
    write_text(tmp_path / "t.csv", "a\r\nb\n")
    assert (tmp_path / "t.csv").read_bytes() == b"a\r\nb\n"  # newlines as given
    write_json(tmp_path / "j.json", {"x": np.float32(0.5), "v": np.eye(2), "n": np.int64(3)})
    assert json.loads((tmp_path / "j.json").read_text()) == {
        "x": 0.5,
        "v": [[1.0, 0.0], [0.0, 1.0]],
        "n": 3,
    }
    write_npz(tmp_path / "a.npz", {"a": np.arange(5.0)}, compressed=False)
    with np.load(tmp_path / "a.npz") as z:
        np.testing.assert_array_equal(z["a"], np.arange(5.0))
    save_figure(_figure(), tmp_path / "f.png")
    assert (tmp_path / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    save_figure(_figure(), tmp_path / "f.svg")
    assert b"<svg" in (tmp_path / "f.svg").read_bytes()[:500]


class Boom(RuntimeError):
    pass


def _failing_writers(path: Path):
    def stream():
        with open_atomic(path) as fh:
            fh.write("half a file")
            raise Boom

    def json_nan():
        write_json(path, {"x": float("nan")}, allow_nan=False)

    def figure():
        class Bad:
            def savefig(self, name, **kw):
                Path(name).write_text("partial")
                raise Boom

        save_figure(Bad(), path)

    def named():
        with atomic_path(path) as tmp:
            tmp.write_text("partial")
            raise Boom

    return {"stream": stream, "json_nan": json_nan, "figure": figure, "named": named}


@pytest.mark.parametrize("kind", ["stream", "json_nan", "figure", "named"])
def test_failure_mid_write_keeps_old_file_and_leaves_no_temporary(tmp_path, kind):
    path = tmp_path / "keep.png"
    path.write_text("old content")
    with pytest.raises((Boom, ValueError)):
        _failing_writers(path)[kind]()
    assert path.read_text() == "old content"
    assert [p.name for p in tmp_path.iterdir()] == ["keep.png"]


def test_missing_folder_is_an_error_and_writes_nothing(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_text(tmp_path / "nope" / "x.txt", "x")
    assert list(tmp_path.iterdir()) == []


def test_move_into_place_sets_the_mode(tmp_path, umask_077):
    tmp = tmp_path / "built.so"
    tmp.write_bytes(b"lib")
    os.chmod(tmp, 0o600)
    assert move_into_place(tmp, tmp_path / "lib.so") == tmp_path / "lib.so"
    assert _mode(tmp_path / "lib.so") == 0o644 and not tmp.exists()


def test_temporary_names_are_recognisable(tmp_path):
    with atomic_path(tmp_path / "clip.gif") as tmp:
        assert tmp.parent == tmp_path
        assert tmp.name.startswith(f"{TEMP_PREFIX}{os.getpid()}-clip.gif.")
        assert tmp.suffix == ".gif"  # writers that infer the format from the name see it
        tmp.write_bytes(b"GIF89a")
    assert (tmp_path / "clip.gif").read_bytes() == b"GIF89a"


KILLED_WRITER = """
import os, sys
from loco_io import open_atomic
with open_atomic(sys.argv[1]) as fh:
    fh.write("half")
    fh.flush()
    os._exit(9)  # killed mid-write: no cleanup runs
"""


def test_clean_stale_temporaries_removes_leftovers_of_a_killed_run(tmp_path):
    target = tmp_path / "summary.json"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    proc = subprocess.run([sys.executable, "-c", KILLED_WRITER, str(target)], env=env)
    assert proc.returncode == 9
    left = [p for p in tmp_path.iterdir() if p.name.startswith(TEMP_PREFIX)]
    assert len(left) == 1 and not target.exists()
    # a live writer's temporary (this process), an unrelated hidden file and a folder stay
    with atomic_path(tmp_path / "live.txt") as live:
        (tmp_path / ".keep").write_text("x")
        (tmp_path / f"{TEMP_PREFIX}dir").mkdir()
        assert clean_stale_temporaries(tmp_path) == left
        assert live.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [".keep", f"{TEMP_PREFIX}dir", "live.txt"]
    )
    assert clean_stale_temporaries(tmp_path / "missing") == []
