"""Keeping the modified-Newton Jacobian across ``SolveSteps`` calls (one call per set-point)."""

from __future__ import annotations


class JacobianReuse:
    """Solver hook that keeps the modified-Newton Jacobian across ``SolveSteps`` calls.

    Exudyn requests a new Jacobian at the start of every ``SolveSteps``; with one call per
    set-point interval that is one full (numerically differentiated) Jacobian per macro step.
    Installed with ``SetUserFunctionComputeNewtonJacobian``, this skips that first computation
    (the factorised matrix of the previous interval is kept) when the step size is the one the
    matrix was computed for and no item signalled a Jacobian update; every other request runs
    Exudyn's own computation. Newton's convergence test is unchanged, so only the iteration
    count can change, not the tolerance of the solution.
    """

    def __init__(self) -> None:
        self.interval_start = False  # set before each SolveSteps call
        self.step_size: float | None = None  # step size of the current matrix; None: no matrix
        self.reused = 0

    def __call__(self, solver, mbs, settings) -> bool:
        if (
            self.interval_start
            and solver.it.currentStepSize == self.step_size
            and not mbs.solverSignalJacobianUpdate
        ):
            self.interval_start = False
            self.reused += 1
            return True
        self.interval_start = False
        solver.SetUserFunctionComputeNewtonJacobian(mbs, None)  # Exudyn's own computation
        try:
            solver.ComputeNewtonJacobian(mbs, settings)
        finally:
            solver.SetUserFunctionComputeNewtonJacobian(mbs, self)
        self.step_size = solver.it.currentStepSize
        return True
