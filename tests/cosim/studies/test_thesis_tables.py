"""The thesis-table study (cosim.studies.thesis): table builders, the N/A and U/P rules, the
short modes of examples 80-83 (real compiled controllers, Exudyn robots, a Dask cluster)."""

import csv
import json
import math

import numpy as np
import pytest

from cosim.learning.evaluation import EvaluationRecord
from cosim.studies import thesis
from cosim.studies.thesis import (
    CONFIGURATIONS,
    THESIS,
    CellVerdict,
    StudySettings,
    cell_verdict,
    cross_table,
    parameter_table,
    sine_phase_differences,
    speed_summary,
)

SETTINGS = StudySettings()  # full mode: 10 trials, N/A and U/P at 4 of 10


def _phase(sd, amplitude=0.4):
    # the gait task's "phase" metric (GaitSpec.phase_metrics, phases.phase_statistics)
    return {
        "pairs": {
            "m1-m2": {"mean_rad": 1.0, "sd_rad": sd},
            "m1-m3": {"mean_rad": 2.0, "sd_rad": 0.05},
            "m2-m3": {"mean_rad": 1.0, "sd_rad": 0.05},
        },
        "amplitude_rad": {"m1": 0.4, "m2": amplitude, "m3": 0.4},
        "frequency_hz": 1.2,
        "window_s": [10.0, 100.0],
    }


def _record(trial, distance, *, fell=False, tipped_at=None, sd=0.1, failure=None, phase=...):
    metrics = {
        "distance_m": distance,
        "displacement_m": [distance, 0.0, 0.0],
        "tipped": tipped_at is not None or fell,
        "tipped_at_s": tipped_at,
        "phase": _phase(sd) if phase is ... else phase,
    }
    if fell:
        failure = "fell: the robot ended flipped"
    fitness = 0.0 if failure else distance
    return EvaluationRecord(0, 0, trial, trial, fitness, metrics, failure, 0.1)


def _cell(n_tipped=0, n_fell=0, n_unstable=0, n=10, distance=0.3):
    recs = []
    for t in range(n):
        recs.append(
            _record(
                t,
                distance + 0.01 * t,
                fell=t < n_fell,
                tipped_at=12.5 if n_fell <= t < n_fell + n_tipped else None,
                sd=0.9 if t >= n - n_unstable else 0.1,
            )
        )
    return recs


def test_min_count_is_four_of_ten_and_scales():
    assert SETTINGS.min_count == 4
    assert StudySettings.short("neural").min_count == 1  # 2 trials: 1 is 40 % or more
    assert StudySettings(trials=5).min_count == 2


def test_na_rule_tipped_in_four_or_more_of_ten():
    assert cell_verdict(_cell(n_tipped=3), 100.0, SETTINGS).status == "ok"
    v = cell_verdict(_cell(n_tipped=4), 100.0, SETTINGS)
    assert v.status == "N/A" and v.tipped == 4
    # ending flipped (a "fell" failure) counts as tipping over, and adds to the count
    assert cell_verdict(_cell(n_tipped=2, n_fell=2), 100.0, SETTINGS).status == "N/A"
    assert cell_verdict(_cell(n_fell=3), 100.0, SETTINGS).status == "ok"


def test_unstable_phase_rule_and_precedence():
    assert cell_verdict(_cell(n_unstable=3), 100.0, SETTINGS).status == "ok"
    v = cell_verdict(_cell(n_unstable=4), 100.0, SETTINGS)
    assert v.status == "U/P" and v.unstable == 4 and v.tipped == 0
    # SD exactly at the threshold is still stable; above it is not
    at = [_record(t, 0.3, sd=SETTINGS.phase_sd_max) for t in range(10)]
    assert cell_verdict(at, 100.0, SETTINGS).unstable == 0
    # tipping over is checked first
    both = _cell(n_tipped=4, n_unstable=6)
    assert cell_verdict(both, 100.0, SETTINGS).status == "N/A"


