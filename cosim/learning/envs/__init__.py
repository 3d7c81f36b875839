"""Gymnasium environments of modular-robot locomotion (``loco_cosim/<Configuration>-v0``).

Importing this package registers the ids: ``import cosim.learning.envs`` then
``gymnasium.make("loco_cosim/Minibot-v0")``, or in one go
``gymnasium.make("cosim.learning.envs:loco_cosim/Minibot-v0")``.
"""

from cosim.learning.envs._locomotion import ACTION_TYPES, LocomotionEnv
from cosim.learning.envs._registration import NAMESPACE, env_id, register_envs

ENV_IDS = register_envs()
"""The registered ids, one per shipped configuration."""

__all__ = ["ACTION_TYPES", "ENV_IDS", "NAMESPACE", "LocomotionEnv", "env_id", "register_envs"]
