"""Registries of controllers and link policies; a plugin controller runs from the CLI."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cosim import (
    CONTROLLERS,
    POLICIES,
    LinkSettings,
    Master,
    Registry,
    RegistryError,
    ScenarioError,
)
from cosim.experiment import RunConfig, build_master
from cosim.run import build_parser, main
from cosim.scenario import scenario_from_mapping

PLUGINS = Path(__file__).resolve().parent / "plugins"
BUILT_IN = ("cpg", "sinusoidal", "ffc", "tfc", "invsin", "neural")


def test_registry_make_names_and_errors():
    r: Registry[int] = Registry("thing")
    r.register("double", lambda x: 2 * x)
    r.register("lazy", "math:sqrt")  # a "module:attribute" string is imported on first use
    r.deprecate("twice", "double")
    assert r.names() == ("double", "lazy") and "twice" in r and list(r) == ["double", "lazy"]
    assert r.make("double", 4) == 8 and r.make("lazy", 9.0) == 3.0
    with pytest.warns(DeprecationWarning, match="'twice' is deprecated, use 'double'"):
        assert r.make("twice", 1) == 2
    with pytest.raises(RegistryError, match="unknown thing 'triple'; registered: double, lazy"):
        r.make("triple", 1)
    with pytest.raises(RegistryError, match="already registered"):
        r.register("double", abs)
    with pytest.raises(RegistryError, match="not 'module:attribute'"):
        r.register("bad", "math.sqrt")
    r.register("broken", "math:no_such_function")
    with pytest.raises(RegistryError, match="cannot load 'math:no_such_function'"):
        r.make("broken", 1)


def test_built_in_controllers_are_registered_under_their_kind():
    assert set(BUILT_IN) <= set(CONTROLLERS.names())
    assert set(POLICIES.names()) == {"zero", "hold", "extrapolate"}


@pytest.mark.parametrize("name", CONTROLLERS.names())
def test_every_registered_controller_builds_and_steps(name):
    m, info = build_master(RunConfig(morphology="ybot", controller=name, duration=0.02))
    res = m.run(0.02)
    assert res["plant.q"][1].shape == (3, 4)
    if name == "cpg":
        assert {f"{n}.pr" for n in info["modules"]} <= set(res.signals)
        assert "phase_lag" in m.metrics
    else:  # the CLI name is the controller's kind
        assert m.components["controller"].controller.kind == name
    m.close()


@pytest.mark.parametrize("policy", POLICIES.names())
def test_every_registered_policy_drives_a_delayed_link(policy, make_ramp, make_echo):
    m = Master(tick="1ms")
    m.add(make_ramp("a", 0.002), make_echo("b", 0.002))
    m.connect("a.y", "b.u", LinkSettings(period="2ms", delay="4ms", policy=policy))
    m.record("b.v")
    _, v = m.run("20ms")["b.v"]
    assert np.all(v[:3] == 0)  # nothing arrived before 4 ms: zeros
    assert np.all(np.isfinite(v)) and v[-1, 0] > 100  # then the ramp's values


def test_unknown_controller_and_policy_errors_list_the_valid_names():
    with pytest.raises(ScenarioError) as info:
        RunConfig(controller="pid")
    assert all(n in str(info.value) for n in BUILT_IN)
    with pytest.raises(ValueError, match="zero.*hold.*extrapolate"):
        LinkSettings(policy="guess")
    with pytest.raises(ValueError, match="scn.*unknown controller 'pid'; registered: cpg"):
        scenario_from_mapping({"experiment": {"controller": "pid"}}, where="scn")
    choices = build_parser()._option_string_actions["--controller"].choices
    assert set(BUILT_IN) <= set(choices)


def test_deprecated_controller_names_still_work():
    with pytest.warns(DeprecationWarning, match="'inverse' is deprecated, use 'invsin'"):
        assert RunConfig(controller="inverse").controller == "invsin"
    with pytest.warns(DeprecationWarning, match="'fourier' is deprecated, use 'ffc'"):
        assert RunConfig(controller="fourier").controller == "ffc"


def test_a_registered_policy_drives_a_link(make_ramp, make_echo):
    """Adding a link policy is one registration: here, half of the held value."""

    def half(link, tick, out):
        out[:] = 0.5 * link.last

    POLICIES.register("half_test", half, replace=True)
    try:
        m = Master(tick="1ms")
        m.add(make_ramp("a", 0.002), make_echo("b", 0.002))
        m.connect("a.y", "b.u", LinkSettings(period="2ms", delay="2ms", policy="half_test"))
        m.record("b.v")
        _, v = m.run("10ms")["b.v"]
        # b steps at t, reads a's value sent at t - 2 ms (100 + t - 2 in ms), halves it
        np.testing.assert_allclose(v[2:, 0], 0.5 * (100 + np.arange(2, 10, 2) - 2))
    finally:
        POLICIES.unregister("half_test")


def test_a_plugin_controller_runs_from_the_cli_in_process(tmp_path, monkeypatch, capsys):
    monkeypatch.syspath_prepend(str(PLUGINS))
    out = tmp_path / "still"
    argv = ["ybot", "--plugin", "still_controller", "--controller", "still", "--duration"]
    assert main([*argv, "0.5s", "--out", str(out), "--quiet", "--no-plot"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["settings"]["controller"] == "still"
    assert summary["info"]["hold_rad"] == 0.3
    q = np.load(out / "timeseries.npz")["plant.q"]
    assert np.all(np.abs(q[-1] - 0.3) < 0.05)  # the servos went to the held set-point
    assert "controller still" in capsys.readouterr().out


def test_a_plugin_from_the_environment_in_a_subprocess(tmp_path):
    env = dict(os.environ, LOCO_COSIM_PLUGINS="still_controller")
    env["PYTHONPATH"] = os.pathsep.join([str(PLUGINS), env.get("PYTHONPATH", "")])
    argv = ["ybot", "--controller", "still", "--duration", "0.2s", "--no-plot"]
    proc = subprocess.run(
        [sys.executable, "-m", "cosim.run", *argv, "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert proc.returncode == 0, proc.stderr
    assert "controller still" in proc.stdout
    env["LOCO_COSIM_PLUGINS"] = "no_such_plugin_module"
    proc = subprocess.run(
        [sys.executable, "-m", "cosim.run", *argv],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "LOCO_COSIM_PLUGINS: cannot import plugin module 'no_such_plugin_module'" in proc.stderr


def test_the_cli_accepts_a_deprecated_controller_name_and_says_so(tmp_path, capsys):
    out = tmp_path / "inv"
    argv = ["ybot", "--controller", "inverse", "--duration", "0.05s", "--out", str(out)]
    with pytest.warns(DeprecationWarning):
        assert main([*argv, "--quiet", "--no-plot"]) == 0
    assert "--controller inverse is deprecated, use invsin" in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["settings"]["controller"] == "invsin"
