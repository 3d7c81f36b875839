"""The worker side: one candidate in, one record out, whatever happens inside the task.

:func:`run_candidate` is what every engine runs for a candidate (in the caller's process, in
a pool process or on a Dask worker). Without a timeout the task runs inline. With a timeout it
runs in a *sandbox*: a persistent child process of the worker (one per worker thread, started
once, kept across evaluations so caches of built robots and loaded libraries survive), which
is killed when the evaluation runs past the timeout and started again for the next candidate.
A hung evaluation (a solver stuck in C, a sleep) therefore becomes a ``"timeout"`` record and
never blocks the worker; a candidate that crashes the sandbox (a segfault in a library) is
tried once more in a fresh sandbox and then recorded as ``"crashed"``.

The sandbox is a plain ``subprocess`` (not ``multiprocessing``), so it also works inside
daemonic workers (Dask's nanny starts its workers as daemons, which may not have
``multiprocessing`` children).
"""

from __future__ import annotations

import atexit
import math
import os
import pickle
import select
import struct
import subprocess
import sys
import threading
import time
from typing import Any

from .records import Candidate, EngineError, EvaluationFailed, EvaluationRecord, TaskResult

__all__ = ["Sandbox", "evaluate_inline", "run_candidate"]

_HEADER = struct.Struct("<Q")
_START_TIMEOUT_S = 120.0  # a loaded machine can take long to import numpy, casadi, exudyn


def evaluate_inline(task: Any, candidate: Candidate) -> EvaluationRecord:
    """Run ``task(candidate)`` here and turn its outcome (or exception) into a record.

    A returned number or :class:`TaskResult` gives the fitness (a NaN or infinite fitness is a
    ``"nan"`` failure); :class:`EvaluationFailed` gives its kind and metrics; any other
    exception an ``"error"`` failure naming it. Every failure has fitness 0.
    """
    t0 = time.perf_counter()
    try:
        out = task(candidate)
    except EvaluationFailed as exc:
        return EvaluationRecord.failed(
            candidate, str(exc), time.perf_counter() - t0, _plain(exc.metrics)
        )
    except Exception as exc:  # a failing candidate is a record, never a crash of the run
        return EvaluationRecord.failed(
            candidate, f"error: {type(exc).__name__}: {exc}", time.perf_counter() - t0
        )
    wall = time.perf_counter() - t0
    fitness, metrics = (out.fitness, out.metrics) if isinstance(out, TaskResult) else (out, {})
    metrics = _plain(metrics)
    try:
        fitness = float(fitness)
    except (TypeError, ValueError):
        return EvaluationRecord.failed(
            candidate, f"error: the task returned {fitness!r}, not a number", wall, metrics
        )
    if not math.isfinite(fitness):
        return EvaluationRecord.failed(
            candidate, f"nan: the task returned fitness {fitness}", wall, metrics
        )
    g, i, t = candidate.key
    return EvaluationRecord(g, i, t, candidate.seed, fitness, metrics, None, wall)


def _plain(metrics) -> dict:
    """Metrics as plain Python values (numpy scalars/arrays to floats/lists)."""
    out = {}
    for k, v in dict(metrics).items():
        if hasattr(v, "tolist"):
            v = v.tolist()
        out[str(k)] = v
    return out


