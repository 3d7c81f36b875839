from oscillators.demo import main


def test_demo_runs_and_reports_lags(tmp_path, capsys):
    png = tmp_path / "ring.png"
    assert main(["--graph", "ring", "-n", "4", "--seconds", "8", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "period 4.0000 s" in out and "desired +1.5708" in out
    assert png.stat().st_size > 10_000


def test_demo_bad_input_is_a_clear_error(capsys):
    assert main(["--gain", "-1"]) == 2
    assert "a_r must be finite and > 0" in capsys.readouterr().err
