"""Any :class:`oscillators.controllers.Controller` as a co-simulation component.

The component wraps the controller's stateful runner (``Controller.make_instance``), whose
compiled step is called through pre-bound buffers. Input ``measured`` (rad, one per module;
read by closed-loop controllers such as the neural-oscillator and inverse-sinusoid ones),
output ``u`` (servo-safe set-points, rad). One component may drive every module of a robot
(a centralised controller) or, with ``modules=1``, be one module's controller.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..component import Component
from ..ports import Port

__all__ = ["ControllerComponent"]


class ControllerComponent(Component):
    """Controller instance stepping every ``step`` seconds.

    Parameters
    ----------
    name
        Component name.
    controller
        An :class:`oscillators.controllers.Controller`.
    params
        Parameter vector or ``{name: value}`` (defaults for missing ones).
    step
        Control step (s).
    limits
        :class:`oscillators.controllers.ServoLimits` (default: the controller's default).
    position
        Actuator positions at time 0 (rad).
    """

    supports_state = True

    def __init__(
        self,
        name: str,
        controller,
        params: Sequence[float] | Mapping[str, float] | None = None,
        step: float = 0.01,
        limits=None,
        position: Sequence[float] | None = None,
    ) -> None:
        n = controller.n_modules
        super().__init__(
            name,
            step,
            [Port("measured", n, "rad", "measured actuator positions")],
            [Port("u", n, "rad", "servo set-points")],
        )
        self.controller = controller
        self.params = params
        self.limits = limits
        self.position = position
        self._reset()

    def _reset(self) -> None:
        kw = {} if self.limits is None else {"limits": self.limits}
        self.instance = self.controller.make_instance(self.params, position=self.position, **kw)
        self.y["u"][:] = self.instance.command

    def set_parameters(self, params: Sequence[float] | Mapping[str, float]) -> None:
        """Change parameters while running (the controller state carries over)."""
        self.instance.set_parameters(params)

    def _step(self, t: float, dt: float) -> None:
        self.y["u"][:] = self.instance.step(dt, self.u["measured"])

    def _get(self):
        return self.instance.get_state()

    def _set(self, inner) -> None:
        self.instance.set_state(inner)
