"""Any FMI 2.0 or 3.0 co-simulation FMU as a component, driven through FMPy.

Inputs and outputs become typed ports (:mod:`cosim.fmu.variables`): every FMI 2.0 and 3.0
value type, FMI 3.0 arrays as one port of all their elements (sizes from fixed dimensions or
structural parameters), FMI 2.0 scalars ``base[0]``, ``base[1]``, ... as one vector port
``base``. A ``.`` in a variable name becomes ``_`` in the port name. Ports carry the
variable's unit (or its declared type's). Parameters (any type, arrays as sequences;
structural parameters of FMI 3.0, set in configuration mode) are set by name at
construction and tunable ones while running.

Refused before anything is instantiated, naming the FMU and the variable: model-exchange-only
and scheduled-execution-only FMUs, FMI 1.0, clocks, unknown types, parameter values of the
wrong type or out of range. Every failing FMI call becomes an :class:`~cosim.errors.FmuError`
naming the FMU, the call, the time and the FMU's last log lines. An instance whose
initialisation failed is freed without ``terminate`` (which the FMI state machines forbid).
"""

from __future__ import annotations

import logging
import shutil
from collections import deque
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..component import Component
from ..errors import FmuError
from ..ports import Port
from .variables import PortSpec, check_value, fmi_type, group_ports, variable_size

__all__ = ["FmuComponent"]

_log = logging.getLogger(__name__)
_SETTABLE = ("parameter", "structuralParameter")


def _interface_problem(fmu: str, md) -> str:
    """Why ``md`` cannot run as a co-simulation slave, ``""`` when it can."""
    if not md.fmiVersion.startswith(("2", "3")):
        return f"FMU {fmu} is FMI {md.fmiVersion}; only FMI 2.0 and 3.0 are supported"
    if md.coSimulation is not None:
        return ""
    if getattr(md, "scheduledExecution", None) is not None:
        return (
            f"FMU {fmu} offers only scheduled execution (FMI 3.0 <ScheduledExecution>), whose "
            "model partitions are activated by clocks from a scheduler; cosim steps "
            "co-simulation FMUs only"
        )
    return (
        f"FMU {fmu} has no co-simulation interface (model exchange only); export it as "
        "co-simulation or wrap it with a solver"
    )


