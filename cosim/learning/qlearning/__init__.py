"""Tabular Q-learning of gaits on discretised actuator positions (thesis chapter 6)."""

from cosim.learning.qlearning._agent import QSettings, epsilon_greedy, greedy, new_table, q_update
from cosim.learning.qlearning._analysis import oscillation_table, phase_differences
from cosim.learning.qlearning._cli import reproduce_cli
from cosim.learning.qlearning._learn import (
    EPISODE_COLUMNS,
    EVAL_COLUMNS,
    LEARNING_PERIODS,
    Evaluation,
    LearningSettings,
    QLearningRun,
    evaluate_greedy,
    plot_curves,
    thesis_settings,
)
from cosim.learning.qlearning._reproduce import (
    THESIS_CHAPTER6,
    THESIS_SINE_CM_S,
    learn_one,
    reproduce,
    sine_gait_speed,
)
from cosim.learning.qlearning._spaces import DiscreteSpaces
from cosim.learning.qlearning._task import (
    FLIP_REWARD,
    LocomotionTask,
    StepOutcome,
    TaskSettings,
    default_forward_angle,
    forward_velocity,
    step_reward,
)
from cosim.learning.qlearning.errors import CheckpointError, QLearningError

__all__ = [
    "CheckpointError",
    "DiscreteSpaces",
    "EPISODE_COLUMNS",
    "EVAL_COLUMNS",
    "Evaluation",
    "FLIP_REWARD",
    "LEARNING_PERIODS",
    "LearningSettings",
    "LocomotionTask",
    "QLearningError",
    "QLearningRun",
    "QSettings",
    "StepOutcome",
    "TaskSettings",
    "default_forward_angle",
    "epsilon_greedy",
    "evaluate_greedy",
    "forward_velocity",
    "greedy",
    "new_table",
    "plot_curves",
    "q_update",
    "step_reward",
    "thesis_settings",
    "THESIS_CHAPTER6",
    "THESIS_SINE_CM_S",
    "learn_one",
    "oscillation_table",
    "phase_differences",
    "reproduce",
    "reproduce_cli",
    "sine_gait_speed",
]
