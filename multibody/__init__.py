"""Exudyn multibody models of Y1 and YaMoR modular robots and the HOAP-3 humanoid, as data."""

import multibody._exudyn  # noqa: F401  (first: Exudyn's fast build)
from multibody._accuracy import StepChoice, fastest_accurate, largest_accurate_step, relative_error
from multibody._contact import CONTACT_MODELS
from multibody._feed import FEED_KINDS
from multibody._gait_character import FootCharacter, GaitCharacter, gait_character
from multibody._gaits import (
    GAITS,
    GaitResult,
    GaitSet,
    SineGait,
    demo_gait,
    load_gait_set,
    parse_gait_set,
    run_gait,
    validation_gaits,
)
from multibody._humanoid_build import (
    HUMANOID_FEED,
    FallLimits,
    HumanoidSim,
    build_humanoid,
    humanoid_settings,
)
from multibody._humanoid_gait import (
    LEG_ORDER,
    ReferenceGait,
    WalkPlan,
    WalkResult,
    inside_polygon,
    perturbed_runs,
    plan_walk,
    run_trajectory,
)
from multibody._humanoid_model import (
    HUMANOIDS,
    FootSpec,
    HumanoidBody,
    HumanoidJoint,
    HumanoidModel,
    MassPiece,
    builtin_humanoids,
    load_humanoid,
    parse_humanoid,
)
from multibody._icf import IcfResult, icf_experiment
from multibody._leg_kinematics import LegGeometry, leg_fk, leg_ik
from multibody._loader import (
    MORPHOLOGIES,
    builtin_morphologies,
    load_morphology,
    parse_morphology,
)
from multibody._monitor import TRACE_COLUMNS, CrawlTrace, monitored_crawl
from multibody._morphology import Connection, Morphology, PartInstance
from multibody._parts import FUTABA_S3003, YAMOR_SERVO, PartType, ServoSpec, y1_module, yamor_module
from multibody._registry import Registry
from multibody._render import Recording, RenderSettings, render_clip, save_animation
from multibody._sensors import PotentiometerModel, Sensors
from multibody._settings import (
    CONTACT_PRESETS,
    ContactSettings,
    FeedSettings,
    SimSettings,
    SolverSettings,
)
from multibody._sim import RobotSim, build_robot
from multibody._zmp_preview import PreviewSettings, ZmpPreview
from multibody.errors import MorphologyError, MultibodyError, SettingsError, SimulationDiverged

__all__ = [
    "HUMANOIDS",
    "LEG_ORDER",
    "FootCharacter",
    "GaitCharacter",
    "gait_character",
    "LegGeometry",
    "PreviewSettings",
    "ReferenceGait",
    "WalkPlan",
    "WalkResult",
    "ZmpPreview",
    "inside_polygon",
    "leg_fk",
    "leg_ik",
    "perturbed_runs",
    "plan_walk",
    "run_trajectory",
    "FallLimits",
    "FootSpec",
    "HumanoidBody",
    "HumanoidJoint",
    "HumanoidModel",
    "HumanoidSim",
    "MassPiece",
    "build_humanoid",
    "builtin_humanoids",
    "humanoid_settings",
    "load_humanoid",
    "parse_humanoid",
    "CONTACT_MODELS",
    "CONTACT_PRESETS",
    "GAITS",
    "GaitSet",
    "MORPHOLOGIES",
    "Registry",
    "Connection",
    "ContactSettings",
    "CrawlTrace",
    "FEED_KINDS",
    "HUMANOID_FEED",
    "FeedSettings",
    "FUTABA_S3003",
    "GaitResult",
    "IcfResult",
    "Morphology",
    "MorphologyError",
    "MultibodyError",
    "PartInstance",
    "PartType",
    "PotentiometerModel",
    "Recording",
    "RenderSettings",
    "RobotSim",
    "Sensors",
    "ServoSpec",
    "SettingsError",
    "SimSettings",
    "SimulationDiverged",
    "SineGait",
    "SolverSettings",
    "StepChoice",
    "TRACE_COLUMNS",
    "YAMOR_SERVO",
    "build_robot",
    "builtin_morphologies",
    "demo_gait",
    "fastest_accurate",
    "icf_experiment",
    "largest_accurate_step",
    "load_gait_set",
    "load_morphology",
    "monitored_crawl",
    "parse_gait_set",
    "parse_morphology",
    "relative_error",
    "render_clip",
    "run_gait",
    "save_animation",
    "validation_gaits",
    "y1_module",
    "yamor_module",
]
