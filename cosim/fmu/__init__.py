"""FMUs in and out: run any co-simulation FMU as a component; export controllers as FMUs."""

from .component import FmuComponent
from .controller_models import controller_model
from .cpg_models import cpg_module_model, cpg_network_model
from .export import FmuModel, Variable, export_fmu, fmi_headers
from .variables import FMI_TYPES

__all__ = [
    "FMI_TYPES",
    "FmuComponent",
    "FmuModel",
    "Variable",
    "controller_model",
    "cpg_module_model",
    "cpg_network_model",
    "export_fmu",
    "fmi_headers",
]
