"""Servo dynamics: a rate-limited second-order model and its fit to step responses.

:class:`ServoModel` is what the simulated board's servos follow; :func:`fit_servo_model`
identifies it from measured responses.
"""

from identification.servo.model import (
    ServoFit,
    ServoModel,
    ServoResponse,
    fit_servo_model,
)

__all__ = [
    "ServoFit",
    "ServoModel",
    "ServoResponse",
    "fit_servo_model",
]
