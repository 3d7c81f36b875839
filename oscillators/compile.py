"""Compile CasADi functions to C, build them with the system compiler and cache the result.

The one path into compiled C for the whole toolkit: every controller goes through
:func:`compile_function`. The generated C source (``CodeGenerator.dump()``) together with the
compiler, its flags and the CasADi version is hashed; the shared library is stored under that
hash in the cache folder, so a second run with the same expression loads in milliseconds.
Libraries are compiled to a temporary file and moved into place with :func:`os.replace`, so
parallel workers never load a half-written file.

The cache folder is ``$LOCO_COSIM_CACHE`` if set, else ``~/.cache/loco-cosim/casadi``.
"""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import casadi as ca
import numpy as np

import loco_io

from .errors import CompilationError, CompilerNotFoundError

__all__ = [
    "BufferedCall",
    "CompileOptions",
    "cache_dir",
    "compile_function",
    "compile_loop",
    "compile_source",
    "find_compiler",
    "generated_source",
    "compiler_or_none",
    "library_path",
    "native_target",
]

_COMPILERS = ("gcc", "cc", "clang")


@dataclass(frozen=True)
class CompileOptions:
    """How a CasADi function is turned into machine code.

    Parameters
    ----------
    compiler
        Compiler executable; ``None`` looks at ``$CC`` then ``gcc``, ``cc``, ``clang``.
    flags
        Optimisation and code-generation flags passed to the compiler.
        ``-fno-semantic-interposition`` lets gcc inline CasADi's helper functions
        (``casadi_fmax``, ``casadi_copy``, ...) inside the shared library instead of calling
        them through the PLT (measured ~1.2x on the 5-oscillator chain, 1.3-1.8x on controller
        population blocks). ``-ffp-contract=off`` keeps gcc from fusing ``a * b + c`` into
        one FMA instruction where the hardware has it (gcc's default in GNU C): the result
        then follows the generated C to the last bit, on every x86-64 whether it has FMA or
        not, and the population kernels (:mod:`oscillators.population`) reproduce the
        scalar path exactly.
    fallback
        ``"error"`` (default) raises :class:`CompilerNotFoundError` when no compiler exists;
        ``"vm"`` returns the function to run in CasADi's virtual machine instead. The
        fallback is only taken when asked for.
    cache
        Folder of the library cache; ``None`` uses :func:`cache_dir`.
    """

    compiler: str | None = None
    flags: tuple[str, ...] = (
        "-O3",
        "-march=native",
        "-fno-math-errno",
        "-fno-semantic-interposition",
        "-ffp-contract=off",
    )
    fallback: str = "error"
    cache: Path | None = None
    extra_link: tuple[str, ...] = field(default=("-lm",))

    def __post_init__(self) -> None:
        if self.fallback not in ("error", "vm"):
            raise ValueError(
                f"CompileOptions.fallback must be 'error' or 'vm', got {self.fallback!r}"
            )


def cache_dir(options: CompileOptions | None = None) -> Path:
    """Folder holding compiled libraries (created if missing)."""
    if options is not None and options.cache is not None:
        path = Path(options.cache)
    elif os.environ.get("LOCO_COSIM_CACHE"):
        path = Path(os.environ["LOCO_COSIM_CACHE"])
    else:
        path = Path.home() / ".cache" / "loco-cosim" / "casadi"
    path.mkdir(parents=True, exist_ok=True)
    return path


def find_compiler(preferred: str | None = None) -> str | None:
    """Return the path of a usable C compiler, or ``None`` when there is none."""
    candidates = [preferred] if preferred else [os.environ.get("CC"), *_COMPILERS]
    for name in candidates:
        if name and (path := shutil.which(name)):
            return path
    return None


def _source(f: ca.Function) -> str:
    cg = ca.CodeGenerator(f"{f.name()}.c", {"with_header": False, "casadi_real": "double"})
    cg.add(f)
    return cg.dump()


def compile_function(f: ca.Function, options: CompileOptions | None = None) -> ca.Function:
    """Generate C for ``f``, compile it (or reuse the cache) and load it back.

    Parameters
    ----------
    f
        Any CasADi function (SX or MX based, mapped, accumulated, ...).
    options
        Compiler and cache settings; defaults to :class:`CompileOptions()`.

    Returns
    -------
    casadi.Function
        An ``external`` function with the same name and signature as ``f``, evaluated in
        the compiled library; or ``f`` itself under ``fallback="vm"`` without a compiler.

    Raises
    ------
    CompilerNotFoundError
        No compiler found and ``fallback`` is ``"error"``.
    CompilationError
        The compiler rejected the generated code (its output is in the message).
    """
    options = options or CompileOptions()
    compiler = _compiler_or_none(options)
    if compiler is None:
        return f
    return _load(f.name(), _source(f), compiler, options)


