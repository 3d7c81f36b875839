"""Exudyn multibody models of Y1 and YaMoR modular robots described as data."""

from multibody._loader import builtin_morphologies, load_morphology, parse_morphology
from multibody._morphology import Connection, Morphology, PartInstance
from multibody._parts import FUTABA_S3003, YAMOR_SERVO, PartType, ServoSpec, y1_module, yamor_module
from multibody.errors import MorphologyError, MultibodyError, SettingsError, SimulationDiverged

__all__ = [
    "FUTABA_S3003",
    "YAMOR_SERVO",
    "Connection",
    "MorphologyError",
    "Morphology",
    "MultibodyError",
    "PartInstance",
    "PartType",
    "ServoSpec",
    "SettingsError",
    "SimulationDiverged",
    "builtin_morphologies",
    "load_morphology",
    "parse_morphology",
    "y1_module",
    "yamor_module",
]
