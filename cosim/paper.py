"""Deprecated path: :mod:`cosim.studies.paper` (this alias is removed in the next release)."""

from ._moved import alias

alias(__spec__.name, __name__)
