import numpy as np
import pytest

from cosim import FunctionComponent, Port


def ramp_source(name: str = "a", step: float = 0.002, offset: float = 100.0):
    """Output y valid at time t equals offset + t in ms (a stepped system)."""

    def fn(t, dt, u):
        return {"y": offset + round((t + dt) * 1000)}

    return FunctionComponent(name, step, fn, outputs=[Port("y", 1, "rad")], initial={"y": offset})


def echo(name: str, step: float):
    """Output v (after a step) is the input u it read at the start of the step."""
    return FunctionComponent(
        name,
        step,
        lambda t, dt, u: {"v": u["u"]},
        inputs=[Port("u", 1, "rad")],
        outputs=[Port("v", 1, "rad")],
    )


@pytest.fixture
def rng():
    return np.random.default_rng(1234)


@pytest.fixture
def make_ramp():
    return ramp_source


@pytest.fixture
def make_echo():
    return echo
