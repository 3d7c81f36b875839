"""FMU variables as typed ports: the FMI type table, array sizes and port grouping.

Every FMI 2.0 type (Real, Integer, Boolean, String, Enumeration) and every FMI 3.0 type
(Float32/64, Int8-64, UInt8-64, Boolean, String, Binary, Enumeration) maps to one
:data:`cosim.ports.DTYPES` value type and the FMPy getter/setter pair that moves it. An
FMI 3.0 array variable is one port with as many values as its elements (the product of its
dimensions, fixed or given by structural parameters); FMI 2.0 scalars named ``base[0]``,
``base[1]``, ... (contiguous from 0, one type) are gathered into one vector port ``base``.
"""

from __future__ import annotations

import math
import re
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import FmuError

__all__ = [
    "FMI_TYPES",
    "FmiType",
    "PortSpec",
    "check_value",
    "group_ports",
    "start_values",
    "variable_size",
]


@dataclass(frozen=True)
class FmiType:
    """How one FMI type is carried: port dtype, FMPy accessor suffix, integer range."""

    dtype: str
    accessor: str
    lo: int | None = None
    hi: int | None = None


def _int(bits: int, signed: bool, accessor: str) -> FmiType:
    lo, hi = (-(2 ** (bits - 1)), 2 ** (bits - 1) - 1) if signed else (0, 2**bits - 1)
    return FmiType(f"{'' if signed else 'u'}int{bits}", accessor, lo, hi)


#: ``{fmi version major: {type name: FmiType}}``; Clock is refused, never mapped.
FMI_TYPES: dict[str, dict[str, FmiType]] = {
    "2": {
        "Real": FmiType("float64", "Real"),
        "Integer": _int(32, True, "Integer"),
        "Enumeration": _int(32, True, "Integer"),
        "Boolean": FmiType("bool", "Boolean"),
        "String": FmiType("str", "String"),
    },
    "3": {
        "Float64": FmiType("float64", "Float64"),
        "Float32": FmiType("float32", "Float32"),
        **{
            f"{'' if s else 'U'}Int{b}": _int(b, s, f"{'' if s else 'U'}Int{b}")
            for b in (8, 16, 32, 64)
            for s in (True, False)
        },
        "Boolean": FmiType("bool", "Boolean"),
        "String": FmiType("str", "String"),
        "Binary": FmiType("bytes", "Binary"),
        "Enumeration": _int(64, True, "Int64"),
    },
}

_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


def fmi_type(fmu: str, version: str, v) -> FmiType:
    """The :class:`FmiType` of variable ``v`` or an :class:`FmuError` naming it."""
    table = FMI_TYPES[version[0]]
    if v.type not in table:
        raise FmuError(
            f"FMU {fmu}: variable {v.name!r} has type {v.type}, which cannot be a port "
            f"(supported FMI {version} types: {', '.join(table)})"
        )
    return table[v.type]


def variable_size(fmu: str, v, structural: Mapping[str, object]) -> int:
    """Number of values of ``v``: 1 for scalars, the product of an array's dimensions.

    A dimension is fixed (``start``) or the value of a structural parameter (or constant),
    taken from ``structural`` (``{name: value}``, user overrides) or its start value.
    """
    dims = getattr(v, "dimensions", None) or []
    n = 1
    for d in dims:
        if d.start is not None and d.valueReference is None:
            size = d.start
        else:
            src = d.variable
            if src is None:
                raise FmuError(
                    f"FMU {fmu}: array variable {v.name!r} has a dimension given by value "
                    f"reference {d.valueReference}, which names no variable"
                )
            size = structural.get(src.name, src.start)
        try:
            size = int(size)
        except (TypeError, ValueError):
            raise FmuError(
                f"FMU {fmu}: array variable {v.name!r} has dimension {size!r}, not an integer"
            ) from None
        if size < 1:
            raise FmuError(
                f"FMU {fmu}: array variable {v.name!r} has {size} elements in a dimension; a "
                "port needs at least one value (set its structural parameter to >= 1)"
            )
        n *= size
    return n


