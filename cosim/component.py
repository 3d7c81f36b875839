"""The component contract of the co-simulation master, and a shipped contract checker.

Contract (every adapter follows it; :func:`check_component` tests it):

* A component has a unique :attr:`~Component.name`, a macro step :attr:`~Component.step`
  (s) and declares its ports in :attr:`~Component.input_ports` and
  :attr:`~Component.output_ports` (names, units, shapes).
* Values live in pre-allocated flat float arrays: :attr:`~Component.u` (inputs, written by
  the master before a step) and :attr:`~Component.y` (outputs, written by the component).
  Implementations write outputs *in place* (``self.y["theta"][:] = ...``); a constructor
  may replace an entry by a view of the component's own buffer (never after construction,
  since the master binds the arrays when it initialises).
* :meth:`~Component.do_step` is public and final: it owns time, step counters and wall-time
  statistics, then calls the private hook :meth:`~Component._step` ``(t, dt)``, which advances
  the component from ``t`` to ``t + dt`` and leaves the outputs valid at ``t + dt``. A
  *feedthrough* component (:attr:`~Component.feedthrough` true) instead computes outputs
  valid at ``t`` from inputs at ``t``; only such components can form algebraic loops.
* :meth:`~Component.reset` returns to the initial state (``_reset`` hook) and sets outputs
  to their values at time 0; a reset component repeats the same run bit for bit.
* :meth:`~Component.get_state` / :meth:`~Component.set_state` save and restore the complete
  state where :attr:`~Component.supports_state` is true, else they raise
  :class:`~cosim.errors.StateNotSupportedError`.
"""

from __future__ import annotations

import time as _time
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import ComponentContractError, StateNotSupportedError
from .ports import Port

__all__ = ["Component", "check_component"]


class Component:
    """Base class of co-simulation components (see the module docstring for the contract).

    Parameters
    ----------
    name
        Unique name in the master (no ``.``).
    step
        Macro step (s); the master checks it is a whole number of base ticks.
    inputs, outputs
        Port declarations.
    feedthrough
        Outputs at ``t`` depend on inputs at ``t`` (e.g. a static map).
    """

    supports_state: bool = False

    def __init__(
        self,
        name: str,
        step: float,
        inputs: Sequence[Port] = (),
        outputs: Sequence[Port] = (),
        feedthrough: bool = False,
    ) -> None:
        if not name or "." in name:
            raise ValueError(f"component name must be non-empty without '.', got {name!r}")
        if not np.isfinite(step) or step <= 0:
            raise ValueError(f"component {name!r}: step must be finite and > 0 s, got {step!r}")
        self.name = name
        self.step = float(step)
        self.feedthrough = bool(feedthrough)
        self.input_ports = {p.name: p for p in inputs}
        self.output_ports = {p.name: p for p in outputs}
        if len(self.input_ports) != len(inputs) or len(self.output_ports) != len(outputs):
            raise ValueError(f"component {name!r}: duplicate port names")
        self.u = {p.name: p.zeros() for p in inputs}
        self.y = {p.name: p.zeros() for p in outputs}
        self.time = 0.0
        self.n_steps = 0
        self.wall_time = 0.0

    # ------------------------------------------------------------------ public, final
    def do_step(self, t: float, dt: float) -> None:
        """Advance from ``t`` to ``t + dt`` (s) with the current inputs :attr:`u`.

        Owns time and statistics; subclasses implement :meth:`_step`.
        """
        t0 = _time.perf_counter()
        self._step(t, dt)
        self.wall_time += _time.perf_counter() - t0
        self.n_steps += 1
        self.time = t if self.feedthrough else t + dt

    def reset(self) -> None:
        """Back to the initial state; outputs become their values at time 0."""
        for k, a in self.u.items():
            p = self.input_ports.get(k)
            a[:] = 0.0 if p is None or p.dtype == "float64" else p.zeros()
        self.time = 0.0
        self.n_steps = 0
        self.wall_time = 0.0
        self._reset()

    def get_state(self) -> Any:
        """Opaque snapshot of the full state (where :attr:`supports_state`)."""
        if not self.supports_state:
            raise StateNotSupportedError(
                f"component {self.name!r} ({type(self).__name__}) cannot save its state"
            )
        return (self.time, self.n_steps, {k: v.copy() for k, v in self.y.items()}, self._get())

    def set_state(self, state: Any) -> None:
        """Restore a snapshot from :meth:`get_state`."""
        if not self.supports_state:
            raise StateNotSupportedError(
                f"component {self.name!r} ({type(self).__name__}) cannot restore a state"
            )
        self.time, self.n_steps, ys, inner = state
        for k, v in ys.items():
            self.y[k][:] = v
        self._set(inner)

    def close(self) -> None:  # noqa: B027 - optional hook, empty by design
        """Release external resources (FMU instances, files)."""

    # ------------------------------------------------------------------ hooks
    def _step(self, t: float, dt: float) -> None:
        raise NotImplementedError(f"{type(self).__name__} must implement _step(t, dt)")

    def _reset(self) -> None:  # noqa: B027 - optional hook
        """Reset internal state and set outputs at time 0 (override)."""

    def _get(self) -> Any:
        return None

    def _set(self, inner: Any) -> None:
        pass

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r}, step={self.step})"


