import numpy as np
import pytest

from oscillators.controllers import (
    FULL_NAMES,
    ControllerParameterError,
    WalkingController,
    feature_waveform,
    walking_joint_names,
)

from .conftest import random_population


def test_joint_names_and_levels():
    names = walking_joint_names()
    assert len(names) == 10 and names[0] == "r_hip_roll" and names[-1] == "l_ankle_roll"
    with pytest.raises(ControllerParameterError, match="level"):
        WalkingController("half")
    with pytest.raises(ControllerParameterError, match="signs"):
        WalkingController("reduced", signs=(1, 1, 1))


def test_reduced_mapping_symmetries(controllers):
    c = controllers["walking"]
    p = random_population(c, 1, seed=2)[0]
    jp = c.joint_parameters(p)  # (10, 13), D in s
    period = p[0]
    t = np.linspace(0, 3 * period, 2001)
    w = np.array([feature_waveform(t, jp[j]) for j in range(10)])
    for j in range(5):
        # left = -right shifted by half a common period
        np.testing.assert_allclose(
            w[5 + j], -np.array(feature_waveform(t - period / 2, jp[j])), atol=1e-9
        )
    # ankle roll = hip roll shape with its own amplitudes
    same = [k for k, n in enumerate(FULL_NAMES) if n not in ("A_up", "A_down")]
    np.testing.assert_array_equal(jp[4, same], jp[0, same])
    assert jp[4, 0] == p[c.layout.index("A_up[r_ankle_roll]")]


def test_levels_agree_on_the_same_gait():
    red = WalkingController("reduced")
    sym = WalkingController("symmetric")
    full = WalkingController("full")
    p = random_population(red, 1, seed=4)[0]
    f131 = red.expand_parameters(p)
    # the symmetric vector of the same gait: T and the right leg from the full one
    p66 = np.concatenate([[f131[0]], f131[1 : 1 + 5 * 13]])
    np.testing.assert_allclose(sym.expand_parameters(p66), f131)
    np.testing.assert_allclose(full.joint_parameters(f131), red.joint_parameters(p))


def test_signs_are_configurable():
    c = WalkingController("symmetric", signs=(1, -1, -1, -1, 1))
    p = c.layout.defaults()
    jp = c.joint_parameters(p)
    assert jp[5, 0] == jp[0, 0] and jp[6, 0] == -jp[1, 0]