def test_still_modules_and_missing_phases():
    # a module that hardly moves (amplitude under min_amplitude) has no phase worth judging
    still = [_record(t, 0.3, phase=_phase(1.5, amplitude=0.01)) for t in range(10)]
    assert cell_verdict(still, 100.0, SETTINGS).status == "ok"
    assert not thesis.phase_table(still[0].metrics, SETTINGS.min_amplitude)["pairs"]["m1-m2"][
        "moving"
    ]
    assert thesis.phase_pairs(still[0].metrics, SETTINGS.min_amplitude) == {"m1-m3": (2.0, 0.05)}
    # no measurable steady oscillation (phase None) counts as unstable
    none = [_record(t, 0.3, phase=None if t < 4 else ...) for t in range(10)]
    assert cell_verdict(none, 100.0, SETTINGS).status == "U/P"
    # a record without any phase metric (phases not asked for) is not judged
    bare = [_record(t, 0.3) for t in range(10)]
    for r in bare:
        del r.metrics["phase"]
    assert cell_verdict(bare, 100.0, SETTINGS).unstable == 0


def test_speed_is_mean_and_sample_sd_with_failures_as_zero():
    recs = _cell(n_fell=1)
    v = cell_verdict(recs, 100.0, SETTINGS)
    speeds = [0.0] + [100 * (0.3 + 0.01 * t) / 100.0 for t in range(1, 10)]
    assert v.mean_cm_s == pytest.approx(np.mean(speeds), abs=1e-12)
    assert v.sd_cm_s == pytest.approx(np.std(speeds, ddof=1), abs=1e-12)
    s = speed_summary(recs, 100.0)
    assert s["failures"] == ["fell"] and s["direction_deg"] == pytest.approx(0.0)


def _thesis_verdicts():
    out = {}
    for robot, row in THESIS["3.26"].items():
        for ctrl, t in row.items():
            if isinstance(t, str):
                out[(robot, ctrl)] = CellVerdict(t, 9.9, 0.0, 4 if t == "N/A" else 0, 0)
            else:
                out[(robot, ctrl)] = CellVerdict("ok", t[0], t[1], 0, 0)
    return out


def test_cross_table_reproduces_the_thesis_headline_and_averages():
    table = cross_table(_thesis_verdicts(), CONFIGURATIONS)
    assert table["stable_off_diagonal"] == list(THESIS["3.26_stable_off_diagonal"]) == [15, 20]
    for key in ("robot_average", "controller_average"):
        for c, want in THESIS[f"3.26_{key}"].items():
            digits = len(str(want).split(".")[1])  # as printed (2.1 or 2.26)
            assert round(table[f"{key}_cm_s"][c], digits) == want, (key, c)
    assert table["rows_won_by_own_controller"] == [5, 5]  # the thesis's grey diagonal
    assert set(table["cells"]) == set(CONFIGURATIONS)
    assert all(len(row) == 5 for row in table["cells"].values())


def test_parameter_table_of_a_sine_vector():
    names = ["f", "A[head]", "O[head]", "phi[head]", "A[tail]", "O[tail]", "phi[tail]"]
    t = parameter_table(names, [0.8, 1.0, 0.1, 0.0, 0.5, -0.2, 3.0])
    assert t["parameters"] == ["f", "A", "O", "phi"]
    assert t["modules"] == ["head", "tail", "all"]
    assert t["values"][0] == [None, None, 0.8]
    assert t["values"][1] == [1.0, 0.5, None]
    assert t["values"][3] == [0.0, 3.0, None]
    homogeneous = parameter_table(["A", "O", "f", "delta"], [1, 2, 3, 4])
    assert homogeneous["modules"] == ["all"] and len(homogeneous["values"]) == 4


def test_sine_phase_differences_wrap_into_minus_pi_pi():
    names = ["f", "phi[a]", "phi[b]", "phi[c]"]
    d = sine_phase_differences(names, [1.0, 0.1, 6.2, 0.1 + math.pi])
    assert d["a-b"] == pytest.approx(6.1 - 2 * math.pi, abs=1e-12)
    assert d["a-c"] == pytest.approx(math.pi, abs=1e-12)
    assert -math.pi < d["b-c"] <= math.pi
    assert len(d) == 3