class Sandbox:
    """A persistent child process that evaluates candidates and can be killed on a timeout.

    Parameters
    ----------
    retries
        Further attempts in a fresh sandbox after the sandbox died during an evaluation
        (killed from outside, or a crash inside the task) before the candidate is recorded as
        ``"crashed"``.
    """

    def __init__(self, retries: int = 1) -> None:
        self.retries = int(retries)
        self._proc: subprocess.Popen | None = None
        self.starts = 0

    @property
    def pid(self) -> int | None:
        """Process id of the running sandbox, or None."""
        return None if self._proc is None else self._proc.pid

    def run(self, task: Any, candidate: Candidate, timeout: float) -> EvaluationRecord:
        """Evaluate ``candidate`` in the sandbox; a timeout or a crash gives a failure record."""
        task_bytes = pickle.dumps(task, protocol=pickle.HIGHEST_PROTOCOL)
        payload = pickle.dumps(("eval", task_bytes, candidate), protocol=pickle.HIGHEST_PROTOCOL)
        died = ""
        for _ in range(self.retries + 1):
            self._ensure_started()
            t0 = time.perf_counter()
            try:
                self._send(payload)
                reply = self._receive(t0 + timeout)
            except TimeoutError:
                self.close()
                return EvaluationRecord.failed(
                    candidate,
                    f"timeout: the evaluation ran past {timeout:g} s and was stopped",
                    time.perf_counter() - t0,
                )
            except (EOFError, BrokenPipeError, OSError):
                died = self._reap()
                continue
            return reply
        return EvaluationRecord.failed(
            candidate,
            f"crashed: the evaluation process died ({died}) in {self.retries + 1} attempts",
        )

    # ------------------------------------------------------------------ process plumbing
    def _ensure_started(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            return
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "cosim.learning.evaluation._sandbox"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env={**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)},
        )
        self.starts += 1
        try:
            self._send(pickle.dumps(("init",)))
            reply = self._receive(time.perf_counter() + _START_TIMEOUT_S)
        except (EOFError, OSError) as exc:  # TimeoutError is an OSError
            if isinstance(exc, TimeoutError):
                how = f"no answer within {_START_TIMEOUT_S:g} s"
            else:
                how = self._reap()
            self.close()
            raise EngineError(
                f"the evaluation sandbox '{sys.executable} -m cosim.learning.evaluation."
                f"_sandbox' did not start on this worker ({how}); is loco-cosim installed here?"
            ) from None
        if reply != "ready":  # pragma: no cover - protocol guard
            raise EngineError(f"the evaluation sandbox answered {reply!r} to init")

    def _send(self, payload: bytes) -> None:
        assert self._proc is not None and self._proc.stdin is not None
        self._proc.stdin.write(_HEADER.pack(len(payload)) + payload)
        self._proc.stdin.flush()

    def _receive(self, deadline: float):
        n = _HEADER.unpack(self._read(_HEADER.size, deadline))[0]
        return pickle.loads(self._read(n, deadline))

    def _read(self, n: int, deadline: float) -> bytes:
        assert self._proc is not None and self._proc.stdout is not None
        fd = self._proc.stdout.fileno()
        chunks, got = [], 0
        while got < n:
            left = deadline - time.perf_counter()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                raise TimeoutError
            chunk = os.read(fd, n - got)
            if not chunk:
                raise EOFError
            chunks.append(chunk)
            got += len(chunk)
        return b"".join(chunks)

    def _reap(self) -> str:
        proc, self._proc = self._proc, None
        if proc is None:
            return "not started"
        try:
            code = proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            code = proc.wait()
        return f"signal {-code}" if code < 0 else f"exit code {code}"

    def close(self) -> None:
        """Stop the sandbox process (it is started again on the next :meth:`run`)."""
        proc, self._proc = self._proc, None
        if proc is None:
            return
        if proc.poll() is None:
            proc.kill()
        proc.wait()
        for f in (proc.stdin, proc.stdout):
            if f is not None:
                f.close()


_local = threading.local()
_all_sandboxes: list[Sandbox] = []
_lock = threading.Lock()


def _sandbox() -> Sandbox:
    box = getattr(_local, "sandbox", None)
    if box is None:
        box = _local.sandbox = Sandbox()
        with _lock:
            _all_sandboxes.append(box)
    return box


def close_sandbox() -> None:
    """Stop this thread's sandbox process, if any (started again when needed)."""
    box = getattr(_local, "sandbox", None)
    if box is not None:
        box.close()


@atexit.register
def _close_sandboxes() -> None:
    with _lock:
        for box in _all_sandboxes:
            box.close()
        _all_sandboxes.clear()


def run_candidate(task: Any, candidate: Candidate, timeout: float | None = None):
    """Evaluate one candidate on this worker: inline, or in the sandbox with a timeout (s).

    The function every engine sends to its workers; it always returns an
    :class:`EvaluationRecord` (failures included).
    """
    if timeout is None:
        return evaluate_inline(task, candidate)
    return _sandbox().run(task, candidate, timeout)


def worker_pid() -> int:
    """Process id of the worker (used by engines' ``worker_pids``)."""
    return os.getpid()
