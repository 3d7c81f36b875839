"""Population-major compiled loops: one step function run over many parameter sets in SIMD.

CasADi's code generator writes a step for *one* parameter set; mapped over a population
it calls that step member by member, and every ``sin``/``exp`` is one scalar libm call.
:class:`PopulationKernel` instead generates C from the step's SX expression graph itself
with the population as the *inner* loop: every value of the step becomes a local variable
of a loop over a block of ``block`` members whose states live in structure-of-arrays
order (``x[i][j]``: state ``i`` of member ``j``), so gcc vectorises the whole step (4
members per AVX2 instruction). Around it: the loop over steps, then the loop over blocks,
split over threads (POSIX threads taking whole blocks from a shared atomic counter, so a thread
the scheduler of a loaded machine holds back takes fewer blocks, and a member's arithmetic
never depends on the thread count or on which thread ran it).

Math (``PopulationOptions.math``):

``"simd"`` (default)
    The fastest vectorised function measured for each: ``sin`` and ``cos`` from
    :mod:`oscillators.simd_math` (own branch-free polynomials, error bound stated and
    tested there; 1.3-1.5 ns per value against libmvec's 1.5-1.9 ns), ``exp`` and every
    other transcendental function (``asin``, ``tanh``, ...) from glibc's vector library
    libmvec (``exp`` 1.3 ns against the own polynomial's 3.3 ns) where the toolchain has
    it, else the own ``exp`` and scalar libm for the rest.
``"own"``
    ``sin``, ``cos``, ``exp`` from :mod:`oscillators.simd_math`, scalar libm for the rest:
    needs nothing but a C compiler (no glibc vector library).
``"libmvec"``
    Every transcendental function from libmvec (glibc >= 2.22; ``asin`` & co. >= 2.35),
    whose documented error is a few units in the last place.
``"libm"``
    Scalar libm calls, the same functions as the scalar compiled path: results equal it to
    rounding (1e-12 relative, tested). Loops with such calls do not vectorise; steps
    without transcendental functions (the walking waveform) still do.

No flag that changes rounding is used: ``-fno-trapping-math`` (needed so gcc turns the
step's selects into vector blends) and ``-fno-math-errno`` only tell the compiler that no
one inspects floating-point exceptions or ``errno``.
"""

from __future__ import annotations

import ctypes
import functools
import math
import os
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from . import simd_math
from .compile import CompileOptions, compiler_or_none, library_path
from .errors import CompilationError, ParameterError

__all__ = [
    "MATHS",
    "PopulationKernel",
    "PopulationOptions",
    "available_cores",
    "has_libmvec",
]

MATHS = ("simd", "own", "libmvec", "libm")
#: Bytes of one block's working set (states, member inputs, outputs): half an L1 cache.
_BLOCK_BYTES = 16384
#: Steps whose outputs are buffered per block before they are written out (each member's
#: rows are then contiguous runs of ``_STEPS_BUFFERED * n_y`` values).
_STEPS_BUFFERED = 8
_MAX_THREADS = 64
_FLAGS = ("-fno-trapping-math", "-pthread")


