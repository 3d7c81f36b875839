import pytest

from oscillators import chain, star
from oscillators.controllers import (
    CpgController,
    Features,
    FeatureWaveformController,
    FourierController,
    InverseSinusoidalController,
    NeuralOscillatorController,
    SinusoidalController,
    WalkingController,
)


def test_paper_parameter_counts():
    assert SinusoidalController(4).n_params == 13  # Y-bot
    assert FourierController(4, 1).n_params == 17  # ffc Y-bot
    assert FourierController(4, 2).n_params == 25  # tfc Y-bot
    assert FourierController(6, 2).n_params == 37  # tfc Lizard
    assert NeuralOscillatorController(4).n_params == 5
    assert InverseSinusoidalController(6).n_params == 4
    assert WalkingController("full").n_params == 131
    assert WalkingController("symmetric").n_params == 66
    assert WalkingController("reduced").n_params == 55


@pytest.mark.parametrize("n", [1, 2, 7])
def test_homogeneous_and_heterogeneous_any_module_count(n):
    assert SinusoidalController(n, homogeneous=True).n_params == 4
    assert SinusoidalController(n).n_params == 1 + 3 * n
    assert NeuralOscillatorController(n, homogeneous=False).n_params == 5 * n
    assert InverseSinusoidalController(n, homogeneous=False).n_params == 4 * n
    assert FeatureWaveformController(n).n_params == 1 + 13 * n
    assert FeatureWaveformController(n, Features.none()).n_params == 1 + 4 * n


def test_feature_switches_reduce_counts():
    assert FeatureWaveformController(1, Features(dual=False)).n_params == 1 + 8
    assert FeatureWaveformController(1, Features(squareness=False, skew=False)).n_params == 1 + 9
    assert WalkingController("reduced", Features(dual=False)).n_params == 1 + 4 * 8 + 1


def test_cpg_adapter_counts():
    g = star(3, bias=0.5)
    c = CpgController(g)
    assert c.n_params == 2 + 2 * len(g.couplings) + 3 * g.n
    assert CpgController(chain(5), homogeneous=True).n_params == 2 + 2 * 4 + 3


def test_modules_must_be_valid():
    from oscillators.controllers import ControllerParameterError

    with pytest.raises(ControllerParameterError):
        SinusoidalController(0)
    with pytest.raises(ControllerParameterError, match="unique"):
        SinusoidalController(["a", "a"])
