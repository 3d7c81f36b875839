"""The controller examples run in short mode and write PNG + CSV + JSON (each run once)."""

import json
import math

import numpy as np


def _files_written(out, files, summary):
    for f in files:
        assert (out / f).stat().st_size > 0, f
        if f.endswith(".png"):
            assert (out / f).read_bytes()[:4] == b"\x89PNG", f
    # the JSON on disk is exactly the returned summary; no temporary files left behind
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(summary))
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]


def test_waveform_families_example(tmp_path, load_example):
    s = load_example("10_controllers_waveforms.py").run(tmp_path, short=True)
    _files_written(tmp_path, ["waveforms.png", "waveforms.csv", "summary.json"], s)
    curves = s["curves"]
    assert s["n_curves"] == len(curves) >= 10
    # every family is in the plot; the square wave reaches its amplitude, the width panel
    # keeps the range of the plain triangle
    assert {k.split(":")[0] for k in curves} >= {
        "symmetry (fig 4.3)", "dual halves (fig 4.5)", "width (fig 4.7)", "skew (fig 4.8)",
        "squareness (fig 4.10)",
    }  # fmt: skip
    assert curves["squareness (fig 4.10): q = 0.1"]["max_rad"] == 0.5
    assert curves["width (fig 4.7): alpha = 0.5"]["min_rad"] == -0.5


def test_ybot_references_example(tmp_path, load_example):
    s = load_example("11_controllers_ybot_references.py").run(tmp_path, short=True)
    _files_written(tmp_path, ["references.png", "references.csv", "summary.json"], s)
    assert set(s) == {"sinusoidal", "ffc", "tfc", "cpg", "neural", "invsin", "waveform"}
    assert s["sinusoidal"]["n_params"] == 13
    assert s["ffc"]["n_params"] == 17 and s["tfc"]["n_params"] == 25
    assert s["waveform"]["n_params"] == 1 + 4 * 8
    assert all(max(abs(v) for v in x["max_rad"]) <= math.pi / 2 for x in s.values())
    assert s["neural"]["closed_loop"] and s["invsin"]["closed_loop"]
    # the CSV holds one column per controller and module (Y-bot: 4 modules) plus time
    header = (tmp_path / "references.csv").read_text().splitlines()[0].split(",")
    assert len(header) == 1 + 7 * 4


def test_fit_walking_example(tmp_path, load_example):
    s = load_example("12_controllers_fit_walking.py").run(tmp_path, short=True)
    _files_written(tmp_path, ["fit.png", "walking.png", "fits.csv", "summary.json"], s)
    assert s["level_counts_all_features"] == {"full": 131, "symmetric": 66, "reduced": 55}
    # the example fits with skew off: 11 per joint; the reduced vector expands to every joint
    assert s["n_full"] == s["level_counts"]["full"] == 1 + 10 * 11
    assert s["n_reduced"] == s["level_counts"]["reduced"]
    assert max(s["rms_rad"].values()) < 0.05
    assert np.isfinite(list(s["rms_rad"].values())).all()
