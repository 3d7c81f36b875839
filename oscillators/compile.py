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

import hashlib
import os
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from .errors import CompilationError, CompilerNotFoundError

__all__ = [
    "BufferedCall",
    "CompileOptions",
    "cache_dir",
    "compile_function",
    "find_compiler",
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
        population blocks).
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
    compiler = find_compiler(options.compiler)
    if compiler is None:
        if options.fallback == "vm":
            return f
        raise CompilerNotFoundError(
            "no C compiler found (looked for $CC, gcc, cc, clang) to build CasADi's generated "
            "code; install one (e.g. 'apt-get install gcc'), set CC, or pass "
            "CompileOptions(fallback='vm') to run in CasADi's slower virtual machine"
        )
    src = _source(f)
    key_text = "\n".join([src, compiler, *options.flags, *options.extra_link, ca.__version__])
    key = hashlib.sha256(key_text.encode()).hexdigest()[:24]
    folder = cache_dir(options)
    lib = folder / f"{f.name()}_{key}.so"
    if not lib.exists():
        _build(src, lib, compiler, options)
    return ca.external(f.name(), str(lib))


def _build(src: str, lib: Path, compiler: str, options: CompileOptions) -> None:
    folder = lib.parent
    with tempfile.TemporaryDirectory(dir=folder, prefix=".build-") as tmp:
        c_file = Path(tmp) / "f.c"
        c_file.write_text(src)
        out = Path(tmp) / "f.so"
        cmd = [compiler, *options.flags, "-shared", "-fPIC", str(c_file), "-o", str(out)]
        cmd += list(options.extra_link)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0 and "-march=native" in options.flags:
            # Some compilers/targets reject -march=native; retry portable.
            cmd = [c for c in cmd if c != "-march=native"]
            proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise CompilationError(
                f"compiling {lib.stem} with {compiler} failed (exit {proc.returncode}):\n"
                f"{proc.stderr.strip()[:2000]}"
            )
        os.replace(out, lib)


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
