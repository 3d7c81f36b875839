"""FMUs in and out: run any co-simulation FMU as a component; export controllers as FMUs."""

from .component import FmuComponent
from .cpg_models import cpg_module_model, cpg_network_model
from .export import FmuModel, Variable, export_fmu, fmi_headers

__all__ = [
    "FmuComponent",
    "FmuModel",
    "Variable",
    "cpg_module_model",
    "cpg_network_model",
    "export_fmu",
    "fmi_headers",
]
