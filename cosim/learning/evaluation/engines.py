"""Engines: where a batch of candidates is evaluated (this process, local processes, Dask).

Every engine has the same call, ``engine.evaluate(task, candidates) -> records`` (one
:class:`EvaluationRecord` per candidate, in the candidates' order), and the same guarantees:

* a failing, NaN, fallen or timed-out evaluation is a failure record with fitness 0, never an
  exception of the run (timeouts are enforced on the worker, see :mod:`.worker`);
* a lost worker loses no candidate: a broken process pool is started again and the unfinished
  candidates resubmitted; Dask reschedules a lost worker's tasks (``retries`` more for
  errors raised on the way);
* the records are the same whatever the engine and the number of workers (the candidate's
  randomness derives from its identity, see :class:`Candidate`), apart from ``wall_time``.

Engines keep their pool or cluster across batches (close them with ``close()`` or a ``with``
block). An :class:`Evaluator` is what an optimiser calls: a task bound to an engine
(:class:`TaskEvaluator`).
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import pickle
import uuid
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

from .records import Candidate, EngineError, EvaluationError, EvaluationRecord
from .worker import close_sandbox, run_candidate, worker_pid

__all__ = [
    "ENGINES",
    "DaskEngine",
    "Engine",
    "Evaluator",
    "ProcessEngine",
    "SerialEngine",
    "TaskEvaluator",
    "check_scheduler_address",
    "evaluate_batch",
    "make_engine",
]

log = logging.getLogger("cosim.learning.evaluation")

#: Engine names accepted by :func:`make_engine` and the ``--engine`` flag.
ENGINES = ("serial", "process", "dask")

OnRecord = Callable[[EvaluationRecord], None]


@runtime_checkable
class Evaluator(Protocol):
    """A batch of candidates in, one record per candidate out (in the same order)."""

    def evaluate(
        self, candidates: Sequence[Candidate], on_record: OnRecord | None = None
    ) -> list[EvaluationRecord]:
        """Evaluate ``candidates``; ``on_record`` is called as each record arrives."""
        ...


class _Progress:
    """tqdm bar over a batch and a log line whenever the best fitness improves."""

    def __init__(self, total: int, desc: str, enabled: bool) -> None:
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=desc, leave=False, mininterval=0)
        self.best: EvaluationRecord | None = None
        self.failed = 0

    def update(self, rec: EvaluationRecord) -> None:
        self.failed += not rec.ok
        if rec.ok and (self.best is None or rec.fitness > self.best.fitness):
            self.best = rec
            log.info(
                "best fitness %.6g (generation %d, index %d, trial %d)",
                rec.fitness,
                rec.generation,
                rec.index,
                rec.trial,
            )
        if not rec.ok:
            log.info("candidate %s failed: %s", rec.key, rec.failure)
        if self.bar is not None:
            best = "-" if self.best is None else f"{self.best.fitness:.4g}"
            self.bar.set_postfix(best=best, failed=self.failed, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class Engine:
    """Base class of the engines (see the module docstring for the contract).

    Parameters
    ----------
    timeout : float, optional
        Wall-clock limit of one evaluation on its worker (s); past it the evaluation is
        stopped and recorded as ``"timeout"``. ``None``: no limit, the task runs inline in the
        worker (no sandbox process).
    progress : bool
        Show a tqdm bar per batch with the best fitness so far.
    """

    name = "engine"
    #: whether tasks travel to other processes (and so must pickle)
    remote = False

    def __init__(self, timeout: float | None = None, progress: bool = False) -> None:
        if timeout is not None and not timeout > 0:
            raise EvaluationError(f"{self.name} engine: timeout must be > 0 s, got {timeout!r}")
        self.timeout = None if timeout is None else float(timeout)
        self.progress = bool(progress)

    @property
    def workers(self) -> int:
        """Number of evaluations that run at once."""
        return 1

    def evaluate(
        self,
        task: Any,
        candidates: Sequence[Candidate],
        on_record: OnRecord | None = None,
        progress: bool | None = None,
        desc: str = "evaluation",
    ) -> list[EvaluationRecord]:
        """Evaluate every candidate with ``task``; records in the candidates' order.

        Parameters
        ----------
        task : callable
            ``task(candidate) -> fitness | TaskResult`` (picklable for process and Dask
            engines: a top-level function or an instance of a top-level class).
        candidates : sequence of Candidate
            Distinct identities (``key``).
        on_record : callable, optional
            Called in this process with each record as it arrives (e.g. to checkpoint).
        progress : bool, optional
            Override the engine's ``progress`` setting for this batch.
        desc : str
            Label of the progress bar.
        """
        cands = list(candidates)
        if not callable(task):
            raise EvaluationError(f"{self.name} engine: the task {task!r} is not callable")
        for c in cands:
            if not isinstance(c, Candidate):
                raise EvaluationError(f"{self.name} engine: expected Candidate, got {c!r}")
        keys = [c.key for c in cands]
        if len(set(keys)) != len(keys):
            dup = sorted({k for k in keys if keys.count(k) > 1})
            raise EvaluationError(
                f"{self.name} engine: candidates share (generation, index, trial) {dup}"
            )
        if self.remote:
            try:
                pickle.dumps(task)
            except Exception as exc:
                raise EvaluationError(
                    f"{self.name} engine: the task {task!r} cannot be sent to workers (not "
                    f"picklable: {exc}); use a top-level function or class"
                ) from None
        got: dict[tuple[int, int, int], EvaluationRecord] = {}
        bar = _Progress(len(cands), desc, self.progress if progress is None else progress)

        def deliver(rec: EvaluationRecord) -> None:
            if rec.key in got:  # a retried task that finished twice: keep the first
                return
            got[rec.key] = rec
            bar.update(rec)
            if on_record is not None:
                on_record(rec)

        try:
            if cands:
                self._run(task, cands, deliver)
        finally:
            bar.close()
        missing = [k for k in keys if k not in got]
        if missing:  # pragma: no cover - engines deliver every candidate or raise
            raise EngineError(f"{self.name} engine lost candidates {missing}")
        return [got[k] for k in keys]

    def _run(self, task: Any, cands: list[Candidate], deliver: OnRecord) -> None:
        raise NotImplementedError

    def worker_pids(self) -> list[int]:
        """Process ids of the workers (the caller's own for the serial engine)."""
        return [os.getpid()]

    def close(self) -> None:
        """Release the pool or cluster (the engine may be used again afterwards)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def describe(self) -> str:
        """One line for logs and summaries."""
        t = "no timeout" if self.timeout is None else f"timeout {self.timeout:g} s"
        return f"{self.name} engine, {self.workers} worker(s), {t}"


class SerialEngine(Engine):
    """Every evaluation in this process, one after the other (a sandbox if timed out)."""

    name = "serial"

    def _run(self, task, cands, deliver) -> None:
        for c in cands:
            deliver(run_candidate(task, c, self.timeout))

    def close(self) -> None:
        """Stop the sandbox process of timed evaluations (this thread's)."""
        close_sandbox()


def _init_worker(env: Mapping[str, str]) -> None:
    os.environ.update(env)


class ProcessEngine(Engine):
    """Local worker processes (``concurrent.futures.ProcessPoolExecutor``).

    Parameters
    ----------
    workers : int
        Pool size (default: the number of CPUs).
    timeout, progress
        See :class:`Engine`.
    start_method : str
        ``"spawn"`` (default, safe with threads in the caller) or ``"forkserver"``.
    max_restarts : int
        Times a broken pool (a worker process killed) is started again within one batch
        before :class:`EngineError` is raised.
    env : mapping, optional
        Environment variables set in every worker (e.g. ``LOCO_COSIM_CACHE``).
    """

    name = "process"
    remote = True

    def __init__(
        self,
        workers: int | None = None,
        timeout: float | None = None,
        progress: bool = False,
        start_method: str = "spawn",
        max_restarts: int = 3,
        env: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(timeout, progress)
        n = (os.cpu_count() or 1) if workers is None else workers
        if not isinstance(n, int) or n < 1:
            raise EvaluationError(f"process engine: workers must be an integer >= 1, got {n!r}")
        if start_method not in ("spawn", "forkserver"):
            raise EvaluationError(
                f"process engine: start_method must be 'spawn' or 'forkserver', got "
                f"{start_method!r}"
            )
        self._workers = n
        self.start_method = start_method
        self.max_restarts = int(max_restarts)
        self.env = dict(env or {})
        self._pool: ProcessPoolExecutor | None = None
        self.restarts = 0

    @property
    def workers(self) -> int:
        """Pool size."""
        return self._workers

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                self._workers,
                mp_context=mp.get_context(self.start_method),
                initializer=_init_worker,
                initargs=(self.env,),
            )
        return self._pool

    def _run(self, task, cands, deliver) -> None:
        todo = {c.key: c for c in cands}
        restarts = 0
        while todo:
            pool = self._executor()
            broken = False
            futures = {}
            try:
                for k, c in todo.items():
                    futures[pool.submit(run_candidate, task, c, self.timeout)] = k
                for fut in as_completed(futures):
                    try:
                        rec = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    todo.pop(futures[fut], None)
                    deliver(rec)
            except BrokenProcessPool:  # broken before or while submitting
                broken = True
            except BaseException:  # the caller's callback failed, or an interrupt
                for fut in futures:
                    fut.cancel()
                raise
            if broken:
                restarts += 1
                self.restarts += 1
                self._shutdown(wait=False)
                if restarts > self.max_restarts:
                    raise EngineError(
                        f"process engine: the pool broke {restarts} times in one batch (a "
                        f"worker process died); {len(todo)} candidates unfinished, e.g. "
                        f"{next(iter(todo))}; set a timeout to evaluate in sandboxes"
                    )
                log.warning(
                    "process engine: a worker process died; restarting the pool and "
                    "resubmitting %d candidates",
                    len(todo),
                )

    def worker_pids(self) -> list[int]:
        """Process ids of the pool's worker processes (empty before the first batch)."""
        procs = getattr(self._pool, "_processes", None) or {}
        return sorted(procs)

    def _shutdown(self, wait: bool) -> None:
        pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=wait, cancel_futures=True)

    def close(self) -> None:
        """Stop the pool."""
        self._shutdown(wait=True)


class DaskEngine(Engine):
    """Dask distributed: a ``LocalCluster`` by default, or a running scheduler.

    Parameters
    ----------
    workers : int
        Worker processes of the ``LocalCluster`` (one thread each); ignored with a scheduler.
    scheduler : str, optional
        Address of a running scheduler, e.g. ``"tcp://10.0.0.5:8786"``.
    scheduler_file : path, optional
        Scheduler file written by ``dask scheduler --scheduler-file``.
    timeout, progress
        See :class:`Engine`.
    retries : int
        Dask ``retries=`` of every task (errors raised on the way to the record; a lost
        worker's tasks are rescheduled by the scheduler anyway).
    resubmits : int
        Times a task that still ends in error is submitted again before
        :class:`EngineError` is raised. A task whose worker died repeatedly (Dask's
        ``KilledWorker``) is recorded as ``"crashed"`` instead.
    env : mapping, optional
        Environment variables of the ``LocalCluster``'s workers.
    cluster_options : mapping, optional
        More keyword arguments for ``LocalCluster``.
    """

    name = "dask"
    remote = True

    def __init__(
        self,
        workers: int = 2,
        scheduler: str | None = None,
        scheduler_file: str | Path | None = None,
        timeout: float | None = None,
        progress: bool = False,
        retries: int = 2,
        resubmits: int = 3,
        env: Mapping[str, str] | None = None,
        cluster_options: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(timeout, progress)
        if not isinstance(workers, int) or workers < 1:
            raise EvaluationError(f"dask engine: workers must be an integer >= 1, got {workers!r}")
        if scheduler is not None and scheduler_file is not None:
            raise EvaluationError("dask engine: give a scheduler address or a file, not both")
        if scheduler is not None:
            check_scheduler_address(scheduler, "dask engine")
        if scheduler_file is not None and not Path(scheduler_file).is_file():
            raise EvaluationError(f"dask engine: scheduler file {scheduler_file} does not exist")
        self._workers = workers
        self.scheduler = scheduler
        self.scheduler_file = None if scheduler_file is None else str(scheduler_file)
        self.retries = int(retries)
        self.resubmits = int(resubmits)
        self.env = dict(env or {})
        self.cluster_options = dict(cluster_options or {})
        self.connect_timeout = "30s"
        self._client = None
        self._cluster = None

    @property
    def client(self):
        """The ``distributed.Client`` (connected or its ``LocalCluster`` started on first use)."""
        if self._client is None:
            from distributed import Client, LocalCluster

            if self.scheduler is not None or self.scheduler_file is not None:
                where = self.scheduler or f"the scheduler file {self.scheduler_file}"
                try:
                    if self.scheduler is not None:
                        self._client = Client(self.scheduler, timeout=self.connect_timeout)
                    else:
                        self._client = Client(
                            scheduler_file=self.scheduler_file, timeout=self.connect_timeout
                        )
                except (OSError, TimeoutError, ValueError) as exc:
                    raise EngineError(
                        f"dask engine: cannot reach the scheduler at {where} within "
                        f"{self.connect_timeout} ({exc}); start it with 'dask scheduler' "
                        "(see docs/evaluation.md)"
                    ) from None
            else:
                opts = {
                    "n_workers": self._workers,
                    "threads_per_worker": 1,
                    "processes": True,
                    "dashboard_address": None,
                    "silence_logs": logging.ERROR,
                    **self.cluster_options,
                }
                if self.env:
                    opts["env"] = self.env
                self._cluster = LocalCluster(**opts)
                self._client = Client(self._cluster)
        return self._client

    @property
    def workers(self) -> int:
        """Worker threads known to the scheduler (the ``LocalCluster`` size before start)."""
        if self._client is None:
            return self._workers
        info = self._client.scheduler_info()["workers"]
        return max(1, sum(w.get("nthreads", 1) for w in info.values()))

    def _run(self, task, cands, deliver) -> None:
        from distributed import as_completed as dask_completed
        from distributed.scheduler import KilledWorker

        client = self.client
        token = uuid.uuid4().hex[:12]
        todo = {c.key: c for c in cands}
        attempts: dict[tuple[int, int, int], int] = dict.fromkeys(todo, 0)

        def submit(c: Candidate):
            g, i, t = c.key
            return client.submit(
                run_candidate,
                task,
                c,
                self.timeout,
                key=f"cosim-eval-{token}-{g}-{i}-{t}-{attempts[c.key]}",
                pure=False,
                retries=self.retries,
            )

        first = list(todo.values())  # one map call: cheaper than a submit per candidate
        futs = client.map(
            run_candidate,
            [task] * len(first),
            first,
            [self.timeout] * len(first),
            key=[f"cosim-eval-{token}-{c.generation}-{c.index}-{c.trial}-0" for c in first],
            pure=False,
            retries=self.retries,
        )
        futures = {f: c.key for f, c in zip(futs, first, strict=True)}
        try:
            pending = dask_completed(list(futures), with_results=False)
            for fut in pending:
                k = futures.pop(fut)
                if fut.status == "finished":
                    deliver(fut.result())
                    continue
                exc = fut.exception()
                if isinstance(exc, KilledWorker):
                    deliver(
                        EvaluationRecord.failed(
                            todo[k], f"crashed: the evaluation killed its Dask workers ({exc})"
                        )
                    )
                    continue
                attempts[k] += 1
                if attempts[k] > self.resubmits:
                    raise EngineError(
                        f"dask engine: candidate {k} failed {attempts[k]} times on the way to "
                        f"its record: {exc!r}"
                    )
                log.warning("dask engine: resubmitting candidate %s after %r", k, exc)
                new = submit(todo[k])
                futures[new] = k
                pending.add(new)
        except BaseException:  # the caller's callback failed, an interrupt, EngineError
            client.cancel(list(futures))
            raise

    def worker_pids(self) -> list[int]:
        """Process ids of the workers (as each reports its own)."""
        return sorted(self.client.run(worker_pid).values())

    def close(self) -> None:
        """Close the client and the ``LocalCluster`` it started (a remote cluster keeps running)."""
        client, cluster = self._client, self._cluster
        self._client = self._cluster = None
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()

    def describe(self) -> str:
        """One line for logs and summaries."""
        where = self.scheduler or self.scheduler_file or f"LocalCluster of {self._workers}"
        return f"{super().describe()} ({where})"


def check_scheduler_address(address: str, where: str) -> str:
    """``address`` if it looks like ``tcp://host:port`` (or another Dask protocol), else raise."""
    proto, sep, rest = address.partition("://")
    host, colon, port = rest.rpartition(":")
    if (
        not sep
        or proto not in ("tcp", "tls", "ucx", "inproc", "ws", "wss")
        or not (host and colon and port.isdigit())
    ):
        raise EvaluationError(
            f"{where}: scheduler address must look like tcp://host:port, got {address!r}"
        )
    return address


def make_engine(
    kind: str = "serial",
    workers: int | None = None,
    scheduler: str | None = None,
    timeout: float | None = None,
    progress: bool = False,
) -> Engine:
    """An engine by name (:data:`ENGINES`).

    Parameters
    ----------
    kind : str
        ``"serial"``, ``"process"`` or ``"dask"``.
    workers : int, optional
        Process-pool size or ``LocalCluster`` workers (default: CPUs, resp. 2).
    scheduler : str, optional
        Dask only: ``tcp://host:port`` or a scheduler file path.
    timeout : float, optional
        Per-evaluation limit, s.
    progress : bool
        Progress bars.
    """
    if kind not in ENGINES:
        raise EvaluationError(f"engine must be one of {ENGINES}, got {kind!r}")
    if kind != "dask" and scheduler is not None:
        raise EvaluationError(f"a scheduler ({scheduler!r}) needs the dask engine, not {kind!r}")
    if kind == "serial":
        if workers not in (None, 1):
            raise EvaluationError(f"the serial engine has one worker, got workers={workers}")
        return SerialEngine(timeout, progress)
    if kind == "process":
        return ProcessEngine(workers, timeout, progress)
    if scheduler is not None and "://" not in scheduler:
        return DaskEngine(
            workers or 2, scheduler_file=scheduler, timeout=timeout, progress=progress
        )
    return DaskEngine(workers or 2, scheduler, timeout=timeout, progress=progress)


class TaskEvaluator:
    """An :class:`Evaluator`: ``task`` evaluated on ``engine`` (what optimisers call).

    Parameters
    ----------
    task : callable
        ``task(candidate) -> fitness | TaskResult``.
    engine : Engine, optional
        Default :class:`SerialEngine`.
    """

    def __init__(self, task: Any, engine: Engine | None = None) -> None:
        self.task = task
        self.engine = engine or SerialEngine()

    def evaluate(
        self, candidates: Sequence[Candidate], on_record: OnRecord | None = None
    ) -> list[EvaluationRecord]:
        """Evaluate ``candidates`` (see :meth:`Engine.evaluate`)."""
        return self.engine.evaluate(self.task, candidates, on_record)


def evaluate_batch(
    engine: Engine | None,
    task: Any,
    candidates: Sequence[Candidate],
    on_record: OnRecord | None = None,
    progress: bool | None = None,
    desc: str = "evaluation",
) -> list[EvaluationRecord]:
    """Evaluate ``candidates`` with ``task`` on ``engine`` (serial when None).

    The seam every optimiser uses; see :meth:`Engine.evaluate` for the arguments.
    """
    return (engine or SerialEngine()).evaluate(task, candidates, on_record, progress, desc)
