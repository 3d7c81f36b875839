"""Co-simulation of modular robots: components, an integer-tick master and lossy links.

Components (controllers, plants, FMUs, Python callables) follow the contract of
:class:`Component`; a :class:`Master` steps them on an integer-tick clock and moves values
over :class:`LinkSettings`-configured links with communication period, delay, jitter, loss
and outages, and the paper's between-message policies (zero, hold, extrapolate).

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
from .durations import ACCEPTED_FORMS, parse_duration, to_ticks
from .errors import (
    ComponentContractError,
    CosimError,
    DurationError,
    FmuError,
    GraphValidationError,
    LinkSettingsError,
    ScenarioError,
    StateNotSupportedError,
)
from .links import POLICIES, GilbertElliott, Link, LinkSettings, LinkStats
from .master import Connection, Master
from .ports import Port
from .result import CosimResult

__all__ = [
    "ACCEPTED_FORMS",
    "POLICIES",
    "Component",
    "ComponentContractError",
    "Connection",
    "ControllerComponent",
    "CpgModule",
    "CosimError",
    "CosimResult",
    "DistributedCpg",
    "DurationError",
    "FmuError",
    "FunctionComponent",
    "GilbertElliott",
    "GraphValidationError",
    "Link",
    "LinkSettings",
    "LinkSettingsError",
    "LinkStats",
    "Master",
    "Mux",
    "Port",
    "RobotPlant",
    "ScenarioError",
    "ServoLagPlant",
    "StateNotSupportedError",
    "check_component",
    "distributed_cpg",
    "parse_duration",
    "to_ticks",
]
