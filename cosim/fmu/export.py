"""Export a compiled discrete-time model (e.g. a CPG controller) as an FMI 2.0 co-simulation FMU.

The model is two CasADi functions, ``step(x, u, p, dt) -> x_next`` and
``output(x, u, p) -> y``. Their C code (``CodeGenerator``) and a small FMI 2.0
co-simulation wrapper (``wrapper.c``) are compiled with the system C compiler against the
FMI 2.0 headers that ship with FMPy, and zipped with a ``modelDescription.xml`` and the
sources (so ``fmpy compile`` can rebuild the binary). Variables: parameters (tunable, so
they can change while running), initial states (fixed parameters ``<state>_0``), inputs,
outputs, states (local) and the internal step ``dt`` (fixed). ``fmi2DoStep`` takes
``round(h / dt)`` internal steps and rejects communication steps that are not whole multiples.
"""

from __future__ import annotations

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


@dataclass(frozen=True)
class Variable:
    """One scalar FMU variable: name, start value, unit, description."""

    name: str
    start: float = 0.0
    unit: str = ""
    description: str = ""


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
    """Folder with the FMI 2.0 headers shipped by FMPy."""
    import fmpy

    folder = Path(fmpy.__file__).parent / "c-code"
    if not (folder / "fmi2Functions.h").exists():
        raise FmuError(f"FMI 2.0 headers not found in {folder} (is FMPy installed?)")
    return folder


def _csv(values: Sequence[float]) -> str:
    vals = [repr(float(v)) for v in values] or ["0.0"]
    return ", ".join(vals + ["0.0"])


def _source(model: FmuModel, guid: str) -> str:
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
    text = _WRAPPER.read_text()
    fills = {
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

    def var(name, vr, causality, variability, start=None, unit="", desc="", initial=None):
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
        rows.append(f"    <ScalarVariable {attrs}>{real}/></ScalarVariable>")
        index[name] = len(rows)

    npar, nx, nu, ny = (
        len(model.parameters),
        len(model.states),
        len(model.inputs),
        len(model.outputs),
    )
    for k, v in enumerate(model.parameters):
        var(v.name, k, "parameter", "tunable", v.start, v.unit, v.description)
    for k, v in enumerate(model.states):
        var(f"{v.name}_0", npar + k, "parameter", "fixed", v.start, v.unit, f"initial {v.name}")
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
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(model.identifier)} guid="{guid}"
  description={quoteattr(model.description)} generationTool="loco-cosim (cosim.fmu.export)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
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


def export_fmu(model: FmuModel, path: str | Path, compiler: str = "gcc") -> Path:
    """Compile ``model`` and write an FMI 2.0 co-simulation FMU to ``path`` (atomically).

    Raises
    ------
    FmuError
        Size mismatch, no compiler, or the compiler rejected the code (output included).
    """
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
        (root / "binaries" / "linux64").mkdir(parents=True)
        src = root / "sources" / src_name
        src.write_text(_source(model, guid))
        for h in ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"):
            shutil.copy(fmi_headers() / h, root / "sources" / h)
        lib = root / "binaries" / "linux64" / f"{model.identifier}.so"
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
        (root / "modelDescription.xml").write_text(_xml(model, guid, src_name))
        with loco_io.atomic_path(path) as tmp_zip, zipfile.ZipFile(
            tmp_zip, "w", zipfile.ZIP_DEFLATED
        ) as z:
            for f in sorted(root.rglob("*")):
                if f.is_file():
                    z.write(f, f.relative_to(root).as_posix())
    return path
