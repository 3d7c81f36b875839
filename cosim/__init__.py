"""Co-simulation of modular robots: components, an integer-tick master and lossy links.

Components (controllers, plants, FMUs, Python callables) follow the contract of
:class:`Component`; a :class:`Master` steps them on an integer-tick clock and moves values
over :class:`LinkSettings`-configured links with communication period, delay, jitter, loss
and outages, and the paper's between-message policies (zero, hold, extrapolate). Metrics
(:mod:`cosim.metrics`: distance, speed, heading, falls, phase-lag error) are observed by the
master; controllers and link policies are registered by name (:data:`CONTROLLERS`,
:data:`POLICIES`, :class:`Registry`). ``python -m cosim.run`` runs one robot experiment.

Drivers built on the engine live apart: :mod:`cosim.learning` (evolution, online search,
embodied evaluation) and :mod:`cosim.studies` (the paper's experiments); the engine never
imports them.

FMUs: :mod:`cosim.fmu` (import any co-simulation FMU, export compiled controllers).
"""

from .adapters import (
    ControllerComponent,
    CpgModule,
    DistributedCpg,
    FunctionComponent,
    Mux,
    RobotPlant,
    ServoLagPlant,
    distributed_cpg,
)
from .component import Component, check_component
from .controllers import CONTROLLERS, ControllerContext
from .durations import ACCEPTED_FORMS, parse_duration, to_ticks
from .errors import (
    ComponentContractError,
    CosimError,
    DurationError,
    FmuError,
    GraphValidationError,
    LinkSettingsError,
    RegistryError,
    ScenarioError,
    StateNotSupportedError,
)
from .links import POLICIES, GilbertElliott, Link, LinkSettings, LinkStats
from .master import Connection, Master
from .metrics import Distance, Falls, Heading, Metric, PhaseLagError, Speed
from .ports import Port
from .registry import Registry, load_plugins
from .result import CosimResult

__all__ = [
    "ACCEPTED_FORMS",
    "CONTROLLERS",
    "POLICIES",
    "Component",
    "ComponentContractError",
    "Connection",
    "ControllerComponent",
    "ControllerContext",
    "CpgModule",
    "CosimError",
    "CosimResult",
    "Distance",
    "DistributedCpg",
    "DurationError",
    "Falls",
    "FmuError",
    "FunctionComponent",
    "GilbertElliott",
    "GraphValidationError",
    "Heading",
    "Link",
    "LinkSettings",
    "LinkSettingsError",
    "LinkStats",
    "Master",
    "Metric",
    "Mux",
    "PhaseLagError",
    "Port",
    "Registry",
    "RegistryError",
    "RobotPlant",
    "ScenarioError",
    "ServoLagPlant",
    "Speed",
    "StateNotSupportedError",
    "check_component",
    "distributed_cpg",
    "load_plugins",
    "parse_duration",
    "to_ticks",
]
