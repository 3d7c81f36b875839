"""The time integrator of a :class:`RobotSim`: Exudyn's generalized-alpha solver, continued.

One :class:`Integrator` holds the solver, its settings and the work counters. It is started
with a new Exudyn solver for every run (``start``): ``InitializeSolver`` on an old solver keeps
that solver's step-size history, so only a new one repeats a fresh run bit for bit.
"""

from __future__ import annotations

from multibody._exudyn import exu
from multibody._jacobian import JacobianReuse
from multibody._settings import SolverSettings

_CFG = exu.ConfigurationType

#: (ODE2, ODE2_t, data, AE) coordinates as Exudyn returns them.
State = tuple


def simulation_settings(sv: SolverSettings) -> exu.SimulationSettings:
    """Exudyn simulation settings for one solver step of ``sv.step_size`` (no output files)."""
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = sv.step_size
    ti.numberOfSteps = 1
    ti.verboseMode = 0
    ti.generalizedAlpha.spectralRadius = sv.spectral_radius
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.relativeTolerance = sv.relative_tolerance
    ti.newton.absoluteTolerance = sv.absolute_tolerance
    ti.newton.useModifiedNewton = sv.modified_newton
    ti.newton.modifiedNewtonContractivity = sv.contractivity
    ti.newton.maxModifiedNewtonIterations = sv.max_modified_iterations
    ti.newton.maxIterations = sv.max_iterations
    ti.adaptiveStep = sv.adaptive_step
    ti.adaptiveStepRecoverySteps = sv.recovery_steps
    ti.minimumStepSize = sv.min_step
    ti.discontinuous.useRecommendedStepSize = sv.use_recommended_step
    if sv.dense:
        s.linearSolver.solverType = exu.LinearSolverType.EigenDense
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.show.computationTime = False
    s.show.statistics = False
    return s


class Integrator:
    """Exudyn's implicit solver on one system, continued from interval to interval.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The assembled system.
    sv : SolverSettings
        Solver settings.
    """

    def __init__(self, mbs, sv: SolverSettings) -> None:
        self.mbs = mbs
        self.sv = sv
        self.sim = simulation_settings(sv)
        self.solver = None
        self.jacobian_reuse: JacobianReuse | None = None
        self.steps = 0
        self.recoveries = 0
        self._counts_base: dict[str, int] = {}
        #: the interval being solved is a set-point block (see ``SolverSettings``)
        self.block = False

    def start(self, state: State) -> None:
        """Begin a run at time 0 from ``state`` with a new solver; counters restart at 0."""
        self.solver = exu.MainSolverImplicitSecondOrder()
        self.jacobian_reuse = None
        if self.sv.reuse_jacobian:
            self.jacobian_reuse = JacobianReuse()
            self.solver.SetUserFunctionComputeNewtonJacobian(self.mbs, self.jacobian_reuse)
        self.init(state, 0.0, True, 1.0)
        self.steps = 0
        self.recoveries = 0
        self._counts_base = {}

    def init(self, state: State, t0: float, modified_newton: bool, step_factor: float) -> None:
        """Initialise the solver at time ``t0`` (s) from ``state``.

        ``modified_newton`` (and the settings) chooses modified Newton for the first interval;
        the maximum step of the first interval is ``step_factor * step_size``.
        """
        mbs = self.mbs
        sd = mbs.systemData
        st = self.statistics()
        base = {
            "newton_iterations": st["newton_iterations"],
            "jacobians": st["jacobians"] + st["jacobians_reused"],
            "discontinuous_iterations": st["discontinuous_iterations"],
        }
        q, v, data, ae = state
        sd.SetODE2Coordinates(q, configuration=_CFG.Initial)
        sd.SetODE2Coordinates_t(v, configuration=_CFG.Initial)
        sd.SetDataCoordinates(data, configuration=_CFG.Initial)
        sd.SetAECoordinates(ae, configuration=_CFG.Initial)
        ti = self.sim.timeIntegration
        sv = self.sv
        ti.newton.useModifiedNewton = modified_newton and sv.modified_newton
        ti.startTime = t0
        ti.endTime = t0 + sv.step_size * step_factor
        self.solver.InitializeSolver(mbs, self.sim)
        self.solver.it.endTime = t0
        # Exudyn copies the Newton settings at initialisation (measured: flipping the flag
        # afterwards changes nothing), so the run's setting is restored here already
        ti.newton.useModifiedNewton = sv.modified_newton
        self._counts_base = base
        if self.jacobian_reuse is not None:
            self.jacobian_reuse.step_size = None

    def solve_to(self, t_end: float) -> bool:
        """Continue the solver to ``t_end`` (s); False if Exudyn failed."""
        self.solver.it.endTime = t_end
        sv = self.sv
        # read by Exudyn at every SolveSteps call (checked on 1.13.6)
        self.sim.timeIntegration.adaptiveStepRecoverySteps = (
            sv.block_recovery_steps if self.block else sv.recovery_steps
        )
        # the solver's own copy of the Newton settings (InitializeSolver copies them there;
        # Newton reads this copy at every step)
        self.solver.newton.relativeTolerance = (
            sv.block_relative_tolerance if self.block else sv.relative_tolerance
        )
        if self.jacobian_reuse is not None:
            self.jacobian_reuse.interval_start = True
        ok = self.solver.SolveSteps(self.mbs, self.sim)
        self.steps += max(0, int(self.solver.it.currentStepIndex) - 1)
        return bool(ok)

    def state(self) -> State:
        """Current (ODE2, ODE2_t, data, AE) coordinates."""
        sd = self.mbs.systemData
        return (
            sd.GetODE2Coordinates(),
            sd.GetODE2Coordinates_t(),
            sd.GetDataCoordinates(),
            sd.GetAECoordinates(),
        )

    def statistics(self) -> dict[str, int]:
        """Work since the run started (see :meth:`RobotSim.solver_statistics`)."""
        raw = {"newton_iterations": 0, "jacobians": 0, "discontinuous_iterations": 0}
        if self.solver is not None:
            it = self.solver.it
            raw = {
                "newton_iterations": int(it.newtonStepsCount),
                "jacobians": int(it.newtonJacobiCount),
                "discontinuous_iterations": int(it.discontinuousIterationsCount),
            }
        raw = {k: v + self._counts_base.get(k, 0) for k, v in raw.items()}
        reused = self.jacobian_reuse.reused if self.jacobian_reuse is not None else 0
        return {
            "steps": self.steps,
            "newton_iterations": raw["newton_iterations"],
            "jacobians": raw["jacobians"] - reused,
            "jacobians_reused": reused,
            "discontinuous_iterations": raw["discontinuous_iterations"],
            "recoveries": self.recoveries,
        }