def test_thesis_reference_values_are_the_texts():
    assert THESIS["3.11"]["ybot"] == (6.23, 0.28) and THESIS["3.11"]["lizard_2"] == (5.28, 0.06)
    assert [THESIS["3.28"][c][0] for c in CONFIGURATIONS] == [2.72, 1.26, 2.63, 3.75, 2.32]
    assert thesis.STUDIES["fourier"][3].seeded and thesis.STUDIES["fourier"][4].seeded
    assert [e.table for e in thesis.STUDIES["fourier"]] == ["3.14", "3.15", "3.16", "3.17", "3.18"]


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_sine_short_mode_on_a_dask_cluster_and_resume(tmp_path, load_example):
    ex = load_example("80_thesis_sine_tables.py")
    argv = ["--short", "--out", str(tmp_path), "--configs", "ybot,lizard"]
    assert ex.main([*argv, "--engine", "dask", "--workers", "2"]) == 0
    rows = _rows(tmp_path / "table_3_11.csv")
    assert [r["entry"] for r in rows] == ["ybot", "lizard", "lizard_2"]
    assert [r["thesis_mean_cm_s"] for r in rows] == ["6.23", "4.57", "5.28"]
    assert all(float(r["mean_cm_s"]) >= 0 for r in rows)
    summary = json.loads((tmp_path / "sine_tables.json").read_text())
    assert summary["engine"].startswith("dask") or "LocalCluster" in summary["engine"]
    best = summary["best"]
    assert best["ybot"]["evaluations"] == 4 and len(best["ybot"]["params"]) == 13
    assert len(best["lizard"]["params"]) == 19
    assert best["lizard"]["seed"] != best["lizard_2"]["seed"]  # two independent epochs
    assert best["lizard"]["params"] != best["lizard_2"]["params"]
    assert set(summary["ordering"]["ours_fastest_first"]) == {"ybot", "lizard", "lizard_2"}
    params = _rows(tmp_path / "sine_parameters.csv")
    assert sum(1 for r in params if r["entry"] == "ybot") == 13
    assert len(summary["phase_differences_rad"]["lizard"]) == 15  # Table 3.8: 6 modules
    assert set(summary["lizard_gaits"]) == {"lizard", "lizard_2"}
    assert set(summary["lizard_gaits"].values()) <= {"forward", "backward", "lateral"}
    assert (tmp_path / "table_3_11.png").stat().st_size > 5000
    cache = tmp_path / "trials" / "sine_ybot_on_ybot.json"
    recs = json.loads(cache.read_text())["records"]
    assert [r["trial"] for r in recs] == [0, 1]
    assert recs[0]["metrics"]["start_angles_rad"] != recs[1]["metrics"]["start_angles_rad"]
    # resume on another engine: evolutions and trials are read back, the tables are the same
    before, stamp = (tmp_path / "table_3_11.csv").read_text(), cache.stat().st_mtime_ns
    assert ex.main([*argv, "--engine", "serial"]) == 0
    assert (tmp_path / "table_3_11.csv").read_text() == before
    assert cache.stat().st_mtime_ns == stamp


def test_fourier_short_mode(tmp_path, load_example):
    ex = load_example("81_thesis_fourier_tables.py")
    # the Minibot's two entries run in test_all_studies_in_one_command
    argv = ["--short", "--out", str(tmp_path), "--engine", "serial", "--configs", "ybot,lizard"]
    assert ex.main(argv) == 0
    s = json.loads((tmp_path / "fourier_tables.json").read_text())
    assert list(s["speeds"]) == ["ffc_ybot", "tfc_ybot", "tfc_lizard"]
    assert [s["speeds"][k]["thesis_table"] for k in s["speeds"]] == ["3.16", "3.17", "3.18"]
    sizes = {k: len(v["params"]) for k, v in s["best"].items()}
    assert (tmp_path / "fourier_trajectories.png").stat().st_size > 20000  # Figs. 3.11-3.14
    # SPEC 2.3: ffc Y-bot 17, tfc Y-bot 25, tfc Lizard 37
    assert sizes == {"ffc_ybot": 17, "tfc_ybot": 25, "tfc_lizard": 37}
    assert s["speeds"]["tfc_ybot"]["seeded"] and not s["speeds"]["ffc_ybot"]["seeded"]
    # the seeded first generation holds only candidates above the threshold (0.01 cm/s here)
    seeded = json.loads((tmp_path / "best" / "fourier_tfc_ybot.json").read_text())
    assert seeded["seed_threshold_m"] == pytest.approx(1e-4)
    ckpt = json.loads((tmp_path / "checkpoints" / "fourier_tfc_ybot.json").read_text())
    assert ckpt["generation"] == 1 and min(ckpt["fitness"]) > 1e-4  # generation 0's, kept
    for f in ("fourier_parameters.csv", "fourier_speeds.csv", "fourier_speeds.png"):
        assert (tmp_path / f).stat().st_size > 100