def generated_source(f: ca.Function) -> str:
    """The C source :func:`compile_function` builds for ``f`` (CasADi's code generator).

    With :func:`compile_source` it carries a compiled function to another machine: the source
    travels, the library is rebuilt (or found in that machine's cache) there.
    """
    return _source(f)


def compile_source(name: str, source: str, options: CompileOptions | None = None) -> ca.Function:
    """Build (or load from the cache) the library of ``source`` and load function ``name``.

    ``source`` is C from :func:`generated_source` (or :func:`compile_function`'s generator);
    the cache key is the same as :func:`compile_function`'s, so a library built either way is
    found by both. Raises :class:`CompilerNotFoundError` without a compiler (no VM fallback:
    C source cannot run in CasADi's virtual machine).
    """
    options = options or CompileOptions()
    compiler = find_compiler(options.compiler)
    if compiler is None:
        _compiler_or_none(replace(options, fallback="error"))
    return _load(name, source, compiler, options)


def compile_loop(
    step: ca.Function,
    n: int,
    name: str,
    per_step: tuple[int, ...] = (),
    options: CompileOptions | None = None,
) -> ca.Function:
    """Compile ``n`` repetitions of ``step`` as one C loop (what ``mapaccum`` computes).

    ``step`` maps ``(x, u_1, ..., u_k) -> (x_next, y_1, ..., y_m)``. The returned function
    maps ``(x0, U_1, ..., U_k) -> (x_end, Y_1, ..., Y_m)``: the inputs listed in
    ``per_step`` take one column per step (shape ``(nnz, n)``), the others are shared by all
    steps; ``Y_j`` has column ``i`` = ``y_j`` of step ``i``. CasADi's nested ``mapaccum``
    copies the state, every shared input and every output at each nesting level and step,
    and calls the step out of line. Here the code generator's step is inlined into a plain C
    loop that swaps two state buffers and writes outputs in place, so gcc also hoists the
    loads of shared inputs: the 5-oscillator chain ran ~1.5-2x faster (1.3-1.8x the
    hand-written C loop of ``benchmarks/bench_cpg.py``), the 1,000-ring compiled in ~1 s
    instead of ~3.5 s.

    Parameters
    ----------
    step
        The one-step function (SX or MX). Its first input and output are the state.
    n
        Steps per call (>= 1).
    name
        Name of the compiled function.
    per_step
        Indices (>= 1) of the inputs that change from step to step.
    options
        Compiler and cache settings. Under ``fallback="vm"`` without a compiler, the
        equivalent ``mapaccum`` expression is returned, uncompiled.

    Returns
    -------
    casadi.Function
    """
    options = options or CompileOptions()
    n_in = step.n_in()
    if n < 1 or step.nnz_in(0) != step.nnz_out(0) or not all(0 < i < n_in for i in per_step):
        raise CompilationError(
            f"compile_loop({name!r}): needs n >= 1 (got {n}), a state of the same size in "
            f"input 0 and output 0 (got {step.nnz_in(0)} and {step.nnz_out(0)}) and per-step "
            f"input indices in 1..{n_in - 1} (got {per_step})"
        )
    compiler = _compiler_or_none(options)
    if compiler is None:
        return _mapaccum_loop(step, n, name, per_step)
    ins = step.sx_in() if step.is_a("SXFunction") else step.mx_in()
    one = ca.Function(f"{name}_step", ins, step.call(ins), step.name_in(), step.name_out())
    step_src = _source(one)
    # Let gcc inline the step into the loop (and hoist the loads of shared inputs out of it):
    # the step is the code generator's first function, ``casadi_f0``.
    head = "static int casadi_f0("
    if head not in step_src:  # pragma: no cover - a CasADi code generator we do not know
        raise CompilationError(
            f"compile_loop({name!r}): CasADi {ca.__version__} generated no '{head}'; "
            "use compile_function on a mapaccum instead"
        )
    step_src = step_src.replace(
        head, "static inline __attribute__((always_inline)) int casadi_f0(", 1
    )
    src = step_src + _loop_source(one, n, name, per_step)
    return _load(name, src, compiler, options)


def _mapaccum_loop(step: ca.Function, n: int, name: str, per_step: tuple[int, ...]):
    acc = step.mapaccum(f"{name}_acc", n, [0], [0])
    ins = [
        ca.MX.sym(f"i{i}", step.size1_in(i), step.size2_in(i) * (n if i in per_step else 1))
        for i in range(step.n_in())
    ]
    args = [a if (i == 0 or i in per_step) else ca.repmat(a, 1, n) for i, a in enumerate(ins)]
    outs = acc(*args)
    outs = [outs] if isinstance(outs, ca.MX) else list(outs)
    return ca.Function(name, ins, [outs[0][:, -1], *outs[1:]])


