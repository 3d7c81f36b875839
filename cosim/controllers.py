"""The controllers of a robot experiment, registered by name (``--controller NAME``).

A controller entry point takes a :class:`ControllerContext` (the master with the plant in
it, the robot's modules and couplings, the gait, the link settings, the control step), adds
its components and links so that they drive ``<plant>.q_ref``, records what it wants written
and may add metrics; it returns extra entries for the run's ``info``. A controller's name is
the ``kind`` of the :mod:`oscillators.controllers` class it builds.

Adding one (see ``docs/cosim.md``): a file with the builder and one registration::

    from cosim.controllers import CONTROLLERS

    def build(ctx):
        ...
        return {}

    CONTROLLERS.register("mine", build)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .adapters import distributed_cpg
from .adapters.controller import ControllerComponent
from .links import LinkSettings
from .master import Master
from .metrics import PhaseLagError
from .registry import Registry

__all__ = [
    "CONTROLLERS",
    "INITIAL_PHASES",
    "ControllerContext",
    "initial_phases",
    "oscillator_controller",
]


@dataclass(frozen=True)
class ControllerContext:
    """What a controller entry point builds on.

    Attributes
    ----------
    master
        The master, with the plant already added.
    names
        Module (joint) names in the plant's joint order.
    nodes, edges
        The robot's connection graph (node names, coupled pairs of names).
    gait
        The gait (:class:`cosim.gait.Gait`), the morphology's default unless given.
    link
        Settings of links between module controllers.
    control_step
        Step of every controller component (s).
    plant
        Name of the plant component (inputs ``q_ref``, outputs ``q``).
    seed, initial_phases
        The run's seed and how oscillators start (:func:`initial_phases`).
    """

    master: Master
    names: tuple[str, ...]
    nodes: tuple[str, ...]
    edges: tuple[tuple[str, str], ...]
    gait: object
    link: LinkSettings
    control_step: float
    plant: str = "plant"
    seed: int = 0
    initial_phases: str = "random"


CONTROLLERS: Registry[dict] = Registry("controller")

#: How the CPG's oscillators start (:func:`initial_phases`).
INITIAL_PHASES = ("random", "zero")


def initial_phases(kind: str, seed: int, n: int) -> np.ndarray:
    """Initial CPG phases (rad): seeded uniform draws in [0, 2 pi) or all zero.

    The generator is ``numpy.random.default_rng([seed, 7919])``, a stream of its own so that
    the links' random draws (seeded by ``seed`` alone) do not change with the robot's size.
    """
    if kind == "zero":
        return np.zeros(n)
    return np.random.default_rng([seed, 7919]).uniform(0.0, 2 * np.pi, n)


def _cpg(ctx: ControllerContext) -> dict:
    """Distributed CPG: one oscillator component per module, coupled over the links."""
    m, names, nodes, edges = ctx.master, ctx.names, list(ctx.nodes), list(ctx.edges)
    net, p = ctx.gait.network(nodes, edges)
    x0 = net.initial_state(phi=initial_phases(ctx.initial_phases, ctx.seed, net.n), r=0.0, x=0.0)
    cpg = distributed_cpg(net, p, x0, link=ctx.link, step=ctx.control_step)
    cpg.add_to(m)
    cpg.drive(m, f"{ctx.plant}.q_ref")
    m.record(*[f"{n}.pr" for n in names], *[f"{n}.theta" for n in names])
    psi = dict(zip(nodes, ctx.gait.phase, strict=True))
    pairs = [(nodes.index(i), nodes.index(j)) for i, j in edges]
    lags = [psi[j] - psi[i] for i, j in edges]
    m.add_metric("phase_lag", PhaseLagError([f"{n}.pr" for n in nodes], pairs, lags))
    return {"pairs": pairs, "desired_lags": lags}


def _sinusoidal_parameters(gait, names) -> dict[str, float]:
    """The CPG gait on the sinusoidal controller: A = R, O = X, phi = psi + pi / 2."""
    params = {"f": gait.frequency}
    for k, n in enumerate(names):
        params[f"A[{n}]"] = min(gait.amplitude[k], math.pi / 2)
        params[f"O[{n}]"] = gait.offset[k]
        # cos(w t + psi) = sin(w t + psi + pi/2)
        params[f"phi[{n}]"] = (gait.phase[k] + math.pi / 2) % (2 * math.pi)
    return params


def oscillator_controller(cls, parameters=None, **options):
    """Entry point for a centralised :mod:`oscillators.controllers` class.

    Parameters
    ----------
    cls
        The controller class (built as ``cls(module_names, **options)``).
    parameters
        ``parameters(gait, names) -> dict`` of named parameter values, or ``None`` for the
        class's defaults.
    options
        Keyword arguments of the class (e.g. ``harmonics=2``).
    """

    def build(ctx: ControllerContext) -> dict:
        c = cls(ctx.names, **options)
        params = None if parameters is None else parameters(ctx.gait, ctx.names)
        m = ctx.master
        m.add(ControllerComponent("controller", c, params, ctx.control_step))
        m.connect("controller.u", f"{ctx.plant}.q_ref")
        m.connect(f"{ctx.plant}.q", "controller.measured")
        m.record("controller.u")
        return {}

    build.controller_class = cls
    build.options = options
    return build


def _lazy(attr: str, parameters=None, **options):
    def build(ctx: ControllerContext) -> dict:
        from oscillators import controllers as oc

        return oscillator_controller(getattr(oc, attr), parameters, **options)(ctx)

    return build


CONTROLLERS.register("cpg", _cpg)
CONTROLLERS.register("sinusoidal", _lazy("SinusoidalController", _sinusoidal_parameters))
CONTROLLERS.register("ffc", _lazy("FourierController", harmonics=1))
CONTROLLERS.register("tfc", _lazy("FourierController", harmonics=2))
CONTROLLERS.register("invsin", _lazy("InverseSinusoidalController"))
CONTROLLERS.register("neural", _lazy("NeuralOscillatorController"))
CONTROLLERS.deprecate("inverse", "invsin")
CONTROLLERS.deprecate("fourier", "ffc")