class FmuComponent(Component):
    """A co-simulation FMU stepping every ``step`` seconds.

    Parameters
    ----------
    name
        Component name.
    path
        The ``.fmu`` file.
    step
        Communication step (s). ``None``: the default experiment's step size, else (FMI 3.0)
        the FMU's ``fixedInternalStepSize``.
    parameters
        ``{variable name: value}`` set before initialisation: numbers, integers, booleans,
        strings or bytes by the variable's type, a sequence for an array variable.

    Raises
    ------
    FmuError
        Missing file, unreadable or unsupported FMU, bad parameter, failing FMI call.
    """

    def __init__(
        self,
        name: str,
        path: str | Path,
        step: float | None = None,
        parameters: Mapping[str, object] | None = None,
    ) -> None:
        import fmpy

        self.path = Path(path)
        self.fmu = None
        self._unzipped = None
        self._state = "none"  # none -> instantiated -> initialized (-> failed)
        label = repr(str(self.path))
        if not self.path.is_file():
            raise FmuError(f"FMU {label} does not exist")
        try:
            md = fmpy.read_model_description(str(self.path))
        except Exception as e:  # noqa: BLE001 - FMPy raises many types
            raise FmuError(f"cannot read the model description of {label}: {e}") from e
        problem = _interface_problem(label, md)
        if problem:
            raise FmuError(problem)
        self.md = md
        self.version = md.fmiVersion
        self._v3 = self.version.startswith("3")
        clocks = [v.name for v in md.modelVariables if v.type == "Clock"]
        if clocks:
            raise FmuError(
                f"FMU {label}: variable {clocks[0]!r} is a Clock; FMI 3.0 clocks (event mode, "
                f"clocked partitions) are not supported ({len(clocks)} clock variable(s))"
            )
        step = self._default_step(label, md) if step is None else step
        by_name = {v.name: v for v in md.modelVariables}
        params = dict(parameters or {})
        unknown = [k for k in params if k not in by_name]
        if unknown:
            raise FmuError(
                f"FMU {label} has no variable(s) {unknown}; parameters: "
                f"{sorted(v.name for v in md.modelVariables if v.causality in _SETTABLE)}"
            )
        structural = {k: params[k] for k in params if by_name[k].causality == "structuralParameter"}
        # typed, size-checked parameter values: [(variable, accessor, values)]
        self._structural = []
        self._params = []
        for k, value in params.items():
            v = by_name[k]
            if v.causality not in _SETTABLE:
                hint = "; write it to the input port instead" if v.causality == "input" else ""
                raise FmuError(
                    f"FMU {label}: variable {k!r} has causality {v.causality!r}; only "
                    f"parameters and structural parameters can be set{hint}"
                )
            t = fmi_type(label, self.version, v)
            vals = check_value(label, v, t, value, variable_size(label, v, structural))
            (self._structural if k in structural else self._params).append((v, t.accessor, vals))
        self.parameters = params
        specs = {}
        for causality in ("input", "output"):
            vs = [v for v in md.modelVariables if v.causality == causality]
            specs[causality] = group_ports(label, self.version, vs, structural)
        ports = {c: [self._port(label, s) for s in specs[c]] for c in specs}
        super().__init__(name, step, ports["input"], ports["output"])
        self._in = [
            (self.u[p.name], s) for p, s in zip(ports["input"], specs["input"], strict=True)
        ]
        self._out = [
            (self.y[p.name], s) for p, s in zip(ports["output"], specs["output"], strict=True)
        ]
        self._in_batches, self._out_batches = _batches(self._in), _batches(self._out)
        self._by_name = by_name
        self.supports_state = bool(md.coSimulation.canGetAndSetFMUstate)
        self._messages: deque[str] = deque(maxlen=8)
        self._unzipped = fmpy.extract(str(self.path))
        try:
            self._instantiate(name)
            self._reset()
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ construction
    @staticmethod
    def _default_step(label: str, md) -> float:
        de = md.defaultExperiment
        if de is not None and de.stepSize:
            return float(de.stepSize)
        fixed = getattr(md.coSimulation, "fixedInternalStepSize", None)
        if fixed:
            return float(fixed)
        raise FmuError(
            f"FMU {label} gives no default step size (no DefaultExperiment stepSize"
            f"{', no fixedInternalStepSize' if md.fmiVersion.startswith('3') else ''}); "
            "pass step=..."
        )

    @staticmethod
    def _port(label: str, s: PortSpec) -> Port:
        name = s.name.replace(".", "_")
        try:
            return Port(name, s.size, s.unit, s.description, s.dtype)
        except ValueError as e:
            raise FmuError(f"FMU {label}: variable {s.name!r} cannot be a port: {e}") from None

    def _logger(self, status: int, message: bytes | str | None) -> None:
        text = message.decode("utf-8", "replace") if isinstance(message, bytes) else message
        label = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"][status % 6]
        self._messages.append(f"[{label}] {text}")
        # warnings go to the log; errors are part of the FmuError raised for the failing call
        _log.log(logging.WARNING if status == 1 else logging.DEBUG, "FMU %s: %s", self.name, text)

    def _instantiate(self, name: str) -> None:
        import fmpy.fmi2
        import fmpy.fmi3

        md = self.md
        ident = md.coSimulation.modelIdentifier
        if self._v3:
            self.fmu = fmpy.fmi3.FMU3Slave(
                guid=md.instantiationToken,
                unzipDirectory=self._unzipped,
                modelIdentifier=ident,
                instanceName=name,
            )
            # keep the callback alive with the component (FMPy keeps a reference too)
            self._log_cb = lambda env, status, cat, msg: self._logger(status, msg)
            self._call("instantiate", self.fmu.instantiate, False, False, False, False,
                       self._log_cb)  # fmt: skip
        else:
            from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(
                lambda env, inst, status, cat, msg: self._logger(status, msg)
            )
            cb.allocateMemory = fmpy.fmi2.defaultCallbacks.allocateMemory
            cb.freeMemory = fmpy.fmi2.defaultCallbacks.freeMemory
            try:
                from ctypes import byref

                from fmpy.logging import addLoggerProxy

                addLoggerProxy(byref(cb))
            except Exception:  # noqa: BLE001, S110 - unformatted messages are still logged
                pass
            self._callbacks = cb
            self.fmu = fmpy.fmi2.FMU2Slave(
                guid=md.guid,
                unzipDirectory=self._unzipped,
                modelIdentifier=ident,
                instanceName=name,
            )
            self._call("instantiate", self.fmu.instantiate, False, cb)
        self._state = "instantiated"

    # ------------------------------------------------------------------ FMI calls
    def _call(self, what: str, fn, *args):
        try:
            return fn(*args)
        except FmuError:
            raise
        except Exception as e:  # noqa: BLE001 - FMPy raises FMICallException and others
            raise self._error(what, e) from e

    def _error(self, what: str, e: Exception) -> FmuError:
        if self._state == "initialized":
            self._state = "failed"
        log = "; FMU log: " + " | ".join(self._messages) if self._messages else ""
        return FmuError(
            f"FMU {self.name!r} ({self.path.name}): {what} failed at t = {self.time} s: {e}{log}"
        )

    def _get_values(self, spec: PortSpec) -> list:
        fn = getattr(self.fmu, f"get{spec.accessor}")
        what = f"get {spec.name} ({spec.fmi_type})"
        if self._v3:
            return self._call(what, fn, list(spec.refs), spec.size)
        return _decoded(spec.dtype, self._call(what, fn, list(spec.refs)))

    def _set_values(self, what: str, accessor: str, refs: list[int], values: list) -> None:
        self._call(what, getattr(self.fmu, f"set{accessor}"), refs, values)

    # ------------------------------------------------------------------ life cycle
    def _reset(self) -> None:
        f = self.fmu
        for arr, spec in self._in:  # inputs start at the FMU's start values
            arr[:] = spec.start
        if self._state in ("initialized", "failed"):
            self._call("reset", f.reset)
            self._state = "instantiated"
        if self._structural:
            self._call("enterConfigurationMode", f.enterConfigurationMode)
            for v, acc, vals in self._structural:
                what = f"set structural parameter {v.name}"
                self._set_values(what, acc, [v.valueReference], vals)
            self._call("exitConfigurationMode", f.exitConfigurationMode)
        if self._v3:
            self._call("enterInitializationMode", f.enterInitializationMode, None, 0.0, None)
        else:
            self._call("setupExperiment", f.setupExperiment, None, 0.0)
            self._call("enterInitializationMode", f.enterInitializationMode)
        for v, acc, vals in self._params:
            self._set_values(f"set parameter {v.name}", acc, [v.valueReference], vals)
        self._call("exitInitializationMode", f.exitInitializationMode)
        self._state = "initialized"
        self._read()

    def set_parameters(self, params: Mapping[str, object]) -> None:
        """Change tunable parameters while running (typed and checked like at construction)."""
        label = repr(str(self.path))
        todo = []
        for k, value in params.items():
            v = self._by_name.get(k)
            if v is not None and v.causality == "structuralParameter":
                raise FmuError(
                    f"FMU {label}: {k!r} is a structural parameter (it sizes arrays); pass it "
                    "at construction instead"
                )
            if v is None or v.causality != "parameter":
                raise FmuError(f"FMU {label} has no parameter {k!r}")
            if v.variability != "tunable":
                raise FmuError(
                    f"FMU {label}: parameter {k!r} is {v.variability}, not tunable; pass it "
                    "at construction instead"
                )
            t = fmi_type(label, self.version, v)
            size = variable_size(label, v, self.parameters)
            todo.append((v, t.accessor, check_value(label, v, t, value, size)))
        for v, acc, vals in todo:
            self._set_values(f"set parameter {v.name}", acc, [v.valueReference], vals)

    def _read(self) -> None:
        # one FMI call per value type; on failure, port by port to name the variable
        for acc, refs, size, group in self._out_batches:
            try:
                fn = getattr(self.fmu, f"get{acc}")
                vals = fn(refs, size) if self._v3 else fn(refs)
            except Exception as e:  # noqa: BLE001 - redone port by port to name the variable
                for arr, spec in group:
                    arr[:] = self._get_values(spec)
                raise self._error(f"get outputs ({acc})", e) from e
            if not self._v3:
                vals = _decoded(group[0][1].dtype, vals)
            off = 0
            for arr, spec in group:
                arr[:] = vals[off : off + spec.size]
                off += spec.size

    def _step(self, t: float, dt: float) -> None:
        for acc, refs, _size, group in self._in_batches:
            vals = [x for arr, spec in group for x in _plain(spec.dtype, arr)]
            try:
                getattr(self.fmu, f"set{acc}")(refs, vals)
            except Exception as e:  # noqa: BLE001 - redone port by port to name the variable
                for arr, spec in group:
                    what = f"set input {spec.name} ({spec.fmi_type})"
                    self._set_values(what, spec.accessor, list(spec.refs), _plain(spec.dtype, arr))
                raise self._error(f"set inputs ({acc})", e) from e
        res = self._call("doStep", self.fmu.doStep, t, dt)
        if self._v3 and res[1]:
            self._state = "failed"
            raise FmuError(
                f"FMU {self.name!r} ({self.path.name}) asked to terminate the simulation at "
                f"t = {t + dt} s"
            )
        self._read()

    def _get(self):
        return self._call("getFMUstate", self.fmu.getFMUState)

    def _set(self, inner) -> None:
        self._call("setFMUstate", self.fmu.setFMUState, inner)

    def close(self) -> None:
        """Terminate (when initialised) and free the FMU instance, delete the extracted files."""
        f, self.fmu = getattr(self, "fmu", None), None
        if f is not None:
            try:
                if self._state == "initialized":
                    f.terminate()
            except Exception:  # noqa: BLE001, S110 - closing a failed FMU must not raise
                pass
            try:
                if self._state != "none":
                    f.freeInstance()
            except Exception:  # noqa: BLE001, S110
                pass
        self._state = "none"
        if getattr(self, "_unzipped", None):
            shutil.rmtree(self._unzipped, ignore_errors=True)
            self._unzipped = None

    def __del__(self) -> None:
        self.close()


def _batches(items: list[tuple[np.ndarray, PortSpec]]) -> list:
    """Ports grouped by FMI accessor: ``[(accessor, refs, n values, [(array, spec)])]``."""
    groups: dict[str, list[tuple[np.ndarray, PortSpec]]] = {}
    for arr, spec in items:
        groups.setdefault(spec.accessor, []).append((arr, spec))
    return [
        (acc, [r for _a, s in g for r in s.refs], sum(s.size for _a, s in g), g)
        for acc, g in groups.items()
    ]


def _plain(dtype: str, arr: np.ndarray) -> list:
    """Port values as the Python values FMPy's setters take."""
    if dtype == "str":
        return [str(x) for x in arr]
    if dtype == "bytes":
        return [bytes(x) for x in arr]
    return arr.tolist()


def _decoded(dtype: str, vals: list) -> list:
    """FMPy's FMI 2.0 ``getString`` returns undecoded bytes."""
    if dtype != "str":
        return vals
    return [b.decode("utf-8") if isinstance(b, bytes) else (b or "") for b in vals]
