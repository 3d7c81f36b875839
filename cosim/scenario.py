"""Scenario files: a whole experiment as one TOML or YAML file.

Layout (every table optional except ``[experiment]``; durations as ``"50ms"``, ``"2min"``)::

    [experiment]
    morphology = "ybot"        # built-in name, or a morphology file relative to this file
    duration = "30s"
    controller = "cpg"         # a name of cosim.controllers.CONTROLLERS (cpg, sinusoidal, ...)
    cof = 0.8
    contact = "default"
    seed = 1

    [timing]                   # tick, control_step, plant_step
    [link]                     # period, delay, jitter, loss, policy, outages = [["5s", "6s"]]
    [link.burst]               # p_good_bad, p_bad_good, loss_good, loss_bad
    [gait]                     # frequency, amplitude, offset, phase, weight, a_r, a_x
    [outputs]                  # folder (relative to the working directory), plot, video
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path

from loco_io import read_text

from .durations import parse_duration
from .errors import CosimError, ScenarioError
from .experiment import Outputs, RunConfig, Timing
from .gait import Gait
from .links import GilbertElliott, LinkSettings

__all__ = ["is_scenario_file", "load_scenario", "scenario_from_mapping"]

_TABLES = {
    "experiment": {
        "morphology",
        "duration",
        "controller",
        "cof",
        "contact",
        "seed",
        "initial_phases",
    },
    "timing": {"tick", "control_step", "plant_step"},
    "link": {"period", "delay", "jitter", "loss", "policy", "outages", "burst", "seed"},
    "gait": {"frequency", "amplitude", "offset", "phase", "weight", "a_r", "a_x"},
    "outputs": {"folder", "plot", "video"},
}


def _read(path: Path) -> dict:
    text = read_text(path, "scenario", ScenarioError)
    try:
        if path.suffix in (".yaml", ".yml"):
            import yaml

            data = yaml.safe_load(text)
        else:
            data = tomllib.loads(text)
    except Exception as e:  # noqa: BLE001 - parser errors differ between TOML and YAML
        raise ScenarioError(f"scenario {str(path)!r}: cannot parse it ({e})") from e
    if not isinstance(data, dict):
        raise ScenarioError(f"scenario {str(path)!r}: the top level must be a table/mapping")
    return data


def is_scenario_file(path: str | Path) -> bool:
    """True for an existing TOML/YAML file with an ``experiment`` table."""
    p = Path(path)
    if p.suffix not in (".toml", ".yaml", ".yml") or not p.is_file():
        return False
    try:
        return "experiment" in _read(p)
    except ScenarioError:
        return False


def load_scenario(path: str | Path) -> RunConfig:
    """Read a scenario file into a :class:`RunConfig`."""
    p = Path(path)
    return scenario_from_mapping(_read(p), base=p.parent, where=str(p))


def scenario_from_mapping(
    data: Mapping, base: Path = Path("."), where: str = "scenario"
) -> RunConfig:
    """Build a :class:`RunConfig` from the mapping of a scenario file (see module doc)."""
    problems = []
    for key, value in data.items():
        if key not in _TABLES:
            problems.append(f"unknown table [{key}] (known: {sorted(_TABLES)})")
        elif not isinstance(value, Mapping):
            problems.append(f"[{key}] must be a table")
        else:
            bad = set(value) - _TABLES[key]
            if bad:
                problems.append(
                    f"[{key}]: unknown keys {sorted(bad)} (known: {sorted(_TABLES[key])})"
                )
    if "experiment" not in data:
        problems.append("missing the [experiment] table")
    if problems:
        raise ScenarioError(f"{where}: " + "; ".join(problems))
    exp = dict(data["experiment"])
    try:
        morph = str(exp.get("morphology", "ybot"))
        if morph.endswith((".toml", ".yaml", ".yml")) and not Path(morph).is_absolute():
            morph = str((base / morph).resolve())
        timing = {k: parse_duration(v, f"[timing] {k}") for k, v in data.get("timing", {}).items()}
        link = dict(data.get("link", {}))
        for k in ("period", "delay", "jitter"):  # seconds from here on
            if k in link:
                link[k] = parse_duration(link[k], f"[link] {k}")
        if "burst" in link:
            link["burst"] = GilbertElliott(**link["burst"])
        if "outages" in link:
            link["outages"] = tuple(
                tuple(parse_duration(v, "[link] outages") for v in o) for o in link["outages"]
            )
        gait = Gait.from_mapping(data["gait"], f"{where} [gait]") if "gait" in data else None
        return RunConfig(
            morphology=morph,
            duration=parse_duration(exp.get("duration", "20s"), "[experiment] duration"),
            link=LinkSettings(**link),
            controller=str(exp.get("controller", "cpg")),
            gait=gait,
            cof=float(exp.get("cof", 0.8)),
            contact=str(exp.get("contact", "default")),
            seed=int(exp.get("seed", 0)),
            initial_phases=str(exp.get("initial_phases", "random")),
            timing=Timing(**timing),
            outputs=Outputs(**data.get("outputs", {})),
        )
    except CosimError as e:
        raise ScenarioError(f"{where}: {e}") from e
    except (TypeError, ValueError) as e:
        raise ScenarioError(f"{where}: {e}") from e
