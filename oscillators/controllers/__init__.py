"""The controller family behind one interface, every controller compiled to C.

Sinusoidal, Fourier (ffc/tfc), neural-oscillator, inverse-sinusoidal and feature-based
waveform controllers, plus the CPG of :class:`oscillators.CpgNetwork`, all implement
:class:`Controller`: named bounded parameters (:class:`ParameterSpec`,
:class:`ParameterLayout`), a servo-safe compiled step (:class:`ServoLimits`), a stateful
runner (:meth:`Controller.make_instance`) and population evaluation
(:meth:`Controller.simulate`). See ``docs/controllers.md``.
"""

from .base import DEFAULT_OPTIONS, Controller
from .batch import BatchResult, simulate_population
from .cpg import CpgController
from .errors import ControllerError, ControllerParameterError, FitError
from .fit import WaveformFit, canonical_form, estimate_period, fit_waveform
from .fourier import FourierController, fourier_normaliser
from .inverse import InverseSinusoidalController, inverse_sinusoid, inverse_sinusoid_sx
from .neural import NeuralOscillatorController
from .runner import ControllerInstance
from .servo import ServoLag, ServoLimits, servo_safe
from .sinusoidal import SinusoidalController
from .spec import ParameterLayout, ParameterSpec
from .walking import LEG_JOINTS, LEVELS, WalkingController, walking_joint_names
from .waveform import (
    FULL_NAMES,
    Features,
    feature_layout,
    feature_map,
    feature_waveform,
    feature_waveform_sx,
)
from .waveform_controller import FeatureWaveformController

__all__ = [
    "FULL_NAMES",
    "LEG_JOINTS",
    "LEVELS",
    "BatchResult",
    "Controller",
    "DEFAULT_OPTIONS",
    "ControllerError",
    "ControllerInstance",
    "ControllerParameterError",
    "CpgController",
    "FeatureWaveformController",
    "Features",
    "FitError",
    "FourierController",
    "InverseSinusoidalController",
    "NeuralOscillatorController",
    "ParameterLayout",
    "ParameterSpec",
    "ServoLag",
    "ServoLimits",
    "SinusoidalController",
    "WalkingController",
    "WaveformFit",
    "canonical_form",
    "estimate_period",
    "feature_layout",
    "feature_map",
    "feature_waveform",
    "feature_waveform_sx",
    "fit_waveform",
    "fourier_normaliser",
    "inverse_sinusoid",
    "inverse_sinusoid_sx",
    "servo_safe",
    "simulate_population",
    "walking_joint_names",
]
