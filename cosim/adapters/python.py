"""Components from plain Python callables, a vector multiplexer and a servo-lag plant."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from ..component import Component
from ..ports import Port

__all__ = ["FunctionComponent", "Mux", "ServoLagPlant"]


class FunctionComponent(Component):
    """Wrap ``fn(t, dt, u) -> {output: value}`` as a component.

    Parameters
    ----------
    name, step
        See :class:`~cosim.Component` (step in s).
    fn
        Called once per step with time ``t`` (s), step ``dt`` (s) and a mapping of input
        arrays; returns a mapping of output values (missing outputs keep their value).
    inputs, outputs
        Port declarations.
    feedthrough
        ``True`` when the outputs returned at ``t`` are the values at ``t`` (a static map);
        ``False`` when they are the values at ``t + dt`` (a stepped system).
    initial
        Outputs at time 0 (default zeros).
    """

    def __init__(
        self,
        name: str,
        step: float,
        fn: Callable[[float, float, Mapping[str, np.ndarray]], Mapping[str, object]],
        inputs: Sequence[Port] = (),
        outputs: Sequence[Port] = (),
        feedthrough: bool = False,
        initial: Mapping[str, object] | None = None,
    ) -> None:
        super().__init__(name, step, inputs, outputs, feedthrough)
        self.fn = fn
        self.initial = dict(initial or {})
        self._reset()

    def _reset(self) -> None:
        for k, v in self.y.items():
            v[:] = self.initial.get(k, 0.0)

    def _step(self, t: float, dt: float) -> None:
        out = self.fn(t, dt, self.u)
        for k, v in (out or {}).items():
            self.y[k][:] = v


class Mux(Component):
    """Concatenate scalar or vector inputs ``in0, in1, ...`` into one output ``out``.

    Feedthrough: the output at ``t`` is the inputs at ``t``. The inputs are views of slices
    of the output, so what the links write is the output (no copy per step).

    Parameters
    ----------
    name, step
        Component name and step (s).
    sizes
        Size of each input.
    unit
        Unit of all inputs and the output.
    """

    def __init__(self, name: str, step: float, sizes: Sequence[int], unit: str = "") -> None:
        ins = [Port(f"in{k}", int(s), unit) for k, s in enumerate(sizes)]
        super().__init__(name, step, ins, [Port("out", int(sum(sizes)), unit)], True)
        k = 0
        for i, s in enumerate(sizes):
            self.u[f"in{i}"] = self.y["out"][k : k + int(s)]
            k += int(s)

    def _step(self, t: float, dt: float) -> None:
        pass  # the inputs are slices of the output


class ServoLagPlant(Component):
    """Joints following set-points as a rate-limited first-order lag (a small test plant).

    ``dq/dt = clip((q_ref - q) / tau, -rate, rate)``, integrated exactly-in-steps (Euler over
    ``substeps`` sub-steps). Outputs ``q`` (rad) and ``qd`` (rad/s).

    Parameters
    ----------
    name, step
        Component name and macro step (s).
    n_joints
        Number of joints.
    tau
        Time constant (s).
    rate
        Speed limit (rad/s); the Futaba S3003 does 60 deg in 0.19-0.23 s (about 5 rad/s).
    substeps
        Euler sub-steps per macro step.
    """

    supports_state = True

    def __init__(
        self,
        name: str,
        step: float,
        n_joints: int,
        tau: float = 0.05,
        rate: float = 5.0,
        substeps: int = 4,
    ) -> None:
        super().__init__(
            name,
            step,
            [Port("q_ref", n_joints, "rad", "joint set-points")],
            [Port("q", n_joints, "rad", "joint angles"), Port("qd", n_joints, "rad/s")],
        )
        self.tau, self.rate, self.substeps = float(tau), float(rate), int(substeps)
        self._q = np.zeros(n_joints)

    def _reset(self) -> None:
        self._q[:] = 0.0
        self.y["q"][:] = 0.0
        self.y["qd"][:] = 0.0

    def _step(self, t: float, dt: float) -> None:
        h = dt / self.substeps
        q, ref = self._q, self.u["q_ref"]
        for _ in range(self.substeps):
            # dq = clip((q_ref - q) / tau, -rate, rate)
            qd = np.clip((ref - q) / self.tau, -self.rate, self.rate)
            q += h * qd
        self.y["q"][:] = q
        self.y["qd"][:] = qd

    def _get(self) -> np.ndarray:
        return self._q.copy()

    def _set(self, inner: np.ndarray) -> None:
        self._q[:] = inner