def test_neural_short_mode_cross_evaluation(tmp_path, load_example):
    ex = load_example("82_thesis_neural_tables.py")
    assert ex.main(["--short", "--out", str(tmp_path), "--engine", "serial"]) == 0
    s = json.loads((tmp_path / "neural_tables.json").read_text())
    t = s["table_3_26"]
    assert set(t["cells"]) == set(CONFIGURATIONS)
    assert all(set(row) == set(CONFIGURATIONS) for row in t["cells"].values())
    assert t["stable_off_diagonal"][1] == 20 and 0 <= t["stable_off_diagonal"][0] <= 20
    assert s["thesis_3_26"]["stable_off_diagonal"] == [15, 20]
    rows = _rows(tmp_path / "table_3_26.csv")
    assert len(rows) == 25 and {r["status"] for r in rows} <= {"ok", "N/A", "U/P"}
    assert {r["thesis_mean_cm_s"] for r in rows} >= {"N/A", "U/P", "5.92"}
    assert set(s["phase_tables"]) == set(CONFIGURATIONS)
    assert s["phase_tables"]["tripod"]["thesis_table"] == "3.23"
    # the trials carry the gait task's table metrics: perturbed starts, tipping, phases
    trials = json.loads((tmp_path / "trials" / "neural_tripod_on_ybot.json").read_text())
    recs = trials["records"]
    assert [r["index"] for r in recs] == [1, 1] and [r["trial"] for r in recs] == [0, 1]
    for r in recs:
        assert "tipped_at_s" in r["metrics"] and "phase" in r["metrics"]
    a, b = (r["metrics"]["start_angles_rad"] for r in recs)
    assert a != b and max(map(abs, a + b)) <= 0.05


