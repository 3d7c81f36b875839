"""Learning runs: episodes, greedy evaluations, atomic checkpoints, exact resume, curves.

A run is a pure function of its settings and seed. Each episode starts from ``reset()`` at a
random state (Algorithm 5, line 4) and uses only the run's generator, so a checkpoint written
at an episode boundary (Q-table, visit counts, generator state, counters, curve rows) is all a
killed run needs to continue exactly as if it had not been interrupted.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from cosim.learning.qlearning._agent import QSettings, epsilon_greedy, greedy, new_table, q_update
from cosim.learning.qlearning._task import LocomotionTask, TaskSettings
from cosim.learning.qlearning.errors import CheckpointError, QLearningError
from loco_io import write_bytes as atomic_write_bytes
from loco_io import write_json as dump_json
from loco_io import write_text as atomic_write_text

__all__ = [
    "EPISODE_COLUMNS",
    "EVAL_COLUMNS",
    "LEARNING_PERIODS",
    "Evaluation",
    "LearningSettings",
    "QLearningRun",
    "evaluate_greedy",
    "plot_curves",
    "thesis_settings",
    "with_reward_options",
]

LEARNING_PERIODS = {
    "minibot": 20_000.0,
    "tripod": 50_000.0,
    "quadropod": 100_000.0,
    "ybot": 100_000.0,
}
"""Simulated learning periods of the thesis (6.5.1-6.5.4), s."""

EPISODE_COLUMNS = (
    "episode",
    "learn_time_s",
    "duration_s",
    "steps",
    "total_reward",
    "mean_reward",
    "forward_speed_m_s",
    "speed_m_s",
    "flipped",
)
EVAL_COLUMNS = (
    "episode",
    "learn_time_s",
    "duration_s",
    "steps",
    "mean_reward",
    "forward_speed_m_s",
    "speed_m_s",
    "flipped",
)


@dataclass(frozen=True)
class LearningSettings:
    """A Q-learning run.

    Parameters
    ----------
    task : TaskSettings
        Robot, discretisation and step rule.
    q : QSettings
        Learning rate, discount, exploration, initial value.
    learning_period : float
        Simulated learning time, s (thesis: 20,000 s Minibot ... 100,000 s Quadropod, Y-bot).
    eval_every : int
        Greedy evaluation every this many episodes (0: none).
    eval_duration : float
        Duration of those evaluations, s (R: 15 s).
    final_eval_duration : float
        Greedy evaluation after learning, s (thesis: 100 s).
    checkpoint_every : int
        Checkpoint every this many episodes.
    """

    task: TaskSettings = field(default_factory=TaskSettings)
    q: QSettings = field(default_factory=QSettings)
    learning_period: float = 20_000.0
    eval_every: int = 20
    eval_duration: float = 15.0
    final_eval_duration: float = 100.0
    checkpoint_every: int = 1

    def __post_init__(self) -> None:
        if not (math.isfinite(self.learning_period) and self.learning_period > 0):
            raise QLearningError(
                f"LearningSettings.learning_period must be > 0 s, got {self.learning_period!r}"
            )
        for k in ("eval_every", "checkpoint_every"):
            v = getattr(self, k)
            if int(v) != v or v < (1 if k == "checkpoint_every" else 0):
                raise QLearningError(f"LearningSettings.{k} must be a whole number, got {v!r}")
        for k in ("eval_duration", "final_eval_duration"):
            v = getattr(self, k)
            if not v > 0:
                raise QLearningError(f"LearningSettings.{k} must be > 0 s, got {v!r}")

    def as_dict(self) -> dict:
        """JSON-ready copy."""
        return asdict(self)

    def fingerprint(self) -> str:
        """Hash of the settings (a checkpoint resumes only the run it came from)."""
        return hashlib.sha256(json.dumps(self.as_dict(), sort_keys=True).encode()).hexdigest()[:16]


def thesis_settings(configuration: str, **overrides) -> LearningSettings:
    """Thesis settings for a configuration: its learning period and the (R) defaults.

    ``overrides`` replace fields of :class:`LearningSettings`; ``task=`` / ``q=`` may be dicts of
    fields to replace in the defaults.
    """
    task = overrides.pop("task", {})
    q = overrides.pop("q", {})
    ts = task if isinstance(task, TaskSettings) else TaskSettings(configuration, **task)
    qs = q if isinstance(q, QSettings) else QSettings(**q)
    period = LEARNING_PERIODS.get(configuration, 100_000.0)
    base = LearningSettings(task=ts, q=qs, learning_period=period)
    return replace(base, **overrides)


def with_reward_options(
    settings: LearningSettings, velocity_scale: float | None = None, q0: float | None = None
) -> LearningSettings:
    """``settings`` with the reward's velocity scale and the initial Q value replaced.

    ``None`` keeps the value (the thesis reconstruction: scale 1 for ``v_f`` in m/s, Q0 = 20).
    """
    if velocity_scale is not None:
        task = replace(settings.task, velocity_scale=float(velocity_scale))
        settings = replace(settings, task=task)
    if q0 is not None:
        settings = replace(settings, q=replace(settings.q, q0=float(q0)))
    return settings


@dataclass
class Evaluation:
    """A greedy run of the learnt policy.

    Attributes: ``time`` (s), ``q`` and ``targets`` (rad, one row per control tick), ``position``
    (marker, m), summary figures ``mean_reward``, ``forward_speed`` and ``speed`` (m/s: forward
    displacement in the robot frame, summed per step, and start-to-end distance, over the
    duration), ``steps`` and ``flipped``.
    """

    time: np.ndarray
    q: np.ndarray
    targets: np.ndarray
    position: np.ndarray
    mean_reward: float
    forward_speed: float
    speed: float
    steps: int
    flipped: bool

    @property
    def duration(self) -> float:
        """Evaluated time, s."""
        return float(self.time[-1]) if self.time.size else 0.0


def evaluate_greedy(task: LocomotionTask, table: np.ndarray, duration: float) -> Evaluation:
    """Follow the greedy policy (eq. 6.25) from the middle state for ``duration`` s."""
    sp = task.spaces
    lv = task.reset(None)
    s = sp.encode(lv)
    rows_t, rows_q, rows_tg, rows_p = [0.0], [task.sim.joint_positions()], [task.targets], []
    rows_p.append(task.sim.marker_state()[0])

    def tick(sim) -> None:
        rows_t.append(sim.time)
        rows_q.append(sim.joint_positions())
        rows_tg.append(task.targets)
        rows_p.append(sim.marker_state()[0])

    rewards, fwd, steps, flipped = 0.0, 0.0, 0, False
    while task.time < duration - 1e-9:
        a = greedy(table, s)
        out = task.step(sp.positions(lv + sp.action_vector(a)), on_tick=tick)
        rewards += out.reward
        fwd += out.forward_velocity * out.duration
        steps += 1
        if out.flipped:
            flipped = True
            break
        lv = sp.discretise(task.sim.joint_positions())
        s = sp.encode(lv)
    t = np.asarray(rows_t)
    pos = np.asarray(rows_p)
    dur = max(float(t[-1]), 1e-12)
    return Evaluation(
        time=t,
        q=np.asarray(rows_q),
        targets=np.asarray(rows_tg),
        position=pos,
        mean_reward=rewards / max(steps, 1),
        forward_speed=fwd / dur,
        speed=float(np.linalg.norm(pos[-1, :2] - pos[0, :2])) / dur,
        steps=steps,
        flipped=flipped,
    )


class QLearningRun:
    """One learning run of a configuration from one seed, checkpointed in ``out_dir``.

    Parameters
    ----------
    settings : LearningSettings
        The run.
    seed : int or numpy.random.SeedSequence
        Seed of the run's generator (start states and exploration).
    out_dir : path, optional
        Folder of ``checkpoint.npz`` (and the outputs of :meth:`write_outputs`); a checkpoint
        found there is resumed (it must come from the same settings and seed).
    task : LocomotionTask, optional
        A task to reuse (its settings must equal ``settings.task``).
    """

    CHECKPOINT = "checkpoint.npz"

    def __init__(
        self,
        settings: LearningSettings,
        seed: int | np.random.SeedSequence = 0,
        out_dir: str | Path | None = None,
        task: LocomotionTask | None = None,
    ) -> None:
        self.settings = settings
        self.seed_sequence = (
            seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(int(seed))
        )
        self.out_dir = None if out_dir is None else Path(out_dir)
        if task is not None and task.settings != settings.task:
            raise QLearningError("QLearningRun: the task's settings differ from settings.task")
        self.task = task or LocomotionTask(settings.task)
        sp = self.task.spaces
        self.rng = np.random.default_rng(self.seed_sequence)
        self.table = new_table(sp.valid_table(), settings.q.q0)
        self.visits = np.zeros((sp.n_states, sp.n_actions), dtype=np.int64)
        self.episode = 0
        self.learn_time = 0.0
        self.steps = 0
        self.episode_rows: list[tuple] = []
        self.eval_rows: list[tuple] = []
        self.resumed_from: int | None = None
        if self.out_dir is not None and (self.out_dir / self.CHECKPOINT).exists():
            self._load(self.out_dir / self.CHECKPOINT)

    # ------------------------------------------------------------------ spaces
    def counts(self) -> dict[str, int]:
        """State, action and valid state-action pair counts."""
        sp = self.task.spaces
        return {"states": sp.n_states, "actions": sp.n_actions, "state_action_pairs": sp.n_pairs}

    # ------------------------------------------------------------------ learning
    @property
    def done(self) -> bool:
        """The learning period has been used up."""
        return self.learn_time >= self.settings.learning_period - 1e-9

    def run_episode(self) -> tuple:
        """One episode (Algorithm 5, lines 4-15); returns its curve row."""
        st, task, sp = self.settings, self.task, self.task.spaces
        qs = st.q
        lv = task.reset(self.rng.integers(0, sp.levels, sp.n_modules))
        s = sp.encode(lv)
        total, fwd, steps, flipped = 0.0, 0.0, 0, False
        p0 = task.sim.marker_state()[0]
        limit = min(st.task.episode_duration, st.learning_period - self.learn_time)
        while task.time < limit - 1e-9:
            a = epsilon_greedy(self.table, s, sp.valid_mask(s), qs.epsilon, self.rng)
            out = task.step(sp.positions(lv + sp.action_vector(a)))
            lv2 = sp.discretise(task.sim.joint_positions())
            s2 = sp.encode(lv2)
            q_update(self.table, s, a, out.reward, s2, out.flipped, qs.alpha, qs.gamma)
            self.visits[s, a] += 1
            total += out.reward
            fwd += out.forward_velocity * out.duration
            steps += 1
            if out.flipped:
                flipped = True
                break
            s, lv = s2, lv2
        dur = task.time
        p1 = task.sim.marker_state()[0]
        row = (
            self.episode,
            self.learn_time + dur,
            dur,
            steps,
            total,
            total / max(steps, 1),
            fwd / dur,
            float(np.linalg.norm(p1[:2] - p0[:2])) / dur,
            int(flipped),
        )
        self.episode += 1
        self.learn_time += dur
        self.steps += steps
        self.episode_rows.append(row)
        return row

    def evaluate(self, duration: float | None = None) -> Evaluation:
        """Greedy evaluation of the current table (does not touch the run's generator)."""
        return evaluate_greedy(self.task, self.table, duration or self.settings.eval_duration)

    def run(self, max_episodes: int | None = None, progress=None) -> QLearningRun:
        """Learn until the learning period is used up (or ``max_episodes`` more episodes).

        Checkpoints every ``checkpoint_every`` episodes and at the end (if ``out_dir``).
        ``progress(run, row)`` is called after every episode.
        """
        st = self.settings
        n = 0
        while not self.done and (max_episodes is None or n < max_episodes):
            row = self.run_episode()
            n += 1
            if st.eval_every and self.episode % st.eval_every == 0:
                ev = self.evaluate()
                self.eval_rows.append(
                    (
                        self.episode,
                        self.learn_time,
                        ev.duration,
                        ev.steps,
                        ev.mean_reward,
                        ev.forward_speed,
                        ev.speed,
                        int(ev.flipped),
                    )
                )
            if progress is not None:
                progress(self, row)
            if self.out_dir is not None and self.episode % st.checkpoint_every == 0:
                self.save_checkpoint()
        if self.out_dir is not None:
            self.save_checkpoint()
        return self

    # ------------------------------------------------------------------ checkpoints
    def _meta(self) -> dict:
        return {
            "fingerprint": self.settings.fingerprint(),
            "entropy": str(self.seed_sequence.entropy),
            "spawn_key": list(self.seed_sequence.spawn_key),
            "episode": self.episode,
            "learn_time": self.learn_time,
            "steps": self.steps,
            "rng": self.rng.bit_generator.state,
        }

    def save_checkpoint(self, path: str | Path | None = None) -> Path:
        """Write the run's state atomically (temporary file in the folder + ``os.replace``)."""
        if path is None:
            if self.out_dir is None:
                raise CheckpointError("save_checkpoint: no path and no out_dir")
            self.out_dir.mkdir(parents=True, exist_ok=True)
            path = self.out_dir / self.CHECKPOINT
        buf = io.BytesIO()
        np.savez_compressed(
            buf,
            table=self.table,
            visits=self.visits,
            episodes=np.asarray(self.episode_rows, dtype=float).reshape(-1, len(EPISODE_COLUMNS)),
            evals=np.asarray(self.eval_rows, dtype=float).reshape(-1, len(EVAL_COLUMNS)),
            meta=np.frombuffer(json.dumps(self._meta()).encode(), dtype=np.uint8),
        )
        return atomic_write_bytes(path, buf.getvalue())

    def _load(self, path: Path) -> None:
        try:
            with np.load(path) as z:
                meta = json.loads(bytes(z["meta"]).decode())
                table, visits = z["table"], z["visits"]
                episodes, evals = z["episodes"], z["evals"]
        except Exception as exc:
            raise CheckpointError(f"checkpoint {path}: cannot be read ({exc})") from exc
        if meta["fingerprint"] != self.settings.fingerprint():
            raise CheckpointError(f"checkpoint {path}: written by a run with other settings")
        ss = self.seed_sequence
        if meta["entropy"] != str(ss.entropy) or tuple(meta["spawn_key"]) != tuple(ss.spawn_key):
            raise CheckpointError(f"checkpoint {path}: written by a run with another seed")
        if table.shape != self.table.shape:
            raise CheckpointError(
                f"checkpoint {path}: Q-table shape {table.shape} != {self.table.shape}"
            )
        self.table, self.visits = table.copy(), visits.copy()
        self.episode, self.learn_time = meta["episode"], meta["learn_time"]
        self.steps = meta["steps"]
        self.rng.bit_generator.state = meta["rng"]
        self.episode_rows = [_row(r, EPISODE_COLUMNS) for r in episodes]
        self.eval_rows = [_row(r, EVAL_COLUMNS) for r in evals]
        self.resumed_from = self.episode

    # ------------------------------------------------------------------ outputs
    def summary(self) -> dict:
        """JSON-ready summary of the run so far."""
        ep = np.asarray(self.episode_rows, dtype=float).reshape(-1, len(EPISODE_COLUMNS))
        ev = np.asarray(self.eval_rows, dtype=float).reshape(-1, len(EVAL_COLUMNS))
        return {
            "configuration": self.settings.task.configuration,
            "settings": self.settings.as_dict(),
            "seed_entropy": str(self.seed_sequence.entropy),
            "counts": self.counts(),
            "episodes": self.episode,
            "learn_time_s": self.learn_time,
            "learning_period_s": self.settings.learning_period,
            "steps": self.steps,
            "mean_step_s": self.learn_time / self.steps if self.steps else None,
            "flips": int(ep[:, 8].sum()) if ep.size else 0,
            "visited_pairs": int((self.visits > 0).sum()),
            "last_greedy_forward_speed_m_s": float(ev[-1, 5]) if ev.size else None,
            "best_greedy_forward_speed_m_s": float(ev[:, 5].max()) if ev.size else None,
            "resumed_from_episode": self.resumed_from,
        }

    def write_outputs(self, out_dir: str | Path | None = None, stem: str = "qlearning") -> dict:
        """Curves as CSV (``<stem>_episodes.csv``, ``<stem>_greedy.csv``), PNG and JSON."""
        out = Path(out_dir or self.out_dir or ".")
        out.mkdir(parents=True, exist_ok=True)
        atomic_write_text(out / f"{stem}_episodes.csv", _csv(EPISODE_COLUMNS, self.episode_rows))
        atomic_write_text(out / f"{stem}_greedy.csv", _csv(EVAL_COLUMNS, self.eval_rows))
        plot_curves(self.episode_rows, self.eval_rows, out / f"{stem}_curves.png",
                    title=f"Q-learning, {self.settings.task.configuration}")
        s = self.summary()
        dump_json(out / f"{stem}_summary.json", s)
        return s


def _row(r: np.ndarray, cols: tuple[str, ...]) -> tuple:
    ints = {"episode", "steps", "flipped"}
    return tuple(int(v) if c in ints else float(v) for c, v in zip(cols, r, strict=True))


def _csv(cols: tuple[str, ...], rows: list[tuple]) -> str:
    lines = [",".join(cols)]
    lines += [",".join(repr(v) if isinstance(v, float) else str(v) for v in r) for r in rows]
    return "\n".join(lines) + "\n"


def _robust_limits(episodes: np.ndarray, greedy: np.ndarray) -> tuple[float, float] | None:
    """Y limits that show every greedy point and the central 98 % of the episode points."""
    parts = [greedy[np.isfinite(greedy)]]
    e = episodes[np.isfinite(episodes)]
    if e.size:
        parts.append(np.percentile(e, [1.0, 99.0]))
    v = np.concatenate(parts)
    if not v.size:
        return None
    lo, hi = float(v.min()), float(v.max())
    pad = 0.08 * (hi - lo) if hi > lo else max(0.05 * abs(hi), 0.05)
    return lo - pad, hi + pad


def _running_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Trailing mean over the last ``n`` values (fewer at the start)."""
    c = np.cumsum(np.insert(x, 0, 0.0))
    k = np.arange(1, x.size + 1)
    lo = np.maximum(k - n, 0)
    return (c[k] - c[lo]) / (k - lo)


def plot_curves(episode_rows, eval_rows, path: Path, title: str = "", window: int = 20) -> Path:
    """Reward and speed against learning time, as a PNG (atomic).

    Per episode (epsilon-greedy) as points with their trailing mean over ``window`` episodes,
    and the periodic greedy evaluations. The y range shows every greedy point and the central
    98 % of the episodes (short flipped episodes reach tens of cm/s); how many episode points
    lie outside is written in the panel.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ep = np.asarray(episode_rows, dtype=float).reshape(-1, len(EPISODE_COLUMNS))
    ev = np.asarray(eval_rows, dtype=float).reshape(-1, len(EVAL_COLUMNS))
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    panels = (
        (axes[0], 5, 4, 1.0, "mean reward per step"),
        (axes[1], 6, 5, 100.0, "forward speed, cm/s"),
    )
    for ax, ep_col, ev_col, scale, label in panels:
        e = scale * ep[:, ep_col] if ep.size else np.empty(0)
        g = scale * ev[:, ev_col] if ev.size else np.empty(0)
        if e.size:
            ax.plot(ep[:, 1], e, ".", ms=2, color="0.6", label="episode (epsilon-greedy)")
            ax.plot(ep[:, 1], _running_mean(e, window), "-", lw=1.2, color="C0",
                    label=f"episodes, mean of the last {window}")
        if g.size:
            ax.plot(ev[:, 1], g, "o-", ms=4, color="C1", label="greedy evaluation")
        lim = _robust_limits(e, g)
        if lim is not None:
            ax.set_ylim(*lim)
            off = int(((e < lim[0]) | (e > lim[1])).sum())
            if off:
                ax.text(0.99, 0.02, f"{off} episode(s) off scale", transform=ax.transAxes,
                        ha="right", va="bottom", fontsize=8, color="0.35")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].set_xlabel("simulated learning time, s")
    axes[0].set_title(title)
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())
