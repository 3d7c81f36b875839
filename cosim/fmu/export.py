"""Export a compiled discrete-time model (e.g. a controller) as an FMI 2.0 or 3.0 co-simulation FMU.

The model is two CasADi functions, ``step(x, u, p, dt) -> x_next`` and
``output(x, u, p) -> y``. Their C code (``CodeGenerator``) and a small co-simulation wrapper
(``wrapper.c`` for FMI 2.0, ``wrapper3.c`` for FMI 3.0) are compiled with the system C
compiler against the FMI headers that ship with FMPy, and zipped with a
``modelDescription.xml`` and the sources (so ``fmpy compile`` can rebuild the binary).
Variables (all Float64): parameters (tunable, so they can change while running), initial
states (fixed parameters ``<state>_0``), inputs, outputs, states (local) and the internal
step ``dt`` (fixed). FMI 3.0 FMUs declare scalars named ``base[0]``, ``base[1]``, ...
(contiguous in one group) as one array variable ``base``. ``doStep`` takes ``round(h / dt)``
internal steps and rejects communication steps that are not whole multiples of ``dt``.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import casadi as ca

import loco_io

from ..errors import FmuError

__all__ = ["FmuModel", "Variable", "export_fmu", "fmi_headers"]

_WRAPPER = Path(__file__).with_name("wrapper.c")
_WRAPPER3 = Path(__file__).with_name("wrapper3.c")
_UNSUPPORTED3 = Path(__file__).with_name("fmi3_unsupported.h")
_HEADERS = {
    "2.0": ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
    "3.0": ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h"),
}
_PLATFORM = {"2.0": "linux64", "3.0": "x86_64-linux"}
_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")
_PART = r"[A-Za-z_][A-Za-z0-9_]*(\[\d+(,\d+)*\])?"
_STRUCTURED = re.compile(rf"^{_PART}(\.{_PART})*$")


@dataclass(frozen=True)
class Variable:
    """One scalar FMU variable: name, start value, unit, description, optional bounds.

    ``min`` / ``max`` (declared in the model description, for other tools to check) are
    given for parameters with finite bounds; ``None`` declares none.
    """

    name: str
    start: float = 0.0
    unit: str = ""
    description: str = ""
    min: float | None = None
    max: float | None = None


def _bounds(vs: Sequence[Variable]) -> str:
    """``min``/``max`` attributes shared by every variable of ``vs`` ("" where they differ)."""
    out = ""
    for key in ("min", "max"):
        vals = {getattr(v, key) for v in vs}
        if len(vals) == 1 and (x := vals.pop()) is not None and math.isfinite(x):
            out += f' {key}="{float(x)!r}"'
    return out


@dataclass(frozen=True)
class FmuModel:
    """A discrete-time model to export.

    Parameters
    ----------
    identifier
        Model identifier (a C identifier; names the binary).
    step
        ``(x, u, p, dt) -> x_next``.
    output
        ``(x, u, p) -> y``.
    parameters, states, inputs, outputs
        Variable declarations, sizes matching the functions.
    dt
        Internal step (s).
    description
        One line for the model description.
    """

    identifier: str
    step: ca.Function
    output: ca.Function
    parameters: tuple[Variable, ...]
    states: tuple[Variable, ...]
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    dt: float
    description: str = ""

    def check(self) -> None:
        """Check the sizes of the functions against the declarations."""
        problems = []
        if not self.identifier.isidentifier():
            problems.append(f"identifier {self.identifier!r} is not a C identifier")
        nx, nu, npar = len(self.states), len(self.inputs), len(self.parameters)
        want = [
            ("step", self.step, [nx, nu, npar, 1], [nx]),
            ("output", self.output, [nx, nu, npar], [len(self.outputs)]),
        ]
        for what, f, ins, outs in want:
            got_in = [f.nnz_in(i) for i in range(f.n_in())]
            got_out = [f.nnz_out(i) for i in range(f.n_out())]
            if got_in != ins or got_out != outs:
                problems.append(
                    f"{what} function has input sizes {got_in} and output sizes {got_out}, "
                    f"expected {ins} and {outs} from the declared variables"
                )
        if problems:
            raise FmuError("cannot export the FMU: " + "; ".join(problems))


def fmi_headers() -> Path:
    """Folder with the FMI 2.0 and 3.0 headers shipped by FMPy."""
    import fmpy

    folder = Path(fmpy.__file__).parent / "c-code"
    missing = [h for hs in _HEADERS.values() for h in hs if not (folder / h).exists()]
    if missing:
        raise FmuError(f"FMI headers {missing} not found in {folder} (is FMPy installed?)")
    return folder


def _csv(values: Sequence[float]) -> str:
    vals = [repr(float(v)) for v in values] or ["0.0"]
    return ", ".join(vals + ["0.0"])


def _initial_name(name: str) -> str:
    """Name of the fixed parameter holding a state's initial value: ``x_0``, ``x_0[2]``."""
    m = _INDEXED.match(name)
    return f"{m.group(1)}_0[{m.group(2)}]" if m else f"{name}_0"


