"""Adapters turning controllers, plants, FMUs and Python callables into components."""

from .python import FunctionComponent, Mux, ServoLagPlant

__all__ = ["FunctionComponent", "Mux", "ServoLagPlant"]
