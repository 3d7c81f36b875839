"""Solving a failed or diverged set-point interval again, from its start, with a fresh solver.

Exudyn fails rarely on stick/slip and servo-saturation kinks (its step size shrinks to the
minimum without Newton converging), from the solver's internal history rather than from the
physics; an interval can also end in a numerical blow-up. Solving the interval again from its
start state with a freshly initialised solver resolves both: first with the run's settings,
then with full Newton at a quarter of the step, last with full Newton at a twentieth of it
(a 5 ms step, ``SimSettings.online()``, once needed the last: YaMoR tripod, 2026-12-17). All
are the validated model (a smaller step only brings it closer to the stiff reference).
"""

from __future__ import annotations

from collections.abc import Callable

from multibody._solver import Integrator, State
from multibody.errors import SimulationDiverged

#: (modified Newton, step factor) of the retries, in order.
RETRIES = ((True, 1.0), (False, 0.25), (False, 0.05))


def solve_interval(
    integ: Integrator,
    t0: float,
    t_end: float,
    divergence: Callable[[float], SimulationDiverged | None],
    robot: str,
) -> None:
    """Solve from ``t0`` to ``t_end`` (s), retrying as the module says; raise if all fail.

    ``divergence(t)`` returns the error for a diverged state at time ``t`` or None; ``robot``
    names the robot in the message. Every retry counts in ``integ.recoveries``.
    """
    start = integ.state()
    ok = integ.solve_to(t_end)
    diverged = divergence(t_end) if ok else None
    if ok and diverged is None:
        return
    t_fail = float(integ.solver.it.currentTime)
    reason = integ.solver.GetErrorString() if not ok else str(diverged)
    for modified_newton, step_factor in RETRIES:
        integ.recoveries += 1
        if _solve_again(integ, start, t0, t_end, modified_newton, step_factor):
            diverged = divergence(t_end)
            if diverged is None:
                return
    if diverged is not None:
        raise diverged
    raise SimulationDiverged(
        f"robot {robot!r}: Exudyn solver failed at t = {t_fail:.4f} s ({reason}), also when "
        f"the interval from t = {t0:.4f} s was solved again with a fresh solver and with full "
        "Newton at a quarter and a twentieth of the step; try SolverSettings with a smaller "
        "step_size or the 'default' contact preset",
        t_fail,
        "solver",
    )


def _solve_again(
    integ: Integrator,
    start: State,
    t0: float,
    t_end: float,
    modified_newton: bool,
    step_factor: float,
) -> bool:
    """Re-initialise at ``t0`` from ``start`` and solve to ``t_end``; restore the run's settings.

    At most two extra initialisations per retry, only after a failure.
    """
    integ.init(start, t0, modified_newton, step_factor)
    ok = integ.solve_to(t_end)
    if ok:
        integ.init(integ.state(), t_end, True, 1.0)
    return ok