def _groups(names: Sequence[str]) -> list[tuple[str, int, int]]:
    """FMI 3.0 variables of a run of scalars: ``[(name, first index, count)]``.

    Consecutive ``base[0]``, ``base[1]``, ... become one array ``base``; others stay scalars.
    """
    out: list[tuple[str, int, int]] = []
    k = 0
    while k < len(names):
        m = _INDEXED.match(names[k])
        if m and m.group(2) == "0":
            base, n = m.group(1), 1
            while k + n < len(names) and names[k + n] == f"{base}[{n}]":
                n += 1
            out.append((base, k, n))
            k += n
        else:
            out.append((names[k], k, 1))
            k += 1
    return out


def _layout(model: FmuModel) -> list[tuple[str, str, list[Variable], int]]:
    """Categories in the flat value array: ``[(kind, causality, variables, offset)]``."""
    x0 = [
        Variable(_initial_name(v.name), v.start, v.unit, f"initial {v.name}") for v in model.states
    ]
    dt = [Variable("dt", model.dt, "s", "internal step")]
    cats = [
        ("parameter", "tunable", list(model.parameters)),
        ("parameter", "fixed", x0),
        ("input", "continuous", list(model.inputs)),
        ("output", "continuous", list(model.outputs)),
        ("local", "continuous", list(model.states)),
        ("parameter", "fixed", dt),
    ]
    out, off = [], 0
    for causality, variability, vs in cats:
        out.append((causality, variability, vs, off))
        off += len(vs)
    return out


def _source(model: FmuModel, guid: str, fmi_version: str = "2.0") -> str:
    fns = []
    for suffix, f in (("step", model.step), ("out", model.output)):
        args = f.mx_in()
        fns.append(ca.Function(f"{model.identifier}_{suffix}", args, f.call(args)).expand())
    step, out = fns
    cg = ca.CodeGenerator(f"{model.identifier}.c", {"with_header": False, "casadi_real": "double"})
    cg.add(step)
    cg.add(out)
    sizes = [
        max(step.sz_arg(), out.sz_arg()),
        max(step.sz_res(), out.sz_res()),
        max(step.sz_iw(), out.sz_iw()),
        max(step.sz_w(), out.sz_w()),
    ]
    text = (_WRAPPER3 if fmi_version == "3.0" else _WRAPPER).read_text()
    offs, cnts = [], []
    for _c, _v, vs, off in _layout(model):
        for _name, first, n in _groups([v.name for v in vs]):
            offs.append(off + first)
            cnts.append(n)
    fills = {
        "NVR": len(offs),
        "VR_TIME": len(offs),
        "VR_OFF": ", ".join(map(str, offs)),
        "VR_CNT": ", ".join(map(str, cnts)),
        "UNSUPPORTED": _UNSUPPORTED3.read_text() if fmi_version == "3.0" else "",
        "NP": len(model.parameters),
        "NX": len(model.states),
        "NU": len(model.inputs),
        "NY": len(model.outputs),
        "SZ_ARG": sizes[0],
        "SZ_RES": sizes[1],
        "SZ_IW": sizes[2],
        "SZ_W": sizes[3],
        "GUID": guid,
        "DT": repr(float(model.dt)),
        "P_START": _csv([v.start for v in model.parameters]),
        "X0_START": _csv([v.start for v in model.states]),
        "STEP": step.name(),
        "OUT": out.name(),
    }
    for k, v in fills.items():
        text = text.replace(f"@{k}@", str(v))
    return cg.dump() + "\n" + text


