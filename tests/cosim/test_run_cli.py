import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cosim import ACCEPTED_FORMS, DurationError, ScenarioError, parse_duration
from cosim.run import build_parser, config_from_args, format_summary, main
from cosim.scenario import load_scenario


@pytest.mark.parametrize(
    "text, seconds",
    [
        ("50ms", 0.05),
        ("0.05s", 0.05),
        ("2min", 120.0),
        ("250us", 250e-6),
        ("1h", 3600.0),
        (" 10 ms ", 0.01),
        ("1e-3s", 1e-3),
        (0.2, 0.2),
    ],
)
def test_durations_accepted(text, seconds):
    assert parse_duration(text) == pytest.approx(seconds, rel=1e-12)


@pytest.mark.parametrize("text", ["50", "5 sec", "ms", "1.2.3s", "", "50mss", "inf s"])
def test_malformed_durations_list_accepted_forms(text):
    with pytest.raises(DurationError) as info:
        parse_duration(text, "--delay")
    assert "--delay" in str(info.value)
    assert "50ms" in str(info.value) and "2min" in str(info.value)


@pytest.mark.parametrize(
    ("text", "needle"),
    [("-5ms", "cannot be negative"), ("1e-400s", "too small"), ("-0.1s", "cannot be negative")],
)
def test_negative_and_underflowing_durations_say_so(text, needle):
    with pytest.raises(DurationError, match=needle) as info:
        parse_duration(text, "--delay")
    assert "--delay" in str(info.value)


def test_cli_rejects_bad_values_with_clear_errors(capsys):
    for argv, needle in [
        (["ybot", "--delay", "5 sec"], ACCEPTED_FORMS),
        (["ybot", "--loss", "1.5"], "outside [0, 1]"),
        (["ybot", "--policy", "guess"], "invalid choice"),
        (["ybot", "--controller", "pid"], "invalid choice"),
    ]:
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2
        assert needle in capsys.readouterr().err


def test_unknown_morphology_is_a_clean_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["no_such_robot", "--duration", "10ms", "--quiet"])
    assert info.value.code == 2
    assert "no_such_robot" in capsys.readouterr().err


def test_options_map_onto_the_config():
    args = build_parser().parse_args(
        [
            "ybot",
            "--delay",
            "50ms",
            "--comm-period",
            "0.25s",
            "--loss",
            "5%",
            "--policy",
            "zero",
            "--cof",
            "0.5",
            "--seed",
            "3",
            "--duration",
            "2min",
            "--no-plot",
        ]
    )
    cfg = config_from_args(args)
    assert cfg.link.delay == pytest.approx(0.05) and cfg.link.period == pytest.approx(0.25)
    assert cfg.link.loss == pytest.approx(0.05) and cfg.link.policy == "zero"
    assert (cfg.cof, cfg.seed, cfg.duration, cfg.outputs.plot) == (0.5, 3, 120.0, False)


