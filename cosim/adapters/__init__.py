"""Adapters turning controllers, plants, FMUs and Python callables into components."""

from .controller import ControllerComponent
from .cpg import CpgModule, DistributedCpg, distributed_cpg, module_step_function
from .plant import RobotPlant
from .python import FunctionComponent, Mux, ServoLagPlant

__all__ = [
    "ControllerComponent",
    "CpgModule",
    "DistributedCpg",
    "FunctionComponent",
    "Mux",
    "RobotPlant",
    "ServoLagPlant",
    "distributed_cpg",
    "module_step_function",
]