def _xml(model: FmuModel, guid: str, source_name: str) -> str:
    rows, index = [], {}

    def var(name, vr, causality, variability, start=None, unit="", desc="", initial=None, b=""):
        attrs = (
            f'name={quoteattr(name)} valueReference="{vr}" causality="{causality}" '
            f'variability="{variability}"'
        )
        if initial:
            attrs += f' initial="{initial}"'
        if desc:
            attrs += f" description={quoteattr(desc)}"
        real = "<Real"
        if unit:
            real += f" unit={quoteattr(unit)}"
        if start is not None:
            real += f' start="{float(start)!r}"'
        real += b
        rows.append(f"    <ScalarVariable {attrs}>{real}/></ScalarVariable>")
        index[name] = len(rows)

    npar, nx, nu, ny = (
        len(model.parameters),
        len(model.states),
        len(model.inputs),
        len(model.outputs),
    )
    for k, v in enumerate(model.parameters):
        var(v.name, k, "parameter", "tunable", v.start, v.unit, v.description, b=_bounds([v]))
    for k, v in enumerate(model.states):
        var(
            _initial_name(v.name),
            npar + k,
            "parameter",
            "fixed",
            v.start,
            v.unit,
            f"initial {v.name}",
        )
    for k, v in enumerate(model.inputs):
        var(v.name, npar + nx + k, "input", "continuous", 0.0, v.unit, v.description)
    for k, v in enumerate(model.outputs):
        var(
            v.name,
            npar + nx + nu + k,
            "output",
            "continuous",
            None,
            v.unit,
            v.description,
            "calculated",
        )
    for k, v in enumerate(model.states):
        var(
            v.name,
            npar + nx + nu + ny + k,
            "local",
            "continuous",
            None,
            v.unit,
            v.description,
            "calculated",
        )
    var("dt", npar + 2 * nx + nu + ny, "parameter", "fixed", model.dt, "s", "internal step")
    outs = "\n".join(f'      <Unknown index="{index[v.name]}"/>' for v in model.outputs)
    init = outs
    units = sorted(
        {
            v.unit
            for v in (*model.parameters, *model.states, *model.inputs, *model.outputs)
            if v.unit
        }
        | {"s"}
    )
    unit_defs = "\n".join(f"    <Unit name={quoteattr(u)}/>" for u in units)
    naming = "structured" if all(_STRUCTURED.match(n) for n in index) else "flat"
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(model.identifier)} guid="{guid}"
  description={quoteattr(model.description)} generationTool="loco-cosim (cosim.fmu.export)"
  variableNamingConvention="{naming}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="{model.identifier}" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true">
    <SourceFiles>
      <File name="{source_name}"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
{unit_defs}
  </UnitDefinitions>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="{float(model.dt)!r}"/>
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{outs}
    </Outputs>
    <InitialUnknowns>
{init}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def _build_description(model: FmuModel, source_name: str) -> str:
    """FMI 3.0 ``sources/buildDescription.xml``: how to rebuild the binary from the sources."""
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="{model.identifier}">
    <SourceFileSet language="C99">
      <SourceFile name="{source_name}"/>
    </SourceFileSet>
  </BuildConfiguration>