def available_cores() -> int:
    """CPU cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


@dataclass(frozen=True)
class PopulationOptions:
    """How a population kernel is generated, compiled and run.

    Parameters
    ----------
    math
        ``"simd"``, ``"own"``, ``"libmvec"`` or ``"libm"`` (see the module docstring).
    threads
        Threads per call; ``None``: every available core for a call of at least
        ``thread_threshold`` member-steps and while the cores are free (1-minute load
        average below cores + 0.5), else one. On the shared 2-core machine at load 10, a
        second thread that the scheduler preempts holding a block made a 3 ms call take
        12 ms; on a quiet core two threads halve a long call. Results never depend on it.
    thread_threshold
        Smallest ``members x steps`` split over threads under ``threads=None``: 50,000
        member-steps are 1-3 ms on one core, against ~0.1 ms to start a thread
        (measured, ``docs/notes/2026-12-17-population-simd.md``).
    block
        Members per inner (vectorised) loop, a multiple of 8; ``None`` picks the largest
        (up to 64) whose states, member inputs and outputs fit in 16 KB, half a level-1
        data cache: the walking waveform (150 member inputs) ran 4x slower with 32
        members per block than with 8 or 16.
    compile
        Compiler, flags and cache (``None``: :class:`~oscillators.CompileOptions()`).
    """

    math: str = "simd"
    threads: int | None = None
    thread_threshold: int = 50_000
    block: int | None = None
    compile: CompileOptions | None = None

    def __post_init__(self) -> None:
        if self.math not in MATHS:
            raise ParameterError(
                f"PopulationOptions.math must be one of {MATHS}, got {self.math!r}"
            )
        if self.threads is not None and not 1 <= self.threads <= _MAX_THREADS:
            raise ParameterError(
                f"PopulationOptions.threads must be None or 1..{_MAX_THREADS}, got {self.threads}"
            )
        if self.block is not None and (self.block < 8 or self.block % 8):
            raise ParameterError(
                f"PopulationOptions.block must be a multiple of 8, got {self.block}"
            )
        if self.thread_threshold < 1:
            raise ParameterError(
                f"PopulationOptions.thread_threshold must be >= 1, got {self.thread_threshold}"
            )

    def threads_for(self, m: int, n_steps: int = 1) -> int:
        """Threads used for ``m`` members over ``n_steps`` steps."""
        if self.threads is not None:
            return self.threads
        cores = available_cores()
        if cores < 2 or m * max(n_steps, 1) < self.thread_threshold:
            return 1
        try:
            busy = os.getloadavg()[0] >= cores + 0.5
        except OSError:  # pragma: no cover - no load average
            busy = False
        return 1 if busy else cores


# ---------------------------------------------------------------------------- code generation
_OPS: dict[int, str] = {
    ca.OP_ASSIGN: "{0}",
    ca.OP_ADD: "({0} + {1})",
    ca.OP_SUB: "({0} - {1})",
    ca.OP_MUL: "({0} * {1})",
    ca.OP_DIV: "({0} / {1})",
    ca.OP_NEG: "(-{0})",
    ca.OP_TWICE: "(2. * {0})",
    ca.OP_SQ: "({0} * {0})",
    ca.OP_INV: "(1. / {0})",
    ca.OP_SQRT: "sqrt({0})",
    ca.OP_FABS: "fabs({0})",
    ca.OP_FLOOR: "floor({0})",
    ca.OP_CEIL: "ceil({0})",
    ca.OP_COPYSIGN: "copysign({0}, {1})",
    ca.OP_FMIN: "ls_fmin({0}, {1})",
    ca.OP_FMAX: "ls_fmax({0}, {1})",
    ca.OP_LT: "({0} < {1} ? 1. : 0.)",
    ca.OP_LE: "({0} <= {1} ? 1. : 0.)",
    ca.OP_EQ: "({0} == {1} ? 1. : 0.)",
    ca.OP_NE: "({0} != {1} ? 1. : 0.)",
    ca.OP_NOT: "({0} == 0. ? 1. : 0.)",
    ca.OP_AND: "((({0} != 0.) & ({1} != 0.)) ? 1. : 0.)",
    ca.OP_OR: "((({0} != 0.) | ({1} != 0.)) ? 1. : 0.)",
    ca.OP_IF_ELSE_ZERO: "({0} != 0. ? {1} : 0.)",
    ca.OP_SIGN: "({0} < 0. ? -1. : ({0} > 0. ? 1. : {0}))",
    ca.OP_POW: "pow({0}, {1})",
    ca.OP_CONSTPOW: "pow({0}, {1})",
    ca.OP_FMOD: "fmod({0}, {1})",
    ca.OP_ATAN2: "atan2({0}, {1})",
    ca.OP_HYPOT: "hypot({0}, {1})",
}
#: Transcendental functions of one argument: CasADi op -> libm name.
_FUNCS: dict[int, str] = {
    ca.OP_SIN: "sin",
    ca.OP_COS: "cos",
    ca.OP_TAN: "tan",
    ca.OP_EXP: "exp",
    ca.OP_LOG: "log",
    ca.OP_ASIN: "asin",
    ca.OP_ACOS: "acos",
    ca.OP_ATAN: "atan",
    ca.OP_SINH: "sinh",
    ca.OP_COSH: "cosh",
    ca.OP_TANH: "tanh",
    ca.OP_ASINH: "asinh",
    ca.OP_ACOSH: "acosh",
    ca.OP_ATANH: "atanh",
    ca.OP_ERF: "erf",
    ca.OP_LOG1P: "log1p",
    ca.OP_EXPM1: "expm1",
}
_OWN = {"sin": "ls_sin", "cos": "ls_cos", "exp": "ls_exp"}
#: Own functions used under ``math="simd"`` even when libmvec exists (measured faster).
_OWN_PREFERRED = ("sin", "cos")
#: libmvec's double-precision functions (glibc 2.22: the first four; 2.35: the rest).
_LIBMVEC = (
    "sin", "cos", "exp", "log", "pow", "tan", "asin", "acos", "atan", "sinh", "cosh",
    "tanh", "asinh", "acosh", "atanh", "erf", "log1p", "expm1", "atan2", "hypot",
)  # fmt: skip


def _literal(v: float) -> str:
    if math.isnan(v):
        return "__builtin_nan(\"\")"
    if math.isinf(v):
        return "__builtin_inf()" if v > 0 else "(-__builtin_inf())"
    return float.hex(float(v))


@functools.lru_cache(maxsize=8)
def has_libmvec(compiler: str) -> bool:
    """Whether ``compiler`` links a loop vectorised through glibc's libmvec here."""
    src = (
        "#include <math.h>\n"
        '__attribute__((simd("notinbranch"))) double asin(double);\n'
        "void f(long n, const double* restrict x, double* restrict y) {\n"
        "  for (long i = 0; i < n; ++i) y[i] = asin(x[i]);\n}\n"
    )
    with tempfile.TemporaryDirectory() as tmp:
        c, so = Path(tmp) / "t.c", Path(tmp) / "t.so"
        c.write_text(src)
        cmd = [compiler, "-O3", "-march=native", "-fno-math-errno", "-shared", "-fPIC"]
        proc = subprocess.run([*cmd, str(c), "-o", str(so), "-lmvec", "-lm"], capture_output=True)
        if proc.returncode != 0:
            return False
        try:
            ctypes.CDLL(str(so))
        except OSError:  # pragma: no cover - linked but not loadable
            return False
    return True


