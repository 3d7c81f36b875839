"""Gymnasium ids ``loco_cosim/<Configuration>-v0`` for every registered morphology."""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from multibody import MORPHOLOGIES

__all__ = ["NAMESPACE", "env_id", "register_envs"]

NAMESPACE = "loco_cosim"


def env_id(configuration: str) -> str:
    """Gymnasium id of a configuration: ``minibot`` -> ``loco_cosim/Minibot-v0``."""
    name = "".join(p[:1].upper() + p[1:] for p in configuration.split("_"))
    return f"{NAMESPACE}/{name}-v0"


def register_envs() -> tuple[str, ...]:
    """Register one id per ``multibody.MORPHOLOGIES`` name (idempotent); returns the ids."""
    ids = []
    for cfg in MORPHOLOGIES.names():
        i = env_id(cfg)
        if i not in registry:
            register(
                id=i,
                entry_point="cosim.learning.envs._locomotion:LocomotionEnv",
                kwargs={"configuration": cfg},
                max_episode_steps=None,
            )
        ids.append(i)
    return tuple(ids)