def check_value(fmu: str, v, t: FmiType, value: object, size: int) -> list:
    """``value`` (scalar or sequence) as a list of ``size`` values of ``v``'s type.

    Raises
    ------
    FmuError
        Naming the variable, its type and the offending value.
    """
    vals = (
        list(value)
        if isinstance(value, Sequence | np.ndarray) and not isinstance(value, str | bytes)
        else [value]
    )
    where = f"FMU {fmu}: variable {v.name!r} ({v.type}"
    where += f", {size} values)" if size > 1 else ")"
    if len(vals) != size:
        raise FmuError(f"{where} needs {size} value(s), got {len(vals)}: {value!r}")
    out = []
    for x in vals:
        if t.dtype == "str":
            if not isinstance(x, str):
                raise FmuError(f"{where} needs a string, got {x!r}")
        elif t.dtype == "bytes":
            if not isinstance(x, bytes | bytearray):
                raise FmuError(f"{where} needs bytes, got {x!r}")
            x = bytes(x)
        elif t.dtype == "bool":
            if not isinstance(x, bool | np.bool_) and x not in (0, 1):
                raise FmuError(f"{where} needs true/false, got {x!r}")
            x = bool(x)
        elif t.lo is not None:
            if isinstance(x, bool | np.bool_) or not isinstance(x, int | np.integer | float):
                raise FmuError(f"{where} needs an integer, got {x!r}")
            if isinstance(x, float) and not x.is_integer():
                raise FmuError(f"{where} needs an integer, got {x!r}")
            x = int(x)
            if not t.lo <= x <= t.hi:
                raise FmuError(f"{where} needs an integer in [{t.lo}, {t.hi}], got {x}")
            items = getattr(getattr(v, "declaredType", None), "items", None)
            if v.type == "Enumeration" and items:
                allowed = {int(i.value): i.name for i in items}
                if x not in allowed:
                    raise FmuError(
                        f"{where} needs one of the items "
                        f"{', '.join(f'{k} ({n})' for k, n in sorted(allowed.items()))}, got {x}"
                    )
        else:
            if isinstance(x, bool | np.bool_) or not isinstance(x, int | float | np.number):
                raise FmuError(f"{where} needs a number, got {x!r}")
            x = float(x)
            if not math.isfinite(x):
                raise FmuError(f"{where} needs a finite number, got {x}")
        out.append(x)
    return out


def start_values(v, t: FmiType, size: int) -> list:
    """The start value(s) of ``v`` as ``size`` Python values (zero-like where none fit)."""
    zero = {"str": "", "bytes": b"", "bool": False}.get(t.dtype, 0)
    raw = getattr(v, "start", None)
    if raw is None:
        return [zero] * size
    if t.dtype == "str":
        return [str(raw)] * size
    words = str(raw).split()
    if t.dtype == "bytes":
        vals = [bytes.fromhex(w) for w in words]
    elif t.dtype == "bool":
        vals = [w.lower() in ("true", "1") for w in words]
    elif t.lo is not None:
        vals = [int(w) for w in words]
    else:
        vals = [float(w) for w in words]
    if len(vals) == 1:
        return vals * size
    return vals if len(vals) == size else [zero] * size


@dataclass(frozen=True)
class PortSpec:
    """One port made of FMU variables: name, size, unit, dtype, accessor and references."""

    name: str
    size: int
    unit: str
    dtype: str
    accessor: str
    refs: tuple[int, ...]
    description: str = ""
    start: tuple = ()
    fmi_type: str = ""


def _unit(v) -> str:
    if getattr(v, "unit", None):
        return str(v.unit)
    dt = getattr(v, "declaredType", None)
    return str(getattr(dt, "unit", "") or "") if dt is not None else ""


def group_ports(
    fmu: str, version: str, variables: Sequence, structural: Mapping[str, object]
) -> list[PortSpec]:
    """Ports of ``variables`` (all inputs or all outputs), in model-description order."""
    items = []  # (name, [variables], size, FmiType)
    groups: dict[str, dict[int, object]] = defaultdict(dict)
    for v in variables:
        t = fmi_type(fmu, version, v)
        size = variable_size(fmu, v, structural)
        m = _INDEXED.match(v.name)
        if m and size == 1:
            groups[m.group(1)][int(m.group(2))] = v
        items.append((v.name, [v], size, t))
    gathered = {}
    for base, members in groups.items():
        vs = [members.get(i) for i in range(len(members))]
        same = len({(v.type, _unit(v)) for v in members.values()}) == 1
        if None not in vs and same and base not in {n for n, *_ in items}:
            gathered[base] = vs
    out, done = [], set()
    for name, vs, size, t in items:
        m = _INDEXED.match(name)
        if m and m.group(1) in gathered:
            base = m.group(1)
            if base in done:
                continue
            done.add(base)
            vs = gathered[base]
            name, size = base, len(vs)
        v0 = vs[0]
        out.append(
            PortSpec(
                name,
                size,
                _unit(v0),
                t.dtype,
                t.accessor,
                tuple(int(v.valueReference) for v in vs),
                str(getattr(v0, "description", "") or ""),
                tuple(x for v in vs for x in start_values(v, t, size // len(vs))),
                str(v0.type),
            )
        )
    return out
