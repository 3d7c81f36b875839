"""Name -> entry point registries (the model: Gymnasium's ``register(id, entry_point)``).

A :class:`Registry` maps names to entry points: a callable, or a ``"module:attribute"``
string imported on first use. :meth:`Registry.make` calls the entry point; an unknown name is a
:class:`~cosim.errors.RegistryError` listing the registered names. Deprecated aliases resolve
to their new name with a :class:`DeprecationWarning`.

Plugins: :func:`load_plugins` imports modules named in ``LOCO_COSIM_PLUGINS`` (comma
separated) and every entry point of the group ``loco_cosim.plugins``; a plugin module
registers its names on import (``python -m cosim.run --plugin MODULE`` does the same).
"""

from __future__ import annotations

import importlib
import os
import warnings
from collections.abc import Callable, Iterable
from typing import Any, Generic, TypeVar

from .errors import RegistryError

__all__ = ["PLUGIN_ENV", "PLUGIN_GROUP", "Registry", "load_plugins"]

T = TypeVar("T")
PLUGIN_ENV = "LOCO_COSIM_PLUGINS"
PLUGIN_GROUP = "loco_cosim.plugins"


class Registry(Generic[T]):
    """Entry points by name.

    The methods of :class:`multibody.Registry`, plus lazy entry points and deprecated
    aliases (that one is not reused: importing it imports Exudyn, which ``import cosim``
    avoids).

    Parameters
    ----------
    what
        What the names name, for messages (``"controller"``, ``"link policy"``).
    """

    def __init__(self, what: str) -> None:
        self.what = what
        self._entries: dict[str, Callable[..., T] | str] = {}
        self._aliases: dict[str, str] = {}

    def register(
        self, name: str, entry_point: Callable[..., T] | str, *, replace: bool = False
    ) -> None:
        """Register ``entry_point`` (callable or ``"module:attribute"``) under ``name``.

        Raises
        ------
        RegistryError
            ``name`` is taken (and ``replace`` is False) or not a plain identifier.
        """
        if not (isinstance(name, str) and name.replace("_", "").replace("-", "").isalnum()):
            raise RegistryError(f"{self.what} name must be a word like 'sinusoidal': {name!r}")
        if not replace and (name in self._entries or name in self._aliases):
            raise RegistryError(f"{self.what} {name!r} is already registered")
        if isinstance(entry_point, str) and ":" not in entry_point:
            raise RegistryError(
                f"{self.what} {name!r}: entry point {entry_point!r} is not 'module:attribute'"
            )
        self._entries[name] = entry_point

    def deprecate(self, alias: str, name: str) -> None:
        """Accept ``alias`` for ``name`` for one release, with a DeprecationWarning."""
        self.canonical(name)
        self._aliases[alias] = name

    def names(self) -> tuple[str, ...]:
        """Registered names in registration order (aliases left out)."""
        return tuple(self._entries)

    def accepted(self) -> tuple[str, ...]:
        """Registered names and their deprecated aliases (for CLI choices)."""
        return (*self._entries, *self._aliases)

    def __iter__(self):
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.what!r}: {', '.join(self.names())})"

    def __contains__(self, name: object) -> bool:
        return name in self._entries or name in self._aliases

    def canonical(self, name: str, where: str = "") -> str:
        """The registered name for ``name`` (an alias warns); unknown names raise."""
        if name in self._entries:
            return name
        if name in self._aliases:
            new = self._aliases[name]
            warnings.warn(
                f"{self.what} {name!r} is deprecated, use {new!r}", DeprecationWarning, 3
            )
            return new
        at = f"{where}: " if where else ""
        raise RegistryError(
            f"{at}unknown {self.what} {name!r}; registered: {', '.join(self.names())}"
        )

    def unregister(self, name: str) -> None:
        """Remove ``name`` (unknown names are an error, listing the valid ones)."""
        del self._entries[self.canonical(name)]

    def entry(self, name: str) -> Callable[..., T]:
        """The callable registered as ``name`` (a string entry point is imported now)."""
        key = self.canonical(name)
        ep = self._entries[key]
        if isinstance(ep, str):
            module, _, attr = ep.partition(":")
            try:
                obj: Any = importlib.import_module(module)
                for part in attr.split("."):
                    obj = getattr(obj, part)
            except (ImportError, AttributeError) as e:
                raise RegistryError(f"{self.what} {key!r}: cannot load {ep!r} ({e})") from e
            self._entries[key] = ep = obj
        return ep

    def make(self, name: str, *args: Any, **kwargs: Any) -> T:
        """Call the entry point of ``name`` with ``args``, ``kwargs``."""
        return self.entry(name)(*args, **kwargs)


def load_plugins(modules: Iterable[str] = ()) -> list[str]:
    """Import plugin modules: ``modules``, ``$LOCO_COSIM_PLUGINS``, the entry-point group.

    Returns the imported module names. A plugin that cannot be imported is a
    :class:`~cosim.errors.RegistryError` naming it and where it came from.
    """
    from importlib.metadata import entry_points

    wanted = [(m, "--plugin") for m in modules]
    env = os.environ.get(PLUGIN_ENV, "")
    wanted += [(m.strip(), PLUGIN_ENV) for m in env.split(",") if m.strip()]
    done = []
    for name, where in wanted:
        try:
            importlib.import_module(name)
        except ImportError as e:
            raise RegistryError(f"{where}: cannot import plugin module {name!r} ({e})") from e
        done.append(name)
    for ep in entry_points(group=PLUGIN_GROUP):
        try:
            ep.load()
        except ImportError as e:
            raise RegistryError(f"entry point {ep.name!r} of {PLUGIN_GROUP}: {e}") from e
        done.append(ep.value)
    return done
