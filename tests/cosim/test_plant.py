import numpy as np
import pytest

from cosim import FunctionComponent, Master, Port, check_component
from cosim.adapters.plant import RobotPlant

multibody = pytest.importorskip("multibody")


def test_robot_plant_contract():
    check_component(RobotPlant("plant", "ybot", step=0.01), n_steps=3)


def test_plant_in_master_equals_direct_stepping():
    ybot_sim = multibody.build_robot(multibody.load_morphology("ybot"), multibody.SimSettings())
    n = ybot_sim.n_joints

    def targets(t):
        return 0.4 * np.sin(2 * np.pi * 0.8 * t + np.arange(n))

    m = Master(tick="1ms")
    m.add(
        FunctionComponent(
            "ctrl",
            0.01,
            lambda t, dt, u: {"q": targets(round((t + dt) / 0.01) * 0.01)},
            outputs=[Port("q", n, "rad")],
            initial={"q": targets(0.0)},
        )
    )
    m.add(RobotPlant("plant", "ybot", step=0.01))
    m.connect("ctrl.q", "plant.q_ref")
    m.record("plant.position", "plant.q")
    res = m.run("1s")
    pos_master = res["plant.position"][1][-1].copy()
    q_master = res["plant.q"][1][-1].copy()
    for k in range(100):
        ybot_sim.set_targets(targets(k * 0.01))
        ybot_sim.advance(0.01)
    np.testing.assert_allclose(ybot_sim.marker_pose()[1], pos_master, atol=1e-12)
    np.testing.assert_allclose(ybot_sim.joint_positions(), q_master, atol=1e-12)
    # the servos track: joint angles follow the set-points within a few tenths of a rad
    assert np.abs(q_master - targets(0.99)).max() < 0.5


def test_plant_reset_repeats_the_run_without_a_rebuild():
    plant = RobotPlant("plant", "ybot", step=0.01)
    sim = plant.sim
    rng = np.random.default_rng(1)
    q_refs = rng.uniform(-1.0, 1.0, (20, plant.sim.n_joints))

    def run():
        out = []
        for k, q in enumerate(q_refs):
            plant.u["q_ref"][:] = q
            plant.do_step(k * 0.01, 0.01)
            ports = ("q", "position", "heading", "upright")
            out.append(np.concatenate([plant.y[p] for p in ports]))
        return np.array(out)

    first = run()
    plant.reset()
    assert plant.sim is sim
    assert np.array_equal(run(), first)