def check_component(c: Component, n_steps: int = 3, seed: int = 0) -> None:
    """Check that ``c`` follows the component contract; raise listing every violation.

    Runs ``n_steps`` steps with random inputs (from ``seed``), checks output shapes and
    finiteness, time bookkeeping, that :meth:`Component.reset` reproduces the run bit for
    bit, and, where supported, that a restored state reproduces the continuation.

    Raises
    ------
    ComponentContractError
        With one line per problem found.
    """
    problems: list[str] = []
    rng = np.random.default_rng(seed)
    inputs = [
        {k: _random(c.input_ports.get(k), v, rng) for k, v in c.u.items()} for _ in range(n_steps)
    ]

    def run(start: int = 0) -> list[dict[str, np.ndarray]]:
        outs = []
        for k in range(start, n_steps):
            for name, val in inputs[k].items():
                c.u[name][:] = val
            c.do_step(k * c.step, c.step)
            outs.append({n: v.copy() for n, v in c.y.items()})
        return outs

    for name, p in c.output_ports.items():
        if c.y.get(name) is None or c.y[name].shape != (p.shape,):
            problems.append(f"output {name!r}: array missing or shape != ({p.shape},)")
    for name, p in c.input_ports.items():
        if c.u.get(name) is None or c.u[name].shape != (p.shape,):
            problems.append(f"input {name!r}: array missing or shape != ({p.shape},)")
    if problems:
        raise ComponentContractError(_message(c, problems))
    c.reset()
    y0 = {n: v.copy() for n, v in c.y.items()}
    first = run()
    expected_time = (n_steps - 1) * c.step if c.feedthrough else n_steps * c.step
    if c.n_steps != n_steps:
        problems.append(f"n_steps is {c.n_steps} after {n_steps} steps")
    if not np.isclose(c.time, expected_time):
        problems.append(f"time is {c.time} s after {n_steps} steps, expected {expected_time}")
    for k, outs in enumerate(first):
        for n, v in outs.items():
            if v.shape != (c.output_ports[n].shape,):
                problems.append(f"step {k}: output {n!r} changed shape to {v.shape}")
            elif v.dtype != object and not np.all(np.isfinite(v)):
                problems.append(f"step {k}: output {n!r} not finite: {v}")
    c.reset()
    if any(not np.array_equal(y0[n], c.y[n]) for n in y0):
        problems.append("reset() does not restore the time-0 outputs")
    again = run()
    if not _same(first, again):
        problems.append("a run after reset() differs from the first run (not deterministic)")
    if c.supports_state and n_steps >= 2:
        c.reset()
        run_part = inputs[:1]
        for name, val in run_part[0].items():
            c.u[name][:] = val
        c.do_step(0.0, c.step)
        snap = c.get_state()
        cont = run(1)
        c.set_state(snap)
        cont2 = run(1)
        if not _same(cont, cont2):
            problems.append("set_state(get_state()) does not reproduce the continuation")
    c.reset()
    if problems:
        raise ComponentContractError(_message(c, problems))


def _random(port: Port | None, value: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Random test input of a port's type (floats in [-0.5, 0.5) for numeric ports)."""
    dtype = port.dtype if port is not None else "float64"
    if dtype in ("str", "bytes"):
        words = [f"in{int(k)}" for k in rng.integers(0, 1000, value.shape)]
        return np.array(words if dtype == "str" else [w.encode() for w in words], dtype=object)
    if dtype == "bool":
        return rng.random(value.shape) < 0.5
    if dtype.startswith(("int", "uint")):
        return rng.integers(0, 100, value.shape).astype(dtype)
    return rng.uniform(-0.5, 0.5, value.shape)


def _same(a: list[dict[str, np.ndarray]], b: list[dict[str, np.ndarray]]) -> bool:
    return len(a) == len(b) and all(
        all(np.array_equal(x[n], y[n]) for n in x) for x, y in zip(a, b, strict=True)
    )


def _message(c: Component, problems: list[str]) -> str:
    lines = "\n".join(f"  - {p}" for p in problems)
    return f"component {c.name!r} ({type(c).__name__}) breaks the contract:\n{lines}"
