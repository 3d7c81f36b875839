"""Simulation settings (solver, friction, limits) as frozen dataclasses; contact: ``_contact``."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from multibody._contact import CONTACT_MODELS, CONTACT_PRESETS, ContactSettings
from multibody._feed import DEFAULT_FEED, FEED_KINDS, FeedSettings
from multibody.errors import SettingsError

__all__ = ["CONTACT_PRESETS", "ContactSettings", "FeedSettings", "SimSettings", "SolverSettings"]


@dataclass(frozen=True)
class SolverSettings:
    """Generalized-alpha settings.

    The defaults (2 ms, spectral radius 0.5, relative tolerance 1e-2, 3e-2 in set-point blocks)
    keep the crawl distance within 5 % of :meth:`SimSettings.reference` on the validation gaits
    of Minibot, Y-bot and Lizard at the lowest CPU time measured (``docs/multibody.md``); the
    numerical damping of the lower spectral radius cuts the Newton iterations at contact and
    servo kinks by ~40 %.

    Parameters
    ----------
    step_size : float
        Maximum step, s (contact events cut steps shorter).
    spectral_radius : float
        Generalized-alpha spectral radius at infinity (1.0 blew up on contact).
    relative_tolerance : float
        Newton relative tolerance (relative to the step's initial residual).
    absolute_tolerance : float
        Newton absolute tolerance.
    modified_newton : bool
        Reuse the Jacobian over steps (modified Newton).
    contractivity : float
        Modified-Newton contractivity limit before a Jacobian update.
    max_modified_iterations : int
        Modified-Newton iterations before the Jacobian is updated.
    max_iterations : int
        Newton iterations of one step before the step is rejected and halved (Exudyn's
        ``newton.maxIterations``; its default 25 made a failing step rebuild the Jacobian at
        almost every iteration before giving up, 0.2.0's setting).
    adaptive_step : bool
        Adaptive step reduction on Newton failure (must stay on with contact).
    use_recommended_step : bool
        Let contact events cut the step (must stay on: otherwise bodies fall through).
    min_step : float
        Smallest step before the solver gives up, s.
    dense : bool
        Use the EigenDense linear solver (fast for these small systems).
    reuse_jacobian : bool
        Keep the modified-Newton Jacobian from one :meth:`RobotSim.advance` to the next
        instead of recomputing it at every set-point interval (~0.5 ms for the Y-bot); it is
        still updated when the step size changes, an item requests it (contact state switch)
        or Newton contracts too slowly. +10-35 % speed; the validation gaits and the 100 s
        crawls pass with it.
    recovery_steps : int
        Accepted steps after a cut before the step may grow again (Exudyn's
        ``adaptiveStepRecoverySteps``, its default 10), in calls of one set-point interval.
    block_recovery_steps : int
        The same inside a set-point block (:meth:`RobotSim.advance_setpoints`). A call of one
        10 ms interval restarts at the maximum step after at most five 2 ms steps; in a
        160 ms block a cut step would otherwise stay short for 10 steps. 4: the Y-bot 7 %
        faster than 10 in blocks, Minibot and Lizard within noise, all within the 5 % band
        (``docs/notes/multibody-feed.md``).
    block_relative_tolerance : float
        Newton relative tolerance inside a set-point block. 3e-2: Y-bot ~8 %, Minibot ~15 %
        faster than 1e-2 in blocks, Lizard within noise, every validation gait within 3.5 %
        of the stiff reference at 5 s and 10 s. Calls of one set-point keep
        ``relative_tolerance`` (there 2e-2 already moved the Y-bot's reversed wave 4.6 % off),
        so every one-per-call result is unchanged (``docs/notes/multibody-feed.md``).
    """

    step_size: float = 2.0e-3
    spectral_radius: float = 0.5
    relative_tolerance: float = 1.0e-2
    absolute_tolerance: float = 1.0e-10
    modified_newton: bool = True
    contractivity: float = 0.4
    max_modified_iterations: int = 20
    max_iterations: int = 5
    adaptive_step: bool = True
    use_recommended_step: bool = True
    min_step: float = 1.0e-7
    dense: bool = True
    reuse_jacobian: bool = True
    recovery_steps: int = 10
    block_recovery_steps: int = 4
    block_relative_tolerance: float = 3.0e-2


@dataclass(frozen=True)
class SimSettings:
    """Everything that configures one simulation run.

    Parameters
    ----------
    cof : float
        Coulomb coefficient of friction between modules and ground.
    contact : str or ContactSettings
        A name registered in :data:`CONTACT_MODELS` (``"default"``, validated; ``"sweep"``,
        softer and faster) or settings.
    solver : SolverSettings
        Time-integration settings.
    gravity : float
        Gravitational acceleration, m/s^2 (acting along -z).
    max_speed : float
        A body faster than this is reported as diverged, m/s.
    max_angular_speed : float
        A body spinning faster than this is reported as diverged, rad/s.
    fixed_parts : tuple of str
        Parts whose segment ``a`` is clamped to the ground (test rigs, pendulum checks).
    feed : str or FeedSettings
        How set-points reach the servos between :meth:`RobotSim.set_targets` calls: a kind of
        ``FEED_KINDS`` (``"interpolate"``, the default: ramped over one set-point period;
        ``"zero_hold"``, version 0.2; ``"extrapolate"``; ``"filter"``) with default
        parameters, or settings.
    setpoint_block : int
        Most set-points one :meth:`RobotSim.advance_setpoints` call may carry (the feed holds
        them ahead, segment by segment, so that one solver call covers them); 1: set-points
        one at a time only. Open-loop runs (:func:`run_gait`) use blocks of this size: the
        same commanded angles as one set-point per call, 1.27-1.52x faster on the Y1 robots
        (``docs/notes/multibody-feed.md``). Inside a block the contact gate runs at every
        set-point period where enough spheres are off the ground
        (``ContactSettings.block_gate_min_off``): with ``corners="all"`` blocks are then
        1.25-1.34x faster than one set-point per call on the Y1 robots (without the gate
        inside them 0.91-0.97x on the Y-bot and the Lizard, 1.20x on the Minibot).
    """

    cof: float = 0.8
    contact: str | ContactSettings = "default"
    solver: SolverSettings = field(default_factory=SolverSettings)
    gravity: float = 9.81
    max_speed: float = 20.0
    max_angular_speed: float = 500.0
    fixed_parts: tuple[str, ...] = ()
    feed: str | FeedSettings = DEFAULT_FEED
    setpoint_block: int = 16

    def __post_init__(self) -> None:
        b = self.setpoint_block
        if not (isinstance(b, int) and not isinstance(b, bool) and 1 <= b <= 256):
            raise SettingsError(
                f"SimSettings.setpoint_block must be an integer from 1 to 256, got {b!r}"
            )
        if isinstance(self.feed, str) and self.feed not in FEED_KINDS:
            raise SettingsError(
                f"SimSettings.feed: unknown feed {self.feed!r}; use one of {FEED_KINDS} "
                "or a FeedSettings"
            )
        self.feed_settings.check()
        for name in ("max_iterations", "recovery_steps", "block_recovery_steps"):
            v = getattr(self.solver, name)
            if not (isinstance(v, int) and not isinstance(v, bool) and v >= 1):
                raise SettingsError(f"SolverSettings.{name} must be an integer >= 1, got {v!r}")
        if not (math.isfinite(self.cof) and self.cof >= 0.0):
            raise SettingsError(f"SimSettings.cof must be a finite number >= 0, got {self.cof}")
        if isinstance(self.contact, str) and self.contact not in CONTACT_MODELS:
            raise SettingsError(
                f"SimSettings.contact: unknown preset {self.contact!r}; "
                f"use one of {list(CONTACT_MODELS.names())} or a ContactSettings"
            )
        self.contact_settings.check()
        for name in ("relative_tolerance", "block_relative_tolerance"):
            v = getattr(self.solver, name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and 0.0 < v < 1.0):
                raise SettingsError(f"SolverSettings.{name} must be a number in (0, 1), got {v!r}")
        if not self.solver.step_size > 0:
            raise SettingsError(
                f"SolverSettings.step_size must be > 0, got {self.solver.step_size}"
            )

    @property
    def feed_settings(self) -> FeedSettings:
        """The resolved :class:`FeedSettings`."""
        return self.feed if isinstance(self.feed, FeedSettings) else FeedSettings(kind=self.feed)

    @property
    def contact_settings(self) -> ContactSettings:
        """The resolved :class:`ContactSettings`."""
        if isinstance(self.contact, ContactSettings):
            return self.contact
        return CONTACT_MODELS.make(self.contact)

    @classmethod
    def reference(
        cls,
        cof: float = 0.8,
        contact: str | ContactSettings = "default",
        feed: str | FeedSettings = DEFAULT_FEED,
    ) -> SimSettings:
        """Stiff-solver, small-step reference of the same physics (same contact and feed).

        Step 0.5 ms, spectral radius 0.9, Newton relative tolerance 1e-4 (tighter tolerances
        made Newton fail at contact/servo kinks; 0.25 ms agrees with 0.5 ms within ~1 %).
        """
        solver = SolverSettings(
            step_size=5.0e-4,
            spectral_radius=0.9,
            relative_tolerance=1e-4,
            block_relative_tolerance=1e-4,
            max_iterations=25,
        )
        return cls(cof=cof, contact=contact, solver=solver, feed=feed)

    @classmethod
    def v0_2(cls, cof: float = 0.8, contact: str | ContactSettings = "default") -> SimSettings:
        """The defaults of version 0.2.0: zero hold, 25 Newton iterations, no set-point blocks.

        Kept as a named preset for comparisons (``benchmarks/bench_multibody.py``). A contact
        model given by name has every sphere active (``activation_margin = None``): the
        contact gate came after 0.2.0. A :class:`ContactSettings` is used as given.
        """
        if isinstance(contact, str):
            contact = replace(CONTACT_MODELS.make(contact), activation_margin=None)
        return cls(
            cof=cof,
            contact=contact,
            solver=SolverSettings(max_iterations=25),
            feed="zero_hold",
            setpoint_block=1,
        )

    @classmethod
    def online(cls, cof: float = 0.8, step_size: float = 5.0e-3) -> SimSettings:
        """Settings for the online searches on the YaMoR robots (issue 14).

        ``cosim.learning.OnlineRobot``'s body settings (contact spheres on every block corner,
        because the snake's modules tip onto their sides; divergence limits 2 m/s and
        60 rad/s) with a 5 ms maximum step instead of 2 ms: the 0.25 kg YaMoR modules need
        no shorter step (contact events still cut it), and the four validation gaits of each
        YaMoR robot stay within 5 % of the stiff reference over 10 s
        (``tests/multibody/test_yamor.py``, ``docs/notes/multibody-yamor-speed.md``). Not
        validated for the Y1 robots, whose 11 g module halves made 3-5 ms steps slower.
        One set-point per solver call (``setpoint_block = 1``), as validated; blocks of 16
        (with the gate running inside them) ran these robots' gaits 1.24-1.45x faster, their
        crawls within 5.4 % of one set-point per call, not validated against the reference.

        Parameters
        ----------
        cof : float
            Coulomb coefficient of friction.
        step_size : float
            Maximum solver step, s.
        """
        return cls(
            cof=cof,
            contact=ContactSettings(corners="all"),
            solver=SolverSettings(step_size=step_size),
            max_speed=2.0,
            max_angular_speed=60.0,
            setpoint_block=1,
        )

    def with_(self, **changes: object) -> SimSettings:
        """Copy with some fields changed."""
        return replace(self, **changes)