def test_run_command_writes_files_that_parse(tmp_path, capsys):
    out = tmp_path / "run"
    main(
        [
            "ybot",
            "--delay",
            "50ms",
            "--duration",
            "2s",
            "--out",
            str(out),
            "--quiet",
            "--loss",
            "0.1",
            "--seed",
            "4",
            "--video",
        ]
    )
    text = capsys.readouterr().out
    assert "speed" in text and "cm/s" in text and "phase-lag error" in text and "lost" in text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["settings"]["link"]["delay"] == pytest.approx(0.05)
    assert summary["settings"]["seed"] == 4
    res = summary["results"]
    assert res["links"]["n_links"] == 8  # 4 couplings of the Y-bot (a triangle + tail), both ways
    assert 0.04 < res["links"]["loss_ratio"] < 0.16
    assert np.isfinite(res["phase_lag"]["mean_abs_error_rad"])
    with open(out / "timeseries.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][0] == "t_s" and "x_m" in rows[0] and "theta_spine_rad" in rows[0]
    assert len(rows) == 1 + 201
    data = np.load(out / "timeseries.npz")
    assert data["plant.q"].shape == (201, 4)
    for name in ("joints.png", "phases.png", "trajectory.png", "top_view.gif"):
        assert (out / name).stat().st_size > 1000
    # same seed, same run, bit for bit
    out2 = tmp_path / "run2"
    main(
        [
            "ybot",
            "--delay",
            "50ms",
            "--duration",
            "2s",
            "--out",
            str(out2),
            "--quiet",
            "--loss",
            "0.1",
            "--seed",
            "4",
            "--no-plot",
        ]
    )
    np.testing.assert_array_equal(np.load(out2 / "timeseries.npz")["plant.q"], data["plant.q"])


def test_module_entry_point_without_out_uses_runs_folder(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "cosim.run",
            "ybot",
            "--delay",
            "50ms",
            "--duration",
            "0.5s",
            "--no-plot",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "speed" in proc.stdout
    runs = list((tmp_path / "runs").iterdir())
    runs = [r for r in runs if r.is_dir()]
    assert len(runs) == 1 and (runs[0] / "summary.json").exists()
    assert (tmp_path / "runs" / ".gitignore").read_text().strip().endswith("*")


def test_scenario_file(tmp_path):
    sc = tmp_path / "exp.toml"
    sc.write_text(
        """
[experiment]
morphology = "ybot"
duration = "1s"
seed = 2
[link]
period = "50ms"
delay = "100ms"
policy = "extrapolate"
outages = [["0.2s", "0.4s"]]
[link.burst]
p_good_bad = 0.1
p_bad_good = 0.5
[gait]
frequency = 1.0
amplitude = [0.3, 0.3, 0.3, 0.3]
phase = [0.0, 1.0, 2.0, 3.0]
[outputs]
folder = "{}"
plot = false
""".format((tmp_path / "out").as_posix())
    )
    cfg = load_scenario(sc)
    assert cfg.link.policy == "extrapolate" and cfg.link.burst.p_bad_good == 0.5
    # durations are seconds from the file on: parsed once where they are read
    assert (cfg.link.period, cfg.link.delay, cfg.link.outages) == (0.05, 0.1, ((0.2, 0.4),))
    assert cfg.gait.frequency == 1.0 and cfg.gait.offset == (0.0,) * 4
    assert main([str(sc), "--quiet"]) == 0
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    per_edge = summary["results"]["links_per_edge"]
    assert all(v["lost_outage"] == 4 for v in per_edge.values())  # sends at 0.2, .25, .3, .35 s
    # durations written as strings in the file are printed in seconds
    assert "links: period 0.05 s, delay 0.1 s, jitter 0 s," in format_summary(summary)


def test_bad_scenario_lists_problems(tmp_path):
    sc = tmp_path / "bad.toml"
    sc.write_text('[experiment]\nduratoin = "1s"\n[lnk]\ndelay = "5ms"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(sc)
    msg = str(info.value)
    assert "duratoin" in msg and "[lnk]" in msg and str(sc) in msg
    sc.write_text('[experiment]\nduration = "1 sec"\n')
    with pytest.raises(ScenarioError, match="accepted forms"):
        load_scenario(sc)


def test_shipped_scenarios_load():
    folder = Path(__file__).resolve().parents[2] / "cosim" / "scenarios"
    files = sorted(folder.glob("*.toml"))
    assert files
    for f in files:
        load_scenario(f)


@pytest.mark.parametrize("controller", ["sinusoidal", "neural"])
def test_other_controllers_drive_the_robot(tmp_path, controller, capsys):
    out = tmp_path / controller
    assert (
        main(
            [
                "ybot",
                "--controller",
                controller,
                "--duration",
                "1s",
                "--out",
                str(out),
                "--quiet",
                "--no-plot",
            ]
        )
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["settings"]["controller"] == controller
    data = np.load(out / "timeseries.npz")
    assert data["controller.u"].shape == (101, 4)
    assert np.ptp(data["plant.q"][:, 2]) > 0.01  # the joints move


def test_params_file_sets_the_gait(tmp_path, capsys):
    gait = tmp_path / "gait.toml"
    gait.write_text("[gait]\nfrequency = 0.8\namplitude = [0.2, 0.3, 0.4, 0.5]\nphase = 1.0\n")
    out = tmp_path / "out"
    argv = ["ybot", "--params", str(gait), "--duration", "0.3s", "--out", str(out), "--quiet"]
    assert main([*argv, "--no-plot"]) == 0
    used = json.loads((out / "summary.json").read_text())["info"]["gait"]
    assert used["frequency"] == 0.8 and used["amplitude"] == [0.2, 0.3, 0.4, 0.5]
    assert used["phase"] == [1.0] * 4 and used["offset"] == [0.0] * 4
    as_json = tmp_path / "gait.json"
    as_json.write_text(json.dumps({"frequency": 0.8, "amplitude": [0.2, 0.3, 0.4, 0.5]}))
    cfg = config_from_args(build_parser().parse_args(["ybot", "--params", str(as_json)]))
    assert cfg.gait.amplitude == (0.2, 0.3, 0.4, 0.5)
    for text, needle in [("frequency = ", "not valid TOML"), ("amplitude = [0.1]\n", "frequency")]:
        gait.write_text(text)
        with pytest.raises(SystemExit) as info:
            main(["ybot", "--params", str(gait), "--quiet"])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert needle in err and "gait.toml" in err
    with pytest.raises(SystemExit):
        main(["ybot", "--params", str(tmp_path / "missing.toml"), "--quiet"])
    assert "file not found" in capsys.readouterr().err
    gait.write_text("frequency = 1.0\namplitude = [0.1, 0.2]\n")  # the Y-bot has 4 modules
    with pytest.raises(SystemExit):
        main(["ybot", "--params", str(gait), "--quiet", "--duration", "0.1s", "--no-plot"])
    assert "gait has 2 modules but the robot has 4" in capsys.readouterr().err


@pytest.mark.parametrize("extra", [[], ["--cof", "0.9"]], ids=["defaults", "cof0.9"])
def test_readme_main_job_completes_and_crawls(tmp_path, extra):
    """The README's first command at its built-in defaults (20 s): no solver failure, a crawl.

    Short runs cannot catch a solver setting that fails late (a Jacobian-reuse default once
    failed this job at 12.55 s while every 3 s validation gait passed; at COF 0.9 Exudyn failed
    at 16.456 s until ``RobotSim.advance`` learnt to solve a failed interval again).
    """
    out = tmp_path / "main"
    args = ["ybot", "--delay", "50ms", *extra, "--out", str(out), "--quiet", "--no-plot"]
    assert main(args) == 0
    res = json.loads((out / "summary.json").read_text())["results"]
    assert res["plant_solver"]["steps"] >= 10_000  # 20 s at the 2 ms maximum step, at least
    assert res["upright_at_end"]
    assert 0.2 < res["distance_m"] < 1.0  # 35.7 cm measured with the 0.2 defaults
    assert res["phase_lag"]["max_abs_error_rad"] < 0.6