</fmiBuildDescription>
"""


def _xml3(model: FmuModel, token: str) -> str:
    rows, outputs = [], []
    vr = 0
    for causality, variability, vs, _off in _layout(model):
        for name, first, n in _groups([v.name for v in vs]):
            group = vs[first : first + n]
            v0 = group[0]
            attrs = (
                f'name={quoteattr(name)} valueReference="{vr}" causality="{causality}" '
                f'variability="{variability}"'
            )
            if causality in ("output", "local"):
                attrs += ' initial="calculated"'
            else:
                attrs += ' start="' + " ".join(repr(float(v.start)) for v in group) + '"'
            if v0.unit:
                attrs += f" unit={quoteattr(v0.unit)}"
            attrs += _bounds(group)
            desc = v0.description if n == 1 else (v0.description.split(" of ")[0] or name)
            if desc:
                attrs += f" description={quoteattr(desc)}"
            dim = f'<Dimension start="{n}"/>' if n > 1 or _INDEXED.match(v0.name) else ""
            rows.append(
                f"    <Float64 {attrs}>{dim}</Float64>" if dim else f"    <Float64 {attrs}/>"
            )
            if causality == "output":
                outputs.append(vr)
            vr += 1
    units = sorted({v.unit for _c, _v, vs, _o in _layout(model) for v in vs if v.unit} | {"s"})
    unit_defs = "\n".join(f"    <Unit name={quoteattr(u)}/>" for u in units)
    structure = "\n".join(
        [f'    <Output valueReference="{r}"/>' for r in outputs]
        + [f'    <InitialUnknown valueReference="{r}"/>' for r in outputs]
    )
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName={quoteattr(model.identifier)}
  instantiationToken="{token}" description={quoteattr(model.description)}
  generationTool="loco-cosim (cosim.fmu.export)" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="{model.identifier}" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true" canSerializeFMUState="false"
    fixedInternalStepSize="{float(model.dt)!r}"/>
  <UnitDefinitions>
{unit_defs}
  </UnitDefinitions>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="{float(model.dt)!r}"/>
  <ModelVariables>
    <Float64 name="time" valueReference="{vr}" causality="independent"
      variability="continuous" unit="s"/>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
{structure}
  </ModelStructure>
</fmiModelDescription>
"""


def export_fmu(
    model: FmuModel, path: str | Path, compiler: str = "gcc", fmi_version: str = "2.0"
) -> Path:
    """Compile ``model`` and write an FMI 2.0 or 3.0 co-simulation FMU to ``path`` (atomically).

    Parameters
    ----------
    model
        The model (sizes checked first).
    path
        The ``.fmu`` file to write.
    compiler
        C compiler on the ``PATH``.
    fmi_version
        ``"2.0"`` or ``"3.0"``.

    Raises
    ------
    FmuError
        Unknown FMI version, size mismatch, no compiler, or the compiler rejected the code
        (output included).
    """
    if fmi_version not in _HEADERS:
        raise FmuError(f"cannot export FMI version {fmi_version!r}; choose '2.0' or '3.0'")
    model.check()
    cc = shutil.which(compiler)
    if cc is None:
        raise FmuError(f"C compiler {compiler!r} not found; install gcc or pass compiler=...")
    path = Path(path)
    guid = "{" + str(uuid.uuid4()) + "}"
    src_name = f"{model.identifier}.c"
    with tempfile.TemporaryDirectory(prefix="fmu-") as tmp:
        root = Path(tmp)
        (root / "sources").mkdir()
        (root / "binaries" / _PLATFORM[fmi_version]).mkdir(parents=True)
        src = root / "sources" / src_name
        src.write_text(_source(model, guid, fmi_version))
        for h in _HEADERS[fmi_version]:
            shutil.copy(fmi_headers() / h, root / "sources" / h)
        lib = root / "binaries" / _PLATFORM[fmi_version] / f"{model.identifier}.so"
        cmd = [
            cc,
            "-O2",
            "-shared",
            "-fPIC",
            "-I",
            str(root / "sources"),
            str(src),
            "-o",
            str(lib),
            "-lm",
        ]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise FmuError(f"compiling the FMU {model.identifier} failed:\n{proc.stderr[:3000]}")
        if fmi_version == "3.0":
            xml = _xml3(model, guid)
            (root / "sources" / "buildDescription.xml").write_text(
                _build_description(model, src_name)
            )
        else:
            xml = _xml(model, guid, src_name)
        (root / "modelDescription.xml").write_text(xml)
        with loco_io.atomic_path(path) as tmp_zip, zipfile.ZipFile(
            tmp_zip, "w", zipfile.ZIP_DEFLATED
        ) as z:
            for f in sorted(root.rglob("*")):
                if f.is_file():
                    z.write(f, f.relative_to(root).as_posix())
    return path
