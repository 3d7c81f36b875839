"""``python -m cosim.learning.evaluation evolve`` with the CPG spaces and controller options."""

from __future__ import annotations

import json

import pytest

from cosim.learning.evaluation.__main__ import main


def test_evolve_the_paper_tripod_space(tmp_path, capsys):
    out = tmp_path / "s.json"
    args = ["evolve", "--controller", "cpg", "--space", "paper_tripod"]
    args += ["--morphology", "yamor_tripod", "--population", "3", "--elites", "1"]
    args += ["--generations", "1", "--duration", "0.2s", "--start-spread", "0.1"]
    assert main([*args, "--out", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert list(summary["best_params"]) == [
        "R_i",
        "R_o",
        "X_o",
        "varphi_io",
        "varphi_13",
        "varphi_35",
    ]
    full = summary["best_full_params"]
    assert len(full) == 2 + 2 * 6 + 3 * 6
    assert full["varphi[m1-m2]"] == full["varphi[m3-m4]"] == summary["best_params"]["varphi_io"]
    assert summary["spec"]["space"] == "paper_tripod" and summary["spec"]["start_spread"] == 0.1
    assert summary["evaluations"] == 3
    assert "3 evaluations" in capsys.readouterr().out


def test_homogeneous_flag_reaches_the_controller(tmp_path):
    out = tmp_path / "s.json"
    args = ["evolve", "--controller", "sinusoidal", "--morphology", "minibot", "--homogeneous"]
    args += ["--population", "2", "--elites", "0", "--generations", "1", "--duration", "0.1s"]
    assert main([*args, "--out", str(out)]) == 0
    assert list(json.loads(out.read_text())["best_params"]) == ["f", "A", "O", "phi"]


@pytest.mark.parametrize(
    ("bad", "message"),
    [
        (["--controller", "cpg", "--space", "paper_tripod"], "loop of 3 inner modules"),
        (["--space", "paper_snake", "--morphology", "yamor_snake"], "for the CPG controller"),
        (["--controller", "cpg", "--space", "nope"], "GaitSpec.space must be one of"),
        (["--controller", "qlearning"], "invalid choice"),
        (
            ["--controller", "cpg", "--space", "paper_quadruped", "--morphology", "nosuch"],
            "unknown morphology",
        ),
        (
            [
                "--controller",
                "cpg",
                "--space",
                "paper_tripod",
                "--morphology",
                "yamor_tripod",
                "--homogeneous",
            ],
            "heterogeneous CPG",
        ),
        (["--start-spread", "4"], "<= 3.14159"),
        (["--homogeneous", "--heterogeneous"], "not allowed with"),
    ],
)
def test_bad_combination_is_a_one_line_error(bad, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["evolve", "--generations", "1", *bad])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and message in err, err
    assert "Traceback" not in err