def _math_prelude(math_mode: str, used: set[str], libmvec: bool) -> str:
    lines = ["#include <math.h>", "#include <pthread.h>", "#include <sched.h>"]
    lines += ["#include <stdlib.h>", "#include <string.h>"]
    lines.append(simd_math.c_source())
    if libmvec and math_mode != "libm":
        for name in sorted(used):
            if name in _LIBMVEC and not (math_mode == "simd" and name in _OWN_PREFERRED):
                nargs = 2 if name in ("pow", "atan2", "hypot") else 1
                args = ", ".join(["double"] * nargs)
                lines.append(f'__attribute__((simd("notinbranch"))) double {name}({args});')
    return "\n".join(lines)


def _funcname(name: str, math_mode: str, libmvec: bool) -> str:
    if name in _OWN and (
        math_mode == "own"
        or (math_mode == "simd" and (name in _OWN_PREFERRED or not libmvec))
    ):
        return _OWN[name]
    return name


def _body(
    f: ca.Function, kinds: Sequence[str], math_mode: str, libmvec: bool
) -> tuple[list[str], set[str]]:
    """C statements of one lane of ``f`` (SSA), reading inputs by kind, writing outputs."""
    cur: dict[int, str] = {}
    loads: list[str] = []
    code: list[str] = []
    stores: list[str] = []
    used: set[str] = set()
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        ins = f.instruction_input(k)
        outs = f.instruction_output(k)
        if op == ca.OP_INPUT:
            i, nz = ins
            kind = kinds[i]
            if kind == "state":
                src = f"xs[{nz}][j]"
            elif kind == "member":
                src = f"m{i}[{nz} * mp + j]"
            elif kind == "shared":
                src = f"s{i}_{nz}"
            else:  # step index
                src = "kk"
            loads.append(f"const double v{k} = {src};")
            cur[outs[0]] = f"v{k}"
            continue
        if op == ca.OP_OUTPUT:
            o, nz = outs
            dst = f"xn{nz}" if o == 0 else f"yb[ks][{_OUT_OFF}{o}_{nz}][j]"
            stores.append(f"{dst} = {cur[ins[0]]};")
            continue
        if op == ca.OP_CONST:
            code.append(f"const double v{k} = {_literal(f.instruction_constant(k))};")
        elif op in _FUNCS:
            name = _FUNCS[op]
            used.add(name)
            fn = _funcname(name, math_mode, libmvec)
            code.append(f"const double v{k} = {fn}({cur[ins[0]]});")
        elif op in _OPS:
            if op in (ca.OP_POW, ca.OP_CONSTPOW):
                used.add("pow")
            elif op in (ca.OP_ATAN2, ca.OP_HYPOT):
                used.add("atan2" if op == ca.OP_ATAN2 else "hypot")
            args = [cur[a] for a in ins]
            code.append(f"const double v{k} = {_OPS[op].format(*args)};")
        else:
            raise CompilationError(
                f"population kernel {f.name()!r}: CasADi operation {op} (instruction {k}) "
                "has no population code; use the scalar compiled path"
            )
        cur[outs[0]] = f"v{k}"
    return loads + code + stores, used


