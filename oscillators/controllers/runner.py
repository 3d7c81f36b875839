"""The stateful runner a co-simulation master calls every control step."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ..compile import BufferedCall
from .errors import ControllerParameterError
from .servo import ServoLimits

__all__ = ["ControllerInstance"]

_TICK = 1e-9  # s; time is kept as an integer number of nanoseconds (never accumulated float)


class ControllerInstance:
    """A running controller: ``step(dt, measured) -> set-points`` through pre-bound buffers.

    Made by :meth:`Controller.make_instance`. Time is counted in integer nanoseconds, so
    10 ms steps never accumulate rounding. Parameters may be changed while running
    (:meth:`set_parameters`); the state carries over.

    Parameters
    ----------
    controller
        The controller description.
    params
        Flat vector, mapping or ``None`` (defaults).
    limits
        Servo-safe output settings.
    position
        Actuator positions at ``t = 0`` (rad); 0 when ``None``.
    """

    def __init__(
        self,
        controller,
        params: Sequence[float] | np.ndarray | Mapping[str, float] | None,
        limits: ServoLimits,
        position: Sequence[float] | None = None,
    ) -> None:
        self.controller = controller
        self.limits = limits
        n = controller.n_modules
        self._call = BufferedCall(controller.compiled_step)
        self._z, self._q, self._t, self._dt, self._y, self._lim = self._call.inputs
        self._z_next, self._u = self._call.outputs
        self._lim[:] = limits.vector(n)
        self._ticks = 0
        self.set_parameters(params)
        pos = None if position is None else np.asarray(position, dtype=float)
        self._z[:] = controller.initial_z(self._q, pos)
        self._y[:] = self._z[controller.n_state :]
        self.n_steps = 0

    def set_parameters(
        self, params: Sequence[float] | np.ndarray | Mapping[str, float] | None
    ) -> None:
        """Replace the parameters (validated); the controller state is kept."""
        c = self.controller
        if params is None:
            p = c.layout.defaults()
        elif isinstance(params, Mapping):
            p = c.layout.to_vector(params)
        else:
            p = c.layout.validate(params)
        self.params = p
        self._q[:] = c.prepare(p)

    @property
    def time(self) -> float:
        """Controller time (s)."""
        return self._ticks * _TICK

    @property
    def state(self) -> np.ndarray:
        """Copy of the controller state ``[x, u_prev]``."""
        return self._z.copy()

    @property
    def command(self) -> np.ndarray:
        """Copy of the last safe set-points (rad)."""
        return self._z[self.controller.n_state :].copy()

    def get_state(self) -> tuple[np.ndarray, int, int, np.ndarray]:
        """Snapshot for :meth:`set_state`: copies of ``(z, ticks, n_steps, params)``.

        ``z`` is the state ``[x, u_prev]``, ``ticks`` the time in integer nanoseconds.
        """
        return self._z.copy(), self._ticks, self.n_steps, np.array(self.params)

    def set_state(self, state: tuple[np.ndarray, int, int, np.ndarray]) -> None:
        """Restore a :meth:`get_state` snapshot (state, time, step count and parameters)."""
        z, ticks, n_steps, params = state
        self.set_parameters(params)
        self._z[:] = z
        self._ticks = ticks
        self.n_steps = n_steps

    def step(self, dt: float, measured: Sequence[float] | np.ndarray | None = None) -> np.ndarray:
        """Advance one control step and return the new safe set-points (rad).

        Parameters
        ----------
        dt
            Step length (s), > 0.
        measured
            Actuator positions measured now (rad), one per module; needed by closed-loop
            controllers, ignored by open-loop ones (``None`` reuses the last value).

        Returns
        -------
        numpy.ndarray
            A view of the output buffer; copy it if you keep it past the next step.
        """
        if not dt > 0:
            raise ControllerParameterError(f"step dt must be > 0 s, got {dt}")
        if measured is not None:
            try:
                self._y[:] = measured
            except (ValueError, TypeError):
                raise ControllerParameterError(
                    f"measured positions must be {self._y.size} numbers (rad), one per module "
                    f"{list(self.controller.modules)}, got {measured!r}"
                ) from None
            # all(map(isfinite, list)): ~0.8 us for a few modules, np.isfinite().all() ~5 us
            if not all(map(math.isfinite, self._y.tolist())):
                bad = [self.controller.modules[k] for k in np.flatnonzero(~np.isfinite(self._y))]
                raise ControllerParameterError(
                    f"measured positions of modules {bad} are not finite ({self._y.tolist()}); "
                    "check the sensor or plant feeding this controller"
                )
        self._t[0] = self._ticks * _TICK
        self._dt[0] = dt
        self._call()
        np.copyto(self._z, self._z_next)
        self._ticks += round(dt / _TICK)
        self.n_steps += 1
        return self._u

    def run_open_loop(self, n_steps: int, dt: float = 0.01) -> np.ndarray:
        """Convenience: ``n_steps`` steps without measurements; set-points ``(n_steps, N)``."""
        out = np.empty((n_steps, self.controller.n_modules))
        for k in range(n_steps):
            out[k] = self.step(dt)
        return out
