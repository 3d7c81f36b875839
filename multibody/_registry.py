"""A name -> factory registry (Gymnasium's ``register(id, entry_point)`` / ``make(id)``)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

T = TypeVar("T")


class Registry(Generic[T]):
    """Factories registered by name; :meth:`make` calls one.

    Parameters
    ----------
    kind : str
        What the entries are, for messages (``"contact model"``).
    error : type of Exception
        Raised for an unknown or a duplicate name (one-argument constructor).
    """

    def __init__(self, kind: str, error: type[Exception] = KeyError) -> None:
        self.kind = kind
        self.error = error
        self._entries: dict[str, Callable[..., T]] = {}

    def register(self, name: str, entry: Callable[..., T], *, replace: bool = False) -> None:
        """Register ``entry`` (a callable returning the object) under ``name``.

        A name registered twice raises unless ``replace`` is true.
        """
        if not isinstance(name, str) or not name:
            raise self.error(f"{self.kind} names must be non-empty strings, got {name!r}")
        if name in self._entries and not replace:
            raise self.error(f"{self.kind} {name!r} is already registered")
        self._entries[name] = entry

    def unregister(self, name: str) -> None:
        """Remove ``name`` (unknown names are an error, listing the valid ones)."""
        self.entry(name)
        del self._entries[name]

    def make(self, name: str, **kwargs: object) -> T:
        """Call the entry registered as ``name`` with ``kwargs``."""
        return self.entry(name)(**kwargs)

    def entry(self, name: str) -> Callable[..., T]:
        """The factory registered as ``name``; an unknown name's error lists the valid ones."""
        try:
            return self._entries[name]
        except (KeyError, TypeError):
            raise self.error(
                f"unknown {self.kind} {name!r}; registered: {', '.join(self.names())}"
            ) from None

    def names(self) -> tuple[str, ...]:
        """Registered names, sorted."""
        return tuple(sorted(self._entries))

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {list(self.names())})"
