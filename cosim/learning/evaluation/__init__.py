"""The evaluation engine: a batch of candidates in, one record per candidate out.

Optimisers (the GA/ES hybrid, the online Powell search, ...) hand batches of
:class:`Candidate` (a parameter vector with its identity in the run) to an engine:
:class:`SerialEngine` (this process), :class:`ProcessEngine` (local processes) or
:class:`DaskEngine` (a Dask ``LocalCluster`` or a running scheduler). Every evaluation becomes
an :class:`EvaluationRecord` (fitness, metrics, failure reason, wall time, seed): failures
(a fall, a divergence, NaN, a timeout, an exception) are records with fitness 0, never a crash
of the run; results do not depend on the engine or the number of workers. See
``docs/evaluation.md``.

Tasks: :class:`GaitTask` (a compiled controller on an Exudyn robot, fitness = distance;
carries the controller's C source to remote workers) and :class:`ToyTask` (a cheap stand-in).
:data:`SPACES` names the search spaces (:class:`SearchSpace`: the few coordinates an
optimiser searches, mapped onto a controller's full vector; the paper's CPG spaces).
:class:`GaitEvaluator` is the one-at-a-time ``evaluate(genome)`` of a numpy sine gait through
the co-simulation master (links, delay and loss apply).
"""

from .batch import evolve_batches
from .cli import add_engine_arguments, engine_from_args
from .engines import (
    ENGINES,
    DaskEngine,
    Engine,
    Evaluator,
    ProcessEngine,
    SerialEngine,
    TaskEvaluator,
    check_scheduler_address,
    evaluate_batch,
    make_engine,
)
from .gait import CompiledSource, GaitSpec, GaitTask, controller_kinds
from .master import GaitEvaluator
from .records import (
    FAILURE_KINDS,
    Candidate,
    EngineError,
    EvaluationError,
    EvaluationFailed,
    EvaluationRecord,
    TaskResult,
    candidates_of,
)
from .spaces import (
    PAPER_FIXED,
    SPACES,
    SearchSpace,
    SearchSpaceError,
    cpg_network_parameters,
    make_space,
    space_names,
)
from .toy import ToyTask
from .worker import Sandbox, evaluate_inline, run_candidate

__all__ = [
    "ENGINES",
    "FAILURE_KINDS",
    "PAPER_FIXED",
    "SPACES",
    "Candidate",
    "CompiledSource",
    "DaskEngine",
    "Engine",
    "EngineError",
    "EvaluationError",
    "EvaluationFailed",
    "EvaluationRecord",
    "Evaluator",
    "GaitEvaluator",
    "GaitSpec",
    "GaitTask",
    "ProcessEngine",
    "Sandbox",
    "SearchSpace",
    "SearchSpaceError",
    "SerialEngine",
    "TaskEvaluator",
    "TaskResult",
    "ToyTask",
    "add_engine_arguments",
    "candidates_of",
    "check_scheduler_address",
    "controller_kinds",
    "cpg_network_parameters",
    "engine_from_args",
    "evaluate_batch",
    "evaluate_inline",
    "evolve_batches",
    "make_engine",
    "make_space",
    "run_candidate",
    "space_names",
]
