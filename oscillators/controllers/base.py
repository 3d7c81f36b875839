"""The one controller interface of the toolkit (spec -> compiled -> running instance).

A :class:`Controller` is a frozen description: named parameters (a
:class:`~oscillators.controllers.spec.ParameterLayout`), a number of modules and a
symbolic discrete-time model written once in CasADi SX. Subclasses fill four hooks:

* :meth:`Controller.global_specs` / :meth:`Controller.module_specs`: the parameters shared
  by all modules and those given per module. A *homogeneous* controller has one copy of the
  module parameters, cloned into every module; a *heterogeneous* one has a copy per module
  (names ``"A[head]"``).
* :meth:`Controller._expand`: parameter vector -> internal vector ``q`` (cloning, derived
  constants such as the Fourier normalisation). Compiled as ``prepare``, run once per
  parameter change, never per step.
* :meth:`Controller._update`: ``(x, q, t, dt, y) -> (x_next, u_raw)`` with controller
  state ``x``, time ``t`` (s), step ``dt`` (s) and measured actuator positions ``y`` (rad;
  ignored by open-loop controllers). ``u_raw`` are set-points (rad).

The base class owns the rest (the written contract): validation of parameters, the
servo-safe output (every ``u_raw`` is clamped to the actuator range and optionally rate
limited inside the compiled step), compilation through
:func:`oscillators.compile_function`, the stateful runner (:meth:`make_instance`) and
batch evaluation over a population (:meth:`simulate`).

The compiled step has the signature ``step(z, q, t, dt, y, lim) -> (z_next, u)`` with
``z = [x, u_prev]`` (the previous safe command is part of the state for the rate limit).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cached_property

import casadi as ca
import numpy as np

from ..compile import CompileOptions, compile_function
from .errors import ControllerParameterError
from .servo import ServoLag, ServoLimits, servo_safe
from .spec import ParameterLayout, ParameterSpec

__all__ = ["Controller", "DEFAULT_OPTIONS"]

#: Compiler settings of every controller unless given (the toolkit defaults of
#: :class:`~oscillators.CompileOptions`).
DEFAULT_OPTIONS = CompileOptions()


def _module_names(modules: int | Sequence[str]) -> tuple[str, ...]:
    if isinstance(modules, int | np.integer):
        if modules < 1:
            raise ControllerParameterError(f"a controller needs >= 1 module, got {modules}")
        return tuple(str(k) for k in range(int(modules)))
    names = tuple(str(m) for m in modules)
    if not names or len(set(names)) != len(names):
        raise ControllerParameterError(
            f"module names must be non-empty and unique, got {list(names)}"
        )
    return names


class Controller:
    """Base class of every controller (see the module docstring for the contract).

    Parameters
    ----------
    modules
        Number of modules or their names (one set-point per module).
    homogeneous
        One module parameter set cloned into every module (``True``) or one per module.
    options
        Compiler settings passed to :func:`oscillators.compile_function`
        (default :data:`DEFAULT_OPTIONS`).
    """

    #: Short name used for compiled function names and benchmarks.
    kind: str = "controller"
    #: Whether the controller reads the measured actuator positions.
    closed_loop: bool = False
    #: Symbol type of ``prepare`` (MX keeps mapped sub-functions out of line).
    _prepare_symbol = ca.SX

    def __init__(
        self,
        modules: int | Sequence[str],
        homogeneous: bool = False,
        options: CompileOptions | None = None,
    ) -> None:
        self.modules = _module_names(modules)
        self.homogeneous = bool(homogeneous)
        self.options = DEFAULT_OPTIONS if options is None else options
        g = list(self.global_specs())
        m = list(self.module_specs())
        specs = list(g)
        if self.homogeneous:
            specs += m
        else:
            specs += [s.renamed(f"{s.name}[{mod}]") for mod in self.modules for s in m]
        self.layout = ParameterLayout(specs, owner=self.describe())
        self._n_global, self._n_module = len(g), len(m)

    # ------------------------------------------------------------------ hooks
    def global_specs(self) -> Sequence[ParameterSpec]:
        """Parameters shared by every module (e.g. the common frequency)."""
        return ()

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module (cloned or per module)."""
        return ()

    @property
    def n_state(self) -> int:
        """Number of controller states (without the stored previous command)."""
        return 0

    def initial_state(self, q: np.ndarray) -> np.ndarray:
        """Controller state at ``t = 0`` given the internal vector ``q``."""
        return np.zeros(self.n_state)

    def initial_states(self, qs: np.ndarray) -> np.ndarray:
        """Controller states at ``t = 0`` of a population, shape ``(M, n_state)``.

        ``qs`` holds one internal vector per row. Without an :meth:`initial_state` of its
        own a controller starts at 0 (no Python loop over the members).
        """
        qs = np.atleast_2d(qs)
        if type(self).initial_state is Controller.initial_state:
            return np.zeros((qs.shape[0], self.n_state))
        return np.stack([self.initial_state(q) for q in qs]).reshape(qs.shape[0], self.n_state)

    def population_prepare(self, ps: np.ndarray, options) -> np.ndarray | None:
        """Hook: internal vectors ``(M, n_q)`` of a validated population, or ``None``.

        ``None`` (the default) lets the population engine compile ``prepare`` as a kernel.
        A controller whose ``prepare`` is too large for that (the tfc normaliser) computes
        it here with a kernel of its own (``options``: the engine's
        :class:`~oscillators.population.PopulationOptions`).
        """
        return None

    def _n_internal(self) -> int:
        return len(self.layout)

    def _expand(self, p: ca.SX) -> ca.SX:
        return p

    def _update(
        self, x: ca.SX, q: ca.SX, t: ca.SX, dt: ca.SX, y: ca.SX, lim: ca.SX
    ) -> tuple[ca.SX, ca.SX]:
        raise NotImplementedError

    # ------------------------------------------------------------------ helpers
    def describe(self) -> str:
        """Human-readable name used in messages."""
        kind = "homogeneous" if self.homogeneous else "heterogeneous"
        return f"{type(self).__name__}({len(self.modules)} modules, {kind})"

    @property
    def n_modules(self) -> int:
        """Number of modules (set-points)."""
        return len(self.modules)

    @property
    def n_params(self) -> int:
        """Length of the flat parameter vector."""
        return len(self.layout)

    def split(self, p: ca.SX) -> tuple[ca.SX, ca.SX]:
        """Symbolic ``(globals, M)``: global parameters and a ``(n_module_specs, N)`` matrix."""
        g = p[: self._n_global]
        rest = p[self._n_global :]
        if self._n_module == 0:
            return g, type(p)(0, self.n_modules)
        mat = ca.reshape(rest, self._n_module, -1)
        if self.homogeneous:
            mat = ca.repmat(mat, 1, self.n_modules)
        return g, mat

    def parameters(self, values: Mapping[str, float] | None = None, **kw: float) -> np.ndarray:
        """Validated flat vector from names (defaults for the rest)."""
        return self.layout.to_vector(values, **kw)

    # ------------------------------------------------------------------ symbolic / compiled
    @cached_property
    def prepare_function(self) -> ca.Function:
        """Symbolic ``prepare(p) -> q``."""
        p = self._prepare_symbol.sym("p", self.n_params)
        return ca.Function(f"{self.kind}_prep", [p], [self._expand(p)], ["p"], ["q"])

    @cached_property
    def step_function(self) -> ca.Function:
        """Symbolic servo-safe step ``(z, q, t, dt, y, lim) -> (z_next, u)``."""
        n, nx = self.n_modules, self.n_state
        z = ca.SX.sym("z", nx + n)
        q = ca.SX.sym("q", self._n_internal())
        t, dt = ca.SX.sym("t"), ca.SX.sym("dt")
        y = ca.SX.sym("y", n)
        lim = ca.SX.sym("lim", 2 * n + 1)
        x, u_prev = z[:nx], z[nx:]
        x_next, u_raw = self._update(x, q, t, dt, y, lim)
        u = servo_safe(u_raw, u_prev, lim, dt)
        return ca.Function(
            f"{self.kind}_step",
            [z, q, t, dt, y, lim],
            [ca.vertcat(x_next, u), u],
            ["z", "q", "t", "dt", "y", "lim"],
            ["z_next", "u"],
        )

    @cached_property
    def compiled_prepare(self) -> ca.Function:
        """``prepare`` compiled to C."""
        return compile_function(self.prepare_function, self.options)

    @cached_property
    def compiled_step(self) -> ca.Function:
        """The servo-safe step compiled to C."""
        return compile_function(self.step_function, self.options)

    def prepare(self, params: Sequence[float] | np.ndarray) -> np.ndarray:
        """Validate ``params`` and return the internal vector ``q`` (compiled)."""
        p = self.layout.validate(params)
        return np.asarray(self.compiled_prepare(p)).ravel()

    def initial_z(self, q: np.ndarray, position: np.ndarray | None = None) -> np.ndarray:
        """Full initial state ``[x0, u_prev0]``; ``u_prev0`` = ``position`` or 0 (rad)."""
        u0 = np.zeros(self.n_modules) if position is None else np.asarray(position, float)
        if u0.shape != (self.n_modules,):
            raise ControllerParameterError(
                f"{self.describe()}: initial position must have {self.n_modules} values (rad), "
                f"got shape {u0.shape}"
            )
        return np.concatenate([self.initial_state(q), u0])

    # ------------------------------------------------------------------ runners
    def make_instance(
        self,
        params: Sequence[float] | np.ndarray | Mapping[str, float] | None = None,
        limits: ServoLimits | None = None,
        position: Sequence[float] | None = None,
    ):
        """Stateful runner for a co-simulation master (see :class:`ControllerInstance`).

        Parameters
        ----------
        params
            Flat vector, ``{name: value}`` or ``None`` for the defaults.
        limits
            Servo range and rate limit (default +-pi/2 rad, no rate limit).
        position
            Actuator positions at ``t = 0`` (rad), the start of the rate limit.
        """
        from .runner import ControllerInstance

        return ControllerInstance(self, params, limits or ServoLimits(), position)

    def simulate(
        self,
        params: np.ndarray,
        n_steps: int,
        dt: float = 0.01,
        limits: ServoLimits | None = None,
        plant: ServoLag | None = None,
        chunk: int = 100,
        threads: int | None = None,
        engine: str = "population",
        options=None,
        measured: bool = True,
    ):
        """Batch evaluation of a population in closed loop with a servo lag (compiled).

        ``engine="population"`` (default) runs the population-major SIMD kernel,
        ``"casadi"`` the scalar compiled block per member. See
        :func:`oscillators.controllers.batch.simulate_population`.
        """
        from .batch import simulate_population

        return simulate_population(
            self,
            params,
            n_steps,
            dt,
            limits or ServoLimits(),
            plant or ServoLag(),
            chunk,
            threads,
            engine,
            options,
            measured,
        )