_OUT_OFF = "OFF"


def generate(
    f: ca.Function, name: str, kinds: Sequence[str], math_mode: str, block: int, libmvec: bool
) -> str:
    """C source of the population kernel ``<name>_run`` of ``f`` (see :class:`PopulationKernel`)."""
    nx = f.nnz_in(0)
    n_out = f.n_out()
    ny = [f.nnz_out(o) for o in range(1, n_out)]
    offsets = np.concatenate([[0], np.cumsum(ny)]).astype(int)
    body, used = _body(f, kinds, math_mode, libmvec)
    # resolve output offsets
    text = "\n".join(body)
    for o in range(1, n_out):
        for nz in range(ny[o - 1]):
            text = text.replace(f"[{_OUT_OFF}{o}_{nz}]", f"[{offsets[o - 1] + nz}]")
    shared_loads = []
    member_ptrs = []
    for i in range(1, f.n_in()):
        if kinds[i] == "shared":
            shared_loads += [
                f"  const double s{i}_{nz} = J->sh[{i}][{nz}];" for nz in range(f.nnz_in(i))
            ]
        elif kinds[i] == "member":
            member_ptrs.append(f"      const double* const m{i} = J->mem[{i}] + j0;")
    nyt = max(1, int(offsets[-1]))
    xn_decl = " ".join(f"double xn{i};" for i in range(nx))
    xn_back = " ".join(f"xs[{i}][j] = xn{i};" for i in range(nx))
    scatter = []
    for o in range(1, n_out):
        w = ny[o - 1]
        if w == 0:
            continue
        # each member's cnt steps of output o are contiguous in (M, n_steps, w)
        scatter.append(f"""      if (J->out[{o}])
        for (long j = 0; j < jn; ++j) {{
          double* const op = J->out[{o}] + ((j0 + j) * n + kb) * {w};
          for (long s = 0; s < cnt; ++s)
            for (long i = 0; i < {w}; ++i) op[s * {w} + i] = yb[s][{offsets[o - 1]} + i][j];
        }}""")
    prelude = _math_prelude(math_mode, used, libmvec)
    lane = "\n".join("        " + ln for ln in text.splitlines())
    return f"""/* {name}: population kernel generated by loco-cosim oscillators/population.py
   math = {math_mode}, block = {block}; state {nx}, outputs {ny} */
{prelude}
#define B {block}
#define SB {_STEPS_BUFFERED}
/* One job per call, on the heap: worker threads are detached and may start after the
   caller has returned (a loaded machine); such a late worker finds no block left and only
   touches next, nb and refs, never the caller's arrays. */
typedef struct {{
  long m, mp, n_steps, k0, nb;
  long next, done, refs;  /* atomic: next block to take, blocks finished, references */
  const double* x0; double* xend;
  const double* const* mem; const double* const* sh; double* const* out;
}} job_t;

static void run_blocks(job_t* J) {{
  double xs[{max(nx, 1)}][B] __attribute__((aligned(64)));
  double yb[SB][{nyt}][B] __attribute__((aligned(64)));
  for (;;) {{
    /* blocks are taken one at a time: a thread the scheduler holds back gets fewer */
    const long b = __atomic_fetch_add(&J->next, 1, __ATOMIC_RELAXED);
    if (b >= J->nb) break;
    const long mp = J->mp, n = J->n_steps, m = J->m;
{chr(10).join("  " + ln for ln in shared_loads)}
    const long j0 = b * B;
    const long jn = (m - j0) < B ? (m - j0) : B;
    for (long i = 0; i < {nx}; ++i) memcpy(xs[i], J->x0 + i * mp + j0, sizeof(double) * B);
    {{
{chr(10).join(member_ptrs)}
    for (long kb = 0; kb < n; kb += SB) {{
      const long cnt = (n - kb) < SB ? (n - kb) : SB;
      for (long ks = 0; ks < cnt; ++ks) {{
      const double kk = (double)(J->k0 + kb + ks);
      (void)kk;
#pragma GCC ivdep
      for (long j = 0; j < B; ++j) {{
        {xn_decl}
{lane}
        {xn_back}
      }}
      }}
{chr(10).join(scatter)}
    }}
    }}
    if (J->xend)
      for (long i = 0; i < {nx}; ++i) memcpy(J->xend + i * mp + j0, xs[i], sizeof(double) * B);
    __atomic_fetch_add(&J->done, 1, __ATOMIC_RELEASE);
  }}
}}

static void release(job_t* J) {{
  if (__atomic_sub_fetch(&J->refs, 1, __ATOMIC_ACQ_REL) == 0) free(J);
}}

static void* thread_main(void* p) {{
  run_blocks((job_t*)p);
  release((job_t*)p);
  return 0;
}}

int {name}_run(long m, long mp, long n_steps, long k0, const double* x0, double* xend,
               const double* const* mem, const double* const* sh, double* const* out,
               int nthreads) {{
  const long nb = mp / B;
  job_t* J = (job_t*)malloc(sizeof(job_t));
  if (!J) return 1;
  job_t init = {{m, mp, n_steps, k0, nb, 0, 0, 1, x0, xend, mem, sh, out}};
  *J = init;
  if (nthreads > nb) nthreads = (int)nb;
  if (nthreads > {_MAX_THREADS}) nthreads = {_MAX_THREADS};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
  for (int t = 1; t < nthreads; ++t) {{
    pthread_t th;
    __atomic_add_fetch(&J->refs, 1, __ATOMIC_RELAXED);
    if (pthread_create(&th, &attr, thread_main, J) != 0) release(J);
  }}
  pthread_attr_destroy(&attr);
  run_blocks(J);  /* the caller works too and covers threads that never start */
  while (__atomic_load_n(&J->done, __ATOMIC_ACQUIRE) < nb) sched_yield();
  release(J);
  return 0;
}}
"""


