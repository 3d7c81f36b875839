"""The robot evaluation task: a compiled controller drives an Exudyn robot; fitness = distance.

:class:`GaitSpec` says what to evaluate (morphology, controller family, duration, friction,
contact and divergence settings); :meth:`GaitTask.build` turns it, in the calling process,
into a picklable :class:`GaitTask` that carries the controller's generated C source and its
SHA-256. On a worker the task checks the hash, builds the shared library from that source (or
finds it in the worker's cache, ``$LOCO_COSIM_CACHE``), builds the robot once per process and
then evaluates candidates: reset the robot, run the compiled controller's servo-safe step
every ``control_step`` and hand its set-points to the robot for ``duration`` seconds.

Fitness (thesis 5.3.1): the horizontal distance from the marker's start to its end position
(m). A robot that ends flipped (the marker part upside down) fell: a ``"fell"`` failure with
fitness 0, as the thesis scores falls; a simulation that diverges (NaN, bodies too fast,
falling through the ground) is a ``"diverged"`` failure with fitness 0.

The candidate's parameter vector is the controller's flat vector (its
:class:`~oscillators.controllers.ParameterLayout` order; for the sinusoidal controller
``f`` then ``A, O, phi`` per module); :attr:`GaitTask.names` and :meth:`GaitTask.bounds`
give the names and bounds an optimiser needs.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .phases import phase_statistics
from .records import BoundedVector, Candidate, EvaluationError, EvaluationFailed, TaskResult
from .spaces import SPACES, SearchSpace, make_space

__all__ = ["CompiledSource", "GaitSpec", "GaitTask", "controller_kinds"]

#: :meth:`Candidate.stream` purposes of the gait task: start angles, initial CPG phases.
STREAM_START, STREAM_PHASES = 0, 1


def _controller_classes() -> dict[str, tuple[type, dict]]:
    # The seam to the controller registry: a kind (the names of cosim's controller registry,
    # the ``kind`` of the oscillators class) -> the Controller class and its fixed options;
    # built from the morphology's module names (plus GaitSpec.controller_options).
    from oscillators import controllers as oc

    return {
        "sinusoidal": (oc.SinusoidalController, {}),
        "ffc": (oc.FourierController, {"harmonics": 1}),
        "tfc": (oc.FourierController, {"harmonics": 2}),
        "invsin": (oc.InverseSinusoidalController, {}),
        "neural": (oc.NeuralOscillatorController, {}),
        "cpg": (oc.CpgController, {}),
    }


def controller_kinds() -> tuple[str, ...]:
    """Controller kinds a :class:`GaitSpec` accepts."""
    return tuple(_controller_classes())


@dataclass(frozen=True)
class GaitSpec:
    """What one robot evaluation is.

    Parameters
    ----------
    morphology : str
        Built-in morphology name (``"ybot"``, ``"tripod"``, ...) or a morphology file.
    controller : str
        Controller kind (:func:`controller_kinds`: ``"sinusoidal"`` (thesis eq. 3.1),
        ``"ffc"``, ``"tfc"`` (Fourier, 1 and 2 harmonics), ``"invsin"``, ``"neural"``,
        ``"cpg"`` (the paper's CPG on the morphology's connection graph, every bias 0 and
        weight 5 /s by default, loops filled)), the names of :mod:`cosim`'s controller
        registry.
    duration : float
        Simulated time of one evaluation, s (thesis: 10 s).
    cof : float
        Coefficient of friction with the ground.
    control_step : float
        Controller step and set-point interval, s (10 ms as the paper's controllers).
    contact_corners : str
        Contact spheres of :class:`multibody.ContactSettings` (``"all"``: evolved gaits tip
        modules onto their sides).
    max_speed, max_angular_speed : float
        Divergence limits of :class:`multibody.SimSettings`, m/s and rad/s (a crawling
        module stays below 1 m/s).
    max_rate : float
        Rate limit of the controller's servo-safe output, rad/s (``inf``: none; the robot's
        servo model limits the speed anyway).
    homogeneous : bool, optional
        One module parameter set cloned into every module; ``None``: the class's default
        (heterogeneous sinusoidal and Fourier, homogeneous inverse-sinusoid and neural).
    controller_options : tuple of (str, value)
        More keyword arguments of the controller class (e.g. ``(("harmonics", 3),)``).
    start_spread : float
        Start pose perturbation, rad (>= 0): every joint starts at an angle drawn uniformly
        in ``[-start_spread, start_spread]`` (clipped to the servo range) from the
        candidate's own random stream (:meth:`Candidate.stream`, its run seed and identity
        including ``trial``, never the worker), so repeated trials of one gait differ and the
        records stay engine-independent. 0 (default): the built pose, no draw.
    phase_metrics : bool
        Record the joint angles and add metric ``"phase"``: per module pair the circular
        mean and SD of the phase difference after ``phase_settle`` (see
        :func:`~cosim.learning.evaluation.phases.phase_statistics`); ``None`` with a
        ``"phase_note"`` when the window holds fewer than two periods of the gait.
    phase_settle : float
        Settling time before the phase analysis window, s (< ``duration``).
    tip_check : float
        Interval of the tip-over check, s (rounded to whole control steps): metrics
        ``tipped`` and ``tipped_at_s`` (the first check at which the marker part was flipped,
        ``None`` if never), whatever the robot does afterwards.
    space : str
        Search space (a name of :data:`~cosim.learning.evaluation.spaces.SPACES`): the
        candidates' vectors are its coordinates, expanded to the controller's full vector on
        the worker. ``"full"`` (default): the full vector itself.
    """

    morphology: str = "ybot"
    controller: str = "sinusoidal"
    duration: float = 10.0
    cof: float = 0.8
    control_step: float = 0.01
    contact_corners: str = "all"
    max_speed: float = 2.0
    max_angular_speed: float = 60.0
    max_rate: float = math.inf
    homogeneous: bool | None = None
    controller_options: tuple[tuple[str, Any], ...] = field(default_factory=tuple)
    start_spread: float = 0.0
    phase_metrics: bool = False
    phase_settle: float = 2.0
    tip_check: float = 0.1
    space: str = "full"

    def __post_init__(self) -> None:
        kinds = controller_kinds()
        if self.controller not in kinds:
            raise EvaluationError(
                f"GaitSpec.controller must be one of {kinds}, got {self.controller!r}"
            )
        if self.space not in SPACES:
            raise EvaluationError(
                f"GaitSpec.space must be one of {SPACES.names()}, got {self.space!r}"
            )
        for name in ("duration", "control_step", "cof", "max_speed", "max_angular_speed"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise EvaluationError(f"GaitSpec.{name} must be a finite number > 0, got {v!r}")
        if not self.max_rate > 0:
            raise EvaluationError(f"GaitSpec.max_rate must be > 0 rad/s, got {self.max_rate!r}")
        n = self.duration / self.control_step
        if abs(n - round(n)) > 1e-9 * max(1.0, n):
            raise EvaluationError(
                f"GaitSpec.duration ({self.duration} s) must be a whole number of control "
                f"steps ({self.control_step} s)"
            )
        if not (isinstance(self.tip_check, int | float) and self.tip_check > 0):
            raise EvaluationError(f"GaitSpec.tip_check must be > 0 s, got {self.tip_check!r}")
        if not (math.isfinite(self.start_spread) and 0 <= self.start_spread <= math.pi):
            raise EvaluationError(
                f"GaitSpec.start_spread must be in [0, pi] rad, got {self.start_spread!r}"
            )
        if self.phase_metrics and not 0 <= self.phase_settle < self.duration:
            raise EvaluationError(
                f"GaitSpec.phase_settle must be in [0, duration = {self.duration}) s, "
                f"got {self.phase_settle!r}"
            )

    @property
    def steps(self) -> int:
        """Control steps per evaluation."""
        return int(round(self.duration / self.control_step))

    @property
    def tip_every(self) -> int:
        """Control steps between tip-over checks (``tip_check`` rounded, at least 1)."""
        return max(1, int(round(self.tip_check / self.control_step)))

    def sim_settings(self):
        """The :class:`multibody.SimSettings` of the robot."""
        from multibody import ContactSettings, SimSettings

        return SimSettings(
            cof=self.cof,
            contact=ContactSettings(corners=self.contact_corners),
            max_speed=self.max_speed,
            max_angular_speed=self.max_angular_speed,
        )

    def make_controller(
        self, modules: tuple[str, ...], edges: tuple[tuple[str, str], ...] | None = None
    ):
        """The controller object for ``modules`` (uncompiled).

        ``edges`` (the morphology's connection graph, module pairs) are needed by the CPG:
        one coupling per edge (weight 5 /s, bias 0; a loop's last bias filled).
        """
        cls, fixed = _controller_classes()[self.controller]
        kw = {**fixed, **dict(self.controller_options)}
        if self.homogeneous is not None:
            kw["homogeneous"] = self.homogeneous
        if self.controller == "cpg":
            from oscillators.graph import from_connection_graph

            if edges is None:
                raise EvaluationError("the cpg controller needs the morphology's connection graph")
            return cls(from_connection_graph(modules, edges, fill=True), **kw)
        return cls(modules, **kw)


@dataclass(frozen=True)
class CompiledSource:
    """Generated C of one CasADi function, with the SHA-256 of the text.

    Parameters
    ----------
    name : str
        Exported function name.
    source : str
        C source (:func:`oscillators.compile.generated_source`).
    sha256 : str
        Hex digest of ``source`` (UTF-8).
    """

    name: str
    source: str
    sha256: str

    @classmethod
    def of(cls, function) -> CompiledSource:
        """Source and hash of a CasADi function."""
        from oscillators.compile import generated_source

        src = generated_source(function)
        return cls(function.name(), src, hashlib.sha256(src.encode()).hexdigest())

    def verify(self) -> None:
        """Raise :class:`EvaluationError` unless ``source`` has the hash ``sha256``."""
        digest = hashlib.sha256(self.source.encode()).hexdigest()
        if digest != self.sha256:
            raise EvaluationError(
                f"the C source of {self.name!r} does not match its hash (got {digest[:12]}, "
                f"expected {self.sha256[:12]}): the task was altered on the way"
            )

    def load(self, options=None):
        """Check the hash, then build (or load from the cache) and load the library."""
        from oscillators.compile import compile_source

        self.verify()
        return compile_source(self.name, self.source, options)


@dataclass(frozen=True)
class GaitTask(BoundedVector):
    """Picklable evaluation of a controller on a robot (build it with :meth:`build`).

    Attributes
    ----------
    spec : GaitSpec
        The evaluation.
    modules : tuple of str
        Controlled modules (the morphology's modules, in joint order).
    names : tuple of str
        Names of the candidates' vector: the search space's coordinates (for ``"full"``
        the controller's parameters in layout order).
    lower, upper : tuple of float
        Bounds of the candidates' vector.
    step, prepare : CompiledSource
        The controller's compiled servo-safe step and parameter preparation, as C source.
    edges : tuple of (str, str)
        The morphology's connection graph (the CPG's couplings).
    space : SearchSpace
        The search space (candidate vector -> the controller's full vector).
    """

    spec: GaitSpec
    modules: tuple[str, ...]
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    step: CompiledSource
    prepare: CompiledSource
    edges: tuple[tuple[str, str], ...] = ()
    space: SearchSpace | None = None

    @classmethod
    def build(cls, spec: GaitSpec | None = None) -> GaitTask:
        """Generate the controller's C for ``spec`` here (no compiler needed on this side)."""
        from multibody import load_morphology

        spec = spec or GaitSpec()
        morph = load_morphology(spec.morphology)
        modules = tuple(morph.module_names)
        if len(modules) != len(morph.joint_names):
            raise EvaluationError(
                f"GaitSpec.morphology {spec.morphology!r}: {len(modules)} modules but "
                f"{len(morph.joint_names)} joints; the gait task drives one hinge per module"
            )
        if spec.start_spread > 0 and morph.has_loops:
            raise EvaluationError(
                f"GaitSpec.start_spread: {spec.morphology!r} has a closed kinematic loop, so "
                "it can only start at zero joint angles; use start_spread = 0"
            )
        edges = tuple(morph.connection_graph()[1])
        c = spec.make_controller(modules, edges)
        space = make_space(spec.space, c, "GaitSpec.space")
        return cls(
            spec,
            modules,
            space.names,
            space.lower,
            space.upper,
            CompiledSource.of(c.step_function),
            CompiledSource.of(c.prepare_function),
            edges,
            space,
        )

    def full_vector(self, params) -> np.ndarray:
        """The controller's full parameter vector of a candidate vector (the space's ``z``)."""
        if self.space is None:
            return np.asarray(params, dtype=float)
        return self.space.expand(params)

    @property
    def full_names(self) -> tuple[str, ...]:
        """Names of the controller's full parameter vector."""
        return self.names if self.space is None else self.space.layout

    def __call__(self, candidate: Candidate) -> TaskResult:
        """Evaluate one candidate (on a worker): fitness = distance start -> end, m."""
        from multibody import SimulationDiverged
        from oscillators.controllers import ServoLimits

        sim, controller = _runtime(self)
        spec = self.spec
        params = candidate.vector
        if params.shape != (self.size,):
            raise EvaluationError(
                f"candidate {candidate.key} has {params.size} parameters, the {spec.controller} "
                f"controller on {spec.morphology!r} takes {self.size} ({', '.join(self.names)})"
            )
        if not np.all(np.isfinite(params)):
            raise EvaluationFailed("nan", f"non-finite parameters {params.tolist()}")
        full = self.full_vector(params)
        q0 = None
        if spec.start_spread > 0:
            n = len(self.modules)
            q0 = candidate.stream(STREAM_START).uniform(-spec.start_spread, spec.start_spread, n)
        sim.reset(q0)
        if q0 is not None:
            q0 = np.array(sim.commanded_angles(), dtype=float)  # as clipped by the robot
        p0 = sim.marker_pose()[1]
        inst = controller.make_instance(full, ServoLimits(max_rate=spec.max_rate), q0)
        if controller.kind == "cpg":  # random initial phases, as the paper's trials (R)
            z, ticks, n_steps, p = inst.get_state()
            n = controller.n_modules
            z[0 : 5 * n : 5] = candidate.stream(STREAM_PHASES).uniform(0.0, 2 * math.pi, n)
            inst.set_state((z, ticks, n_steps, p))
        dt, closed = spec.control_step, controller.closed_loop
        every = spec.tip_every
        record = np.empty((spec.steps, len(self.modules))) if spec.phase_metrics else None
        tipped_at = None
        t = 0.0
        try:
            for k in range(spec.steps):
                t = k * dt
                u = inst.step(dt, sim.joint_positions() if closed else None)
                if not math.isfinite(float(u.sum())):
                    raise EvaluationFailed("nan", f"controller output {u.tolist()} at t = {t} s")
                sim.set_targets(u)
                sim.advance(dt)
                if record is not None:
                    record[k] = sim.joint_positions()
                if tipped_at is None and (k + 1) % every == 0 and not sim.upright():
                    tipped_at = (k + 1) * dt
        except SimulationDiverged as exc:
            metrics = {"time_s": exc.time, "tipped": tipped_at is not None}
            metrics["tipped_at_s"] = tipped_at
            raise EvaluationFailed("diverged", str(exc), metrics) from None
        s = sim.read_sensors()
        d = s.marker_position - p0
        dist = float(math.hypot(d[0], d[1]))
        metrics = {
            "distance_m": dist,
            "speed_cm_s": 100.0 * dist / spec.duration,
            "displacement_m": d.tolist(),
            "heading_rad": float(s.heading),
            "upright": bool(s.upright),
            "solver_steps": int(sim.solver_steps),
            "tipped": tipped_at is not None or not s.upright,
            "tipped_at_s": tipped_at if tipped_at is not None or s.upright else spec.duration,
        }
        if q0 is not None:
            metrics["start_angles_rad"] = q0.tolist()
        if record is not None:
            try:
                metrics["phase"] = phase_statistics(record, dt, spec.phase_settle, self.modules)
            except EvaluationError as exc:  # e.g. a gait too slow for the window: no phases
                metrics["phase"] = None
                metrics["phase_note"] = str(exc)
        if not s.upright:
            raise EvaluationFailed(
                "fell", "the robot ended flipped (marker part upside down)", metrics
            )
        return TaskResult(dist, metrics)


# per worker process: built robots and loaded controllers, keyed by what defines them
_RUNTIMES: dict[tuple, tuple] = {}


def _runtime(task: GaitTask):
    task.step.verify()  # ~20 us: a task altered on the way never reaches a cached library
    task.prepare.verify()
    key = (task.spec, task.step.sha256, task.prepare.sha256)
    hit = _RUNTIMES.get(key)
    if hit is None:
        from multibody import build_robot, load_morphology

        sim = build_robot(load_morphology(task.spec.morphology), task.spec.sim_settings())
        controller = task.spec.make_controller(task.modules, task.edges)
        # the libraries come from the task's source (rebuilt here when this machine's cache
        # lacks them), not from this machine's CasADi: every worker runs the same C
        controller.__dict__["compiled_step"] = task.step.load(controller.options)
        controller.__dict__["compiled_prepare"] = task.prepare.load(controller.options)
        hit = _RUNTIMES[key] = (sim, controller)
    return hit
