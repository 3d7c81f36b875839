"""Any FMI 2.0 or 3.0 co-simulation FMU as a component, driven through FMPy.

Scalar variables named ``base[0]``, ``base[1]``, ... (contiguous from 0) become one vector
port ``base``; other variables become ports of size 1. Ports carry the variable's unit (or
its declared type's unit). Parameters can be set by name at construction and while running.
All FMI calls go through FMPy's slave classes, which turn every non-OK status into an
exception; they are re-raised as :class:`~cosim.errors.FmuError` naming the FMU and time.
"""

from __future__ import annotations

import re
import shutil
from collections import defaultdict
from collections.abc import Mapping
from pathlib import Path

from ..component import Component
from ..errors import FmuError
from ..ports import Port

__all__ = ["FmuComponent"]

_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


def _unit(v) -> str:
    if getattr(v, "unit", None):
        return str(v.unit)
    dt = getattr(v, "declaredType", None)
    return str(getattr(dt, "unit", "") or "") if dt is not None else ""


def _group(variables) -> list[tuple[str, list, str]]:
    """``[(port name, [variables in order], unit)]`` grouping ``base[i]`` names."""
    groups: dict[str, dict[int, object]] = defaultdict(dict)
    singles = []
    for v in variables:
        m = _INDEXED.match(v.name)
        if m:
            groups[m.group(1)][int(m.group(2))] = v
        else:
            singles.append(v)
    out = []
    for base, members in groups.items():
        if sorted(members) == list(range(len(members))):
            vs = [members[i] for i in range(len(members))]
            out.append((base, vs, _unit(vs[0])))
        else:  # not contiguous: keep them scalar
            singles.extend(members.values())
    out += [(v.name, [v], _unit(v)) for v in singles]
    return out


class FmuComponent(Component):
    """A co-simulation FMU stepping every ``step`` seconds.

    Parameters
    ----------
    name
        Component name.
    path
        The ``.fmu`` file.
    step
        Communication step (s), ``None``: the FMU's default experiment step size.
    parameters
        ``{variable name: value}`` set before initialisation.
    """

    def __init__(
        self,
        name: str,
        path: str | Path,
        step: float | None = None,
        parameters: Mapping[str, float] | None = None,
    ) -> None:
        import fmpy

        self.path = Path(path)
        if not self.path.is_file():
            raise FmuError(f"FMU {str(self.path)!r} does not exist")
        try:
            md = fmpy.read_model_description(str(self.path))
        except Exception as e:  # noqa: BLE001 - FMPy raises many types
            raise FmuError(f"cannot read the model description of {str(self.path)!r}: {e}") from e
        if md.coSimulation is None:
            raise FmuError(
                f"FMU {str(self.path)!r} has no co-simulation interface (model exchange only); "
                "export it as co-simulation or wrap it with a solver"
            )
        if step is None:
            de = md.defaultExperiment
            step = float(de.stepSize) if de is not None and de.stepSize else None
            if step is None:
                raise FmuError(f"FMU {str(self.path)!r} gives no default step size; pass step=...")
        self.md = md
        self.version = md.fmiVersion
        by_name = {v.name: v for v in md.modelVariables}
        ins = _group([v for v in md.modelVariables if v.causality == "input"])
        outs = _group([v for v in md.modelVariables if v.causality == "output"])
        super().__init__(
            name,
            step,
            [Port(n, len(vs), u) for n, vs, u in ins],
            [Port(n, len(vs), u) for n, vs, u in outs],
        )
        self._in = [(self.u[n], [v.valueReference for v in vs]) for n, vs, _u in ins]
        self._out = [(self.y[n], [v.valueReference for v in vs]) for n, vs, _u in outs]
        self.parameters = dict(parameters or {})
        unknown = [k for k in self.parameters if k not in by_name]
        if unknown:
            raise FmuError(
                f"FMU {str(self.path)!r} has no variable(s) {unknown}; parameters: "
                f"{sorted(v.name for v in md.modelVariables if v.causality == 'parameter')}"
            )
        self._vr = {v.name: v.valueReference for v in md.modelVariables}
        self.supports_state = bool(md.coSimulation.canGetAndSetFMUstate)
        self._unzipped = fmpy.extract(str(self.path))
        cls = fmpy.fmi3.FMU3Slave if self.version.startswith("3") else fmpy.fmi2.FMU2Slave
        self.fmu = cls(
            guid=md.guid if not self.version.startswith("3") else md.instantiationToken,
            unzipDirectory=self._unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self._started = False
        self._reset()

    def _call(self, what: str, fn, *args):
        try:
            return fn(*args)
        except Exception as e:  # noqa: BLE001 - FMPy raises FMICallException and others
            raise FmuError(
                f"FMU {self.name!r} ({self.path.name}): {what} failed at t = {self.time} s: {e}"
            ) from e

    def _reset(self) -> None:
        f = self.fmu
        if self._started:
            self._call("reset", f.reset)
        if self.version.startswith("3"):
            self._call("enterInitializationMode", f.enterInitializationMode, None, 0.0, None)
        else:
            self._call("setupExperiment", f.setupExperiment, None, 0.0)
            self._call("enterInitializationMode", f.enterInitializationMode)
        self._set_params(self.parameters)
        self._call("exitInitializationMode", f.exitInitializationMode)
        self._started = True
        self._read()

    def _set_params(self, params: Mapping[str, float]) -> None:
        if params:
            setter = self.fmu.setFloat64 if self.version.startswith("3") else self.fmu.setReal
            self._call(
                "set parameters",
                setter,
                [self._vr[k] for k in params],
                [float(v) for v in params.values()],
            )

    def set_parameters(self, params: Mapping[str, float]) -> None:
        """Change (tunable) parameters while running."""
        self._set_params(params)

    def _read(self) -> None:
        get = self.fmu.getFloat64 if self.version.startswith("3") else self.fmu.getReal
        for arr, vrs in self._out:
            arr[:] = self._call("get outputs", get, vrs)

    def _step(self, t: float, dt: float) -> None:
        put = self.fmu.setFloat64 if self.version.startswith("3") else self.fmu.setReal
        for arr, vrs in self._in:
            self._call("set inputs", put, vrs, arr.tolist())
        self._call("doStep", self.fmu.doStep, t, dt)
        self._read()

    def _get(self):
        return self._call("getFMUstate", self.fmu.getFMUState)

    def _set(self, inner) -> None:
        self._call("setFMUstate", self.fmu.setFMUState, inner)

    def close(self) -> None:
        """Terminate and free the FMU instance, delete the extracted files."""
        if getattr(self, "fmu", None) is not None:
            try:
                self.fmu.terminate()
                self.fmu.freeInstance()
            except Exception:  # noqa: BLE001, S110 - closing a failed FMU must not raise
                pass
            self.fmu = None
            shutil.rmtree(self._unzipped, ignore_errors=True)

    def __del__(self) -> None:
        self.close()
