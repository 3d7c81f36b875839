"""Every oscillators controller as a component; a morphology file as the run target."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

import oscillators.controllers as oc
from cosim import ControllerComponent, Master, ServoLagPlant, check_component
from cosim.run import main
from oscillators import chain

NAMES = ("a", "b", "c")


def controllers():
    return {
        "cpg": oc.CpgController(chain(3, 5.0, 2 * np.pi / 3)),
        "sinusoidal": oc.SinusoidalController(NAMES),
        "fourier": oc.FourierController(NAMES, harmonics=2),
        "inverse": oc.InverseSinusoidalController(NAMES),
        "neural": oc.NeuralOscillatorController(NAMES),
        "feature": oc.FeatureWaveformController(NAMES),
        "walking": oc.WalkingController(),
    }


@pytest.mark.parametrize("kind", sorted(controllers()))
def test_every_controller_is_a_component_matching_its_instance(kind):
    ctrl = controllers()[kind]
    comp = ControllerComponent("ctrl", ctrl, step=0.01)
    check_component(comp, n_steps=4)
    # in a loop with a servo plant: the component's set-points equal the instance's own
    n = ctrl.n_modules
    m = Master(tick="10ms")
    m.add(comp, ServoLagPlant("plant", 0.01, n, tau=0.05))
    m.connect("ctrl.u", "plant.q_ref")
    m.connect("plant.q", "ctrl.measured")
    m.record("ctrl.u", "plant.q")
    res = m.run("0.5s")
    u, q = res["ctrl.u"][1], res["plant.q"][1]
    inst = ctrl.make_instance()
    ref = [inst.command.copy()]
    for k in range(50):
        ref.append(inst.step(0.01, q[k]).copy())  # the plant output the component read
    np.testing.assert_allclose(u, np.array(ref), rtol=0, atol=1e-12)
    assert np.ptp(u) > 0  # it moves


def test_a_morphology_file_replaces_the_builtin_name(tmp_path):
    import multibody

    src = Path(multibody.__file__).parent / "morphologies" / "ybot.toml"
    path = tmp_path / "my_robot.toml"
    shutil.copy(src, path)
    out = tmp_path / "out"
    assert main([str(path), "--duration", "0.3s", "--out", str(out), "--quiet", "--no-plot"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["settings"]["morphology"] == str(path)
    assert len(summary["info"]["modules"]) == 4