def test_invsin_short_mode_on_two_configurations(tmp_path, load_example):
    ex = load_example("83_thesis_invsin_tables.py")
    argv = ["--short", "--out", str(tmp_path), "--engine", "serial", "--configs", "quadropod,ybot"]
    assert ex.main(argv) == 0
    rows = _rows(tmp_path / "table_3_28.csv")
    assert [(r["entry"], r["thesis_mean_cm_s"]) for r in rows] == [
        ("quadropod", "2.63"),
        ("ybot", "3.75"),
    ]
    s = json.loads((tmp_path / "invsin_tables.json").read_text())
    assert all(len(b["params"]) == 4 for b in s["best"].values())
    assert {"pairs", "note", "trial"} <= set(s["table_3_27"])
    assert s["best"]["quadropod"]["names"] == ["A", "O", "f", "delta"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--configs", "hexapod"], "hexapod"),
        (["--workers", "0"], "--workers"),
        (["--generations", "0"], "--generations"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as exc:
        thesis.main("sine", ["--short", "--out", str(out), *argv])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not out.exists()


def test_a_study_without_entries_on_the_configs_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["--short", "--out", str(out), "--engine", "serial", "--configs", "tripod"]
    with pytest.raises(SystemExit) as exc:
        thesis.main("fourier", argv)
    assert exc.value.code == 2 and "no entry on tripod" in capsys.readouterr().err
    assert not out.exists()


def _check_markdown(folder, study):
    """``<study>_tables.md`` is the JSON summary's page: well-formed tables, our numbers."""
    page = (folder / f"{study}_tables.md").read_text()
    summary = json.loads((folder / f"{study}_tables.json").read_text())
    assert page == thesis.markdown_report(summary)
    lines = page.splitlines()
    for i, line in enumerate(lines):  # every table row has its header's column count
        if line.startswith("|---"):
            width = lines[i - 1].count("|")
            j = i + 1
            while j < len(lines) and lines[j].startswith("|"):
                assert lines[j].count("|") == width, (study, lines[j])
                j += 1
    speeds = {
        "sine": summary.get("table_3_11"),
        "fourier": summary.get("speeds"),
        "invsin": summary.get("table_3_28"),
    }.get(study)
    for key, row in (speeds or {}).items():
        assert f"| {key} |" in page
        assert f"{row['mean_cm_s']:.2f} ± {row['sd_cm_s']:.2f}" in page
    if study == "neural":
        so = summary["table_3_26"]["stable_off_diagonal"]
        assert f"ours {so[0]} of {so[1]}, the thesis's 15 of 20" in page
        assert "N/A" in page and "/ 3.12 ± 0.04" in page  # the thesis's Minibot cell


def test_all_studies_in_one_command(tmp_path):
    argv = ["--short", "--out", str(tmp_path), "--engine", "serial", "--configs", "minibot"]
    assert thesis.main("all", argv) == 0
    for study, table in (
        ("sine", "table_3_11.csv"),
        ("fourier", "fourier_speeds.csv"),
        ("neural", "table_3_26.csv"),
        ("invsin", "table_3_28.csv"),
    ):
        assert (tmp_path / study / table).stat().st_size > 50, study
        _check_markdown(tmp_path / study, study)
        assert (tmp_path / study / f"{study}_evolution.png").stat().st_size > 5000, study
    s = json.loads((tmp_path / "fourier" / "fourier_tables.json").read_text())
    assert list(s["speeds"]) == ["ffc_minibot", "tfc_minibot"]  # the Minibot's entries only
    assert {k: len(v["params"]) for k, v in s["best"].items()} == {
        "ffc_minibot": 9,
        "tfc_minibot": 13,
    }


def test_python_m_entry_answers_help():
    import subprocess
    import sys

    done = subprocess.run(
        [
            sys.executable,
            "-W",
            "error::RuntimeWarning",
            "-m",
            "cosim.studies.thesis",
            "all",
            "--help",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0 and "--configs" in done.stdout and "--scheduler" in done.stdout


def test_lizard_gait_classified_against_the_spine_axis():
    assert thesis.lizard_gait(30.0, axis_deg=0.0) == "forward"
    assert thesis.lizard_gait(-60.0, axis_deg=0.0) == "lateral"
    assert thesis.lizard_gait(170.0, axis_deg=-170.0) == "forward"  # wraps around 180
    assert thesis.lizard_gait(10.0, axis_deg=-170.0) == "backward"
    assert thesis.lizard_gait(None) is None
    # the built Lizard's spine runs from the rear hub to the front hub, in the ground plane
    axis = thesis.lizard_axis_deg()
    assert thesis.lizard_gait(axis + 90.0) == "lateral" and -180.0 <= axis <= 180.0


def test_reference_trajectories_of_the_sine_controller_are_eq_3_1():
    # f, then A, O, phi per module (Minibot: head, tail); theta = A sin(2 pi f t + phi) + O
    p = [0.8, 0.5, 0.1, 0.3, 0.4, -0.2, 1.0]
    t, u, modules = thesis.reference_trajectories("sinusoidal", "minibot", p, 2.0)
    assert modules == ("head", "tail") and u.shape == (200, 2) and t[1] == pytest.approx(0.01)
    w = 2 * np.pi * 0.8
    ref = np.column_stack([0.5 * np.sin(w * t + 0.3) + 0.1, 0.4 * np.sin(w * t + 1.0) - 0.2])
    np.testing.assert_allclose(u, ref, atol=1e-12)


def test_ordering_compares_fastest_first():
    o = thesis.ordering({"a": 3.0, "b": 5.0, "c": 1.0}, {"a": 3.41, "b": 3.10, "c": None})
    assert o == {
        "ours_fastest_first": ["b", "a"],
        "thesis_fastest_first": ["a", "b"],
        "same": False,
    }