def _auto_block(f: ca.Function, kinds: Sequence[str]) -> int:
    """Members per block: the largest multiple of 8 (8..64) within ``_BLOCK_BYTES``."""
    per_member = (
        f.nnz_in(0)
        + sum(f.nnz_in(i) for i, k in enumerate(kinds) if k == "member")
        + _STEPS_BUFFERED * sum(f.nnz_out(o) for o in range(1, f.n_out()))
    )
    b = _BLOCK_BYTES // (8 * max(per_member, 1)) // 8 * 8
    return int(min(64, max(8, b)))


# ---------------------------------------------------------------------------- the kernel
_KINDS = ("member", "shared", "step")


class PopulationKernel:
    """A step function compiled to run over a whole population (see the module docstring).

    Parameters
    ----------
    step
        ``(x, u_1, ..., u_k) -> (x_next, y_1, ..., y_m)`` (SX, or MX that expands to SX).
        Input and output 0 are the state (any size, also 0).
    name
        C name (letters, digits, ``_``); the cache key adds a hash.
    kinds
        Kind of each input ``u_1 .. u_k``: ``"member"`` (one value per member, constant
        over the steps, e.g. parameters), ``"shared"`` (the same for every member, e.g.
        ``dt``) or ``"step"`` (the step number ``k0 + k`` as a double, scalar).
    options
        Math, threads, compiler.
    """

    def __init__(
        self,
        step: ca.Function,
        name: str,
        kinds: Sequence[str],
        options: PopulationOptions | None = None,
    ) -> None:
        self.options = options or PopulationOptions()
        if not step.is_a("SXFunction"):
            step = step.expand()
        kinds = tuple(kinds)
        if len(kinds) != step.n_in() - 1 or any(k not in _KINDS for k in kinds):
            raise CompilationError(
                f"population kernel {name!r}: needs one kind in {_KINDS} per input after the "
                f"state ({step.n_in() - 1}), got {kinds}"
            )
        if step.nnz_in(0) != step.nnz_out(0):
            raise CompilationError(
                f"population kernel {name!r}: state input ({step.nnz_in(0)}) and output "
                f"({step.nnz_out(0)}) differ in size"
            )
        for i, k in enumerate(kinds, start=1):
            if k == "step" and step.nnz_in(i) != 1:
                raise CompilationError(f"population kernel {name!r}: step input {i} is not scalar")
        self.step, self.name, self.kinds = step, name, ("state", *kinds)
        copts = self.options.compile or CompileOptions()
        compiler = compiler_or_none(copts)
        if compiler is None:
            raise CompilationError(
                f"population kernel {name!r} needs a C compiler (none found); use the scalar "
                "path with CompileOptions(fallback='vm')"
            )
        libmvec = self.options.math in ("simd", "libmvec") and has_libmvec(compiler)
        if self.options.math == "libmvec" and not libmvec:
            raise CompilationError(
                f"population kernel {name!r}: math='libmvec' but {compiler} does not link "
                "glibc's libmvec here; use math='simd' or 'own'"
            )
        self.libmvec = libmvec
        self.block = self.options.block or _auto_block(step, self.kinds)
        self.source = generate(step, name, self.kinds, self.options.math, self.block, libmvec)
        link = ("-lmvec",) if libmvec else ()
        self.library = library_path(name, self.source, compiler, copts, _FLAGS, link)
        lib = ctypes.CDLL(str(self.library))
        fn = getattr(lib, f"{name}_run")
        vp = ctypes.c_void_p
        fn.argtypes = [ctypes.c_long] * 4 + [vp, vp, vp, vp, vp, ctypes.c_int]
        fn.restype = ctypes.c_int
        self._lib, self._fn = lib, fn
        self.n_x = step.nnz_in(0)
        self.n_y = [step.nnz_out(o) for o in range(1, step.n_out())]

    def run(
        self,
        x0: np.ndarray,
        inputs: Sequence[np.ndarray | float],
        n_steps: int,
        k0: int = 0,
        outputs: Sequence[bool] | None = None,
        threads: int | None = None,
    ) -> tuple[np.ndarray, list[np.ndarray | None]]:
        """Run ``n_steps`` steps of every member.

        Parameters
        ----------
        x0
            Initial states, shape ``(M, n_x)``.
        inputs
            One array per input after the state: ``(M, nnz)`` for ``"member"`` inputs,
            ``(nnz,)`` for ``"shared"`` ones, ``None`` (ignored) for the step index.
        n_steps
            Steps (>= 0).
        k0
            Step number of the first step (the ``"step"`` input counts from it).
        outputs
            Which outputs ``y_1 .. y_m`` to return (default all).
        threads
            Override of :meth:`PopulationOptions.threads_for`.

        Returns
        -------
        x_end, ys
            Final states ``(M, n_x)`` and, per output, ``(M, n_steps, nnz)`` or ``None``.
        """
        x0 = np.asarray(x0, dtype=float)
        if x0.ndim != 2 or x0.shape[1] != self.n_x or x0.shape[0] < 1:
            raise ParameterError(
                f"{self.name}: initial states must have shape (M, {self.n_x}), got {x0.shape}"
            )
        m = x0.shape[0]
        if n_steps < 0:
            raise ParameterError(f"{self.name}: n_steps must be >= 0, got {n_steps}")
        b = self.block
        mp = -(-m // b) * b
        keep = []

        def soa(a: np.ndarray, width: int, where: str) -> np.ndarray:
            a = np.asarray(a, dtype=float)
            if a.shape != (m, width):
                raise ParameterError(
                    f"{self.name}: {where} must have shape ({m}, {width}), got {a.shape}"
                )
            out = np.empty((width, mp))
            out[:, :m] = a.T
            out[:, m:] = a[-1][:, None]
            keep.append(out)
            return out

        n_in = self.step.n_in()
        if len(inputs) != n_in - 1:
            raise ParameterError(f"{self.name}: expected {n_in - 1} inputs, got {len(inputs)}")
        mem = (ctypes.c_void_p * n_in)()
        sh = (ctypes.c_void_p * n_in)()
        for i, (kind, a) in enumerate(zip(self.kinds[1:], inputs, strict=True), start=1):
            w = self.step.nnz_in(i)
            if kind == "member":
                mem[i] = soa(a, w, f"input {self.step.name_in(i)!r}").ctypes.data
            elif kind == "shared":
                arr = np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), (w,)))
                keep.append(arr)
                sh[i] = arr.ctypes.data
        xs = soa(x0, self.n_x, "initial states")
        xend = np.empty((max(self.n_x, 1), mp))
        want = [True] * len(self.n_y) if outputs is None else list(outputs)
        n_out = len(self.n_y) + 1
        outp = (ctypes.c_void_p * n_out)()
        ys: list[np.ndarray | None] = []
        for o, (w, on) in enumerate(zip(self.n_y, want, strict=True), start=1):
            if on and w:
                y = np.empty((m, n_steps, w))
                outp[o] = y.ctypes.data
                ys.append(y)
            else:
                ys.append(np.empty((m, n_steps, 0)) if on else None)
        nt = threads if threads is not None else self.options.threads_for(m, n_steps)
        if self._fn(m, mp, n_steps, k0, xs.ctypes.data, xend.ctypes.data, mem, sh, outp, nt):
            raise MemoryError(f"{self.name}: the kernel could not allocate its job")
        return xend[: self.n_x, :m].T.copy(), ys