def _loop_source(one: ca.Function, n: int, name: str, per_step: tuple[int, ...]) -> str:
    """C of the loop over the generated ``<name>_step`` with CasADi's external interface."""
    n_in, n_out, nx = one.n_in(), one.n_out(), one.nnz_in(0)
    sp_in = [(one.nnz_in(i), n if i in per_step else 1) for i in range(n_in)]
    sp_out = [(nx, 1)] + [(one.nnz_out(j), n) for j in range(1, n_out)]
    st = f"{name}_step"
    lines = [f"/* {name}: {n} steps of {st} in one loop (loco-cosim compile_loop) */"]
    for tag, sps in (("in", sp_in), ("out", sp_out)):
        for i, (r, c) in enumerate(sps):
            lines.append(f"static const casadi_int {name}_s{tag}{i}[3] = {{{r}, {c}, 1}};")
    set_args = "\n".join(
        f"    sarg[{i}] = arg[{i}] ? arg[{i}] + k * {one.nnz_in(i)} : 0;"
        if i in per_step
        else f"    sarg[{i}] = arg[{i}];"
        for i in range(1, n_in)
    )
    set_res = "\n".join(
        f"    sres[{j}] = res[{j}] ? res[{j}] + k * {one.nnz_out(j)} : 0;" for j in range(1, n_out)
    )
    names_in = " ".join(f'case {i}: return "{one.name_in(i)}";' for i in range(n_in))
    names_out = " ".join(f'case {j}: return "{one.name_out(j)}";' for j in range(n_out))
    case_in = " ".join(f"case {i}: return {name}_sin{i};" for i in range(n_in))
    case_out = " ".join(f"case {j}: return {name}_sout{j};" for j in range(n_out))
    lines.append(f"""
CASADI_SYMBOL_EXPORT int {name}(const casadi_real** arg, casadi_real** res, casadi_int* iw,
                                casadi_real* w, int mem) {{
  casadi_int k, i;
  const casadi_real** sarg = arg + {n_in};
  casadi_real** sres = res + {n_out};
  casadi_real *xa = w, *xb = w + {nx}, *tmp;
  casadi_real* sw = w + {2 * nx};
  if (arg[0]) {{ for (i = 0; i < {nx}; ++i) xa[i] = arg[0][i]; }}
  else {{ for (i = 0; i < {nx}; ++i) xa[i] = 0.; }}
  for (k = 0; k < {n}; ++k) {{
    sarg[0] = xa;
{set_args}
    sres[0] = xb;
{set_res}
    if (casadi_f0(sarg, sres, iw, sw, 0)) return 1;
    tmp = xa; xa = xb; xb = tmp;
  }}
  if (res[0]) {{ for (i = 0; i < {nx}; ++i) res[0][i] = xa[i]; }}
  return 0;
}}
CASADI_SYMBOL_EXPORT casadi_int {name}_n_in(void) {{ return {n_in}; }}
CASADI_SYMBOL_EXPORT casadi_int {name}_n_out(void) {{ return {n_out}; }}
CASADI_SYMBOL_EXPORT const char* {name}_name_in(casadi_int i) {{
  switch (i) {{ {names_in} default: return 0; }}
}}
CASADI_SYMBOL_EXPORT const char* {name}_name_out(casadi_int i) {{
  switch (i) {{ {names_out} default: return 0; }}
}}
CASADI_SYMBOL_EXPORT const casadi_int* {name}_sparsity_in(casadi_int i) {{
  switch (i) {{ {case_in} default: return 0; }}
}}
CASADI_SYMBOL_EXPORT const casadi_int* {name}_sparsity_out(casadi_int i) {{
  switch (i) {{ {case_out} default: return 0; }}
}}
CASADI_SYMBOL_EXPORT int {name}_work(casadi_int* sz_arg, casadi_int* sz_res, casadi_int* sz_iw,
                                      casadi_int* sz_w) {{
  {st}_work(sz_arg, sz_res, sz_iw, sz_w);
  *sz_arg += {n_in}; *sz_res += {n_out}; *sz_w += {2 * nx};
  return 0;
}}
""")
    return "\n".join(lines)


def compiler_or_none(options: CompileOptions) -> str | None:
    """The compiler of ``options``; ``None`` only under ``fallback="vm"`` (else raises)."""
    return _compiler_or_none(options)


def _compiler_or_none(options: CompileOptions) -> str | None:
    compiler = find_compiler(options.compiler)
    if compiler is None and options.fallback != "vm":
        raise CompilerNotFoundError(
            "no C compiler found (looked for $CC, gcc, cc, clang) to build CasADi's generated "
            "code; install one (e.g. 'apt-get install gcc'), set CC, or pass "
            "CompileOptions(fallback='vm') to run in CasADi's slower virtual machine"
        )
    return compiler


