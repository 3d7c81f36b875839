import importlib.util
import json
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize(
    ("name", "files"),
    [
        ("10_controllers_waveforms", ["waveforms.png", "waveforms.csv", "summary.json"]),
        ("11_controllers_ybot_references", ["references.png", "references.csv", "summary.json"]),
        ("12_controllers_fit_walking", ["fit.png", "walking.png", "fits.csv", "summary.json"]),
    ],
)
def test_example_runs_short(tmp_path, name, files):
    summary = _load(name).run(tmp_path, short=True)
    for f in files:
        assert (tmp_path / f).stat().st_size > 0
    assert json.loads((tmp_path / "summary.json").read_text()) == json.loads(json.dumps(summary))


def test_ybot_reference_counts(tmp_path):
    s = _load("11_controllers_ybot_references").run(tmp_path, short=True)
    assert s["sinusoidal"]["n_params"] == 13
    assert s["ffc"]["n_params"] == 17 and s["tfc"]["n_params"] == 25
    assert all(max(abs(v) for v in x["max_rad"]) <= 1.5708 for x in s.values())


def test_fit_example_counts(tmp_path):
    s = _load("12_controllers_fit_walking").run(tmp_path, short=True)
    assert s["level_counts_all_features"] == {"full": 131, "symmetric": 66, "reduced": 55}
    assert max(s["rms_rad"].values()) < 0.05
