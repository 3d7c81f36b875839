import numpy as np
import pytest

from oscillators.controllers import ControllerParameterError, ServoLag, ServoLimits
from oscillators.controllers.reference import numpy_reference_run

from .conftest import random_population

KINDS = ["sinusoidal", "ffc", "tfc", "neural", "invsin", "cpg", "waveform", "walking"]


@pytest.mark.parametrize("kind", KINDS)
def test_compiled_batch_matches_numpy_reference(controllers, kind):
    c = controllers[kind]
    ps = random_population(c, 4, seed=11)
    if kind == "neural":
        ps[:, 4] = [0.3, 1.0, 3.0, 6.0]
    lim, plant = ServoLimits(max_rate=4.0), ServoLag(0.04)
    a = c.simulate(ps, 300, limits=lim, plant=plant).setpoints
    b = numpy_reference_run(c, ps, 300, limits=lim, plant=plant)
    # Fourier: the numpy normaliser is sampled + parabola (independent of the Newton one)
    tol = 1e-8
    np.testing.assert_allclose(a, b, atol=tol, rtol=0)


@pytest.mark.parametrize("kind", KINDS)
def test_instance_matches_batch(controllers, kind):
    c = controllers[kind]
    p = random_population(c, 1, seed=5)[0]
    if kind == "neural":
        p[4] = 2.0
    plant = ServoLag(0.05)
    batch = c.simulate(p, 200, plant=plant)
    inst = c.make_instance(p)
    y = np.zeros(c.n_modules)
    a = plant.decay(0.01)
    out = []
    for _ in range(200):
        u = inst.step(0.01, y).copy()
        out.append(u)
        y = u + (y - u) * a
    np.testing.assert_allclose(np.array(out), batch.setpoints[0], atol=1e-12)
    assert inst.time == pytest.approx(2.0, abs=1e-12)
    np.testing.assert_allclose(inst.command, out[-1])


def test_set_parameters_mid_run_keeps_state(controllers):
    c = controllers["cpg"]
    inst = c.make_instance()
    u1 = inst.run_open_loop(300).copy()
    inst.set_parameters({**c.layout.to_dict(c.layout.defaults()), "R[m0]": 1.0})
    u2 = inst.run_open_loop(300)
    # amplitudes follow a critically damped response: no jump at the change
    assert np.abs(u2[0] - u1[-1]).max() < 0.05


def test_runner_rejects_bad_input(controllers):
    c = controllers["sinusoidal"]
    inst = c.make_instance()
    with pytest.raises(ControllerParameterError, match="dt"):
        inst.step(0.0)
    with pytest.raises(ControllerParameterError, match="initial position"):
        c.make_instance(position=[0.0])
    with pytest.raises(ControllerParameterError, match="multiple of chunk"):
        c.simulate(c.layout.defaults(), 150, engine="casadi")
    with pytest.raises(ControllerParameterError, match="engine"):
        c.simulate(c.layout.defaults(), 100, engine="gpu")


def test_rate_limit_starts_from_initial_position(controllers):
    c = controllers["sinusoidal"]
    inst = c.make_instance(
        c.parameters({"O[tail]": 1.0}), ServoLimits(max_rate=1.0), position=[0, 0, 0, 0.5]
    )
    u = inst.step(0.01)
    assert u[3] == pytest.approx(0.51)


def test_runner_rejects_bad_measurements(controllers):
    c = controllers["neural"]
    inst = c.make_instance()
    with pytest.raises(ControllerParameterError, match=r"modules \['spine'\] are not finite"):
        inst.step(0.01, [0.0, 0.0, np.nan, 0.0])
    with pytest.raises(ControllerParameterError, match="4 numbers"):
        inst.step(0.01, [0.0, 0.0])


def test_servo_lag_error_never_goes_subnormal(controllers):
    # a half-wave command (clamped at 0) lets the lag decay towards exactly 0 for 5 s:
    # without the flush the error would pass through 1e-308 (subnormal, slow) on the way
    c = controllers["sinusoidal"]
    p = c.parameters({"f": 0.1, "A[head_l]": 1.0})
    res = c.simulate(p, 1000, limits=ServoLimits(0.0, 1.0), plant=ServoLag(0.005))
    y = res.measured[0, :, 0]
    assert np.any(y == 0) and y.max() > 0.9
    assert not np.any((y != 0) & (np.abs(y) < 1e-285))


def test_threaded_population_map_equals_serial(controllers):
    c = controllers["neural"]
    ps = random_population(c, 6, seed=3)
    a = c.simulate(ps, 200, plant=ServoLag(0.04), threads=2).setpoints
    b = c.simulate(ps, 200, plant=ServoLag(0.04)).setpoints
    np.testing.assert_array_equal(a, b)