@functools.lru_cache(maxsize=8)
def native_target(compiler: str) -> str:
    """What ``-march=native`` means for ``compiler`` on this machine (part of the cache key).

    A cache folder shared between machines of different kinds (CI runners, a network home)
    must never hand a library built for one CPU to another (illegal instruction): the
    target ``-march``/``-mtune`` gcc resolves for ``native`` plus the CPU flags of
    ``/proc/cpuinfo`` are hashed with the source. Empty when the compiler cannot tell.
    """
    parts = []
    try:
        proc = subprocess.run(
            [compiler, "-march=native", "-Q", "--help=target"],
            capture_output=True,
            text=True,
            timeout=30,
        )
        parts += [
            line.split()[-1]
            for line in proc.stdout.splitlines()
            if line.strip().startswith(("-march=", "-mtune="))
        ]
    except (OSError, subprocess.SubprocessError):  # pragma: no cover - exotic compilers
        pass
    try:
        with open("/proc/cpuinfo") as fh:
            flags = next((ln for ln in fh if ln.startswith("flags")), "")
        parts.append(hashlib.sha256(flags.encode()).hexdigest()[:12])
    except OSError:  # pragma: no cover - not Linux
        pass
    return " ".join(parts)


def _key(src: str, compiler: str, flags: Sequence[str], link: Sequence[str]) -> str:
    native = native_target(compiler) if "-march=native" in flags else ""
    key_text = "\n".join([src, compiler, *flags, *link, ca.__version__, native])
    return hashlib.sha256(key_text.encode()).hexdigest()[:24]


def _load(name: str, src: str, compiler: str, options: CompileOptions) -> ca.Function:
    lib = library_path(name, src, compiler, options)
    return ca.external(name, str(lib))


def library_path(
    name: str,
    src: str,
    compiler: str,
    options: CompileOptions,
    extra_flags: Sequence[str] = (),
    extra_link: Sequence[str] = (),
) -> Path:
    """Build C source ``src`` into a shared library in the cache (or reuse it); its path.

    The key hashes the source, compiler, every flag, the CasADi version and, under
    ``-march=native``, :func:`native_target`.
    """
    flags = (*options.flags, *extra_flags)
    link = (*options.extra_link, *extra_link)
    lib = cache_dir(options) / f"{name}_{_key(src, compiler, flags, link)}.so"
    if not lib.exists():
        _build(src, lib, compiler, flags, link)
    return lib


def _build(
    src: str, lib: Path, compiler: str, flags: Sequence[str], link: Sequence[str]
) -> None:
    folder = lib.parent
    with tempfile.TemporaryDirectory(dir=folder, prefix=".build-") as tmp:
        c_file = Path(tmp) / "f.c"
        c_file.write_text(src)
        out = Path(tmp) / "f.so"
        cmd = [compiler, *flags, "-shared", "-fPIC", str(c_file), "-o", str(out), *link]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0 and "-march=native" in flags:
            # Some compilers/targets reject -march=native; retry portable.
            cmd = [c for c in cmd if c != "-march=native"]
            proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise CompilationError(
                f"compiling {lib.stem} with {compiler} failed (exit {proc.returncode}):\n"
                f"{proc.stderr.strip()[:2000]}"
            )
        loco_io.move_into_place(out, lib)


class BufferedCall:
    """Call a CasADi function with pre-bound numpy buffers (sub-microsecond overhead).

    CasADi's ``Function.buffer()`` binds input and output memory once; each call then only
    triggers the evaluation. Write inputs into :attr:`inputs` (in place), call the object,
    read :attr:`outputs`. Buffers are flat, in CasADi's column-major
    order. A plain ``f(x)`` call from Python costs about 14 us; this path about 0.6 us for
    a compiled library.

    Parameters
    ----------
    f
        The (preferably compiled) function.
    """

    def __init__(self, f: ca.Function) -> None:
        self.function = f
        self.inputs = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())]
        self.outputs = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
        self._buf, self._trigger = f.buffer()
        for i, a in enumerate(self.inputs):
            self._buf.set_arg(i, memoryview(a))
        for i, a in enumerate(self.outputs):
            self._buf.set_res(i, memoryview(a))

    def __call__(self) -> None:
        """Evaluate with the current contents of :attr:`inputs`."""
        self._trigger()

    def timeit(self, n: int = 100_000) -> float:
        """Mean wall time of one call in seconds, over ``n`` calls."""
        t0 = time.perf_counter()
        trig = self._trigger
        for _ in range(n):
            trig()
        return (time.perf_counter() - t0) / n
