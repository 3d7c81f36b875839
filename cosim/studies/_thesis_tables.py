"""Table builders of the thesis study and the thesis's reference values (chapter 3).

Pure functions from evaluation records to table rows, used by :mod:`cosim.studies.thesis`
(import them from there): speeds, the N/A and unstable-phase rules of Table 3.26, the
cross-evaluation's averages, parameter and phase tables; ``THESIS`` holds the values the
extracted text keeps.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

__all__ = [
    "THESIS",
    "CellVerdict",
    "cell_verdict",
    "cross_table",
    "lizard_axis_deg",
    "lizard_gait",
    "ordering",
    "parameter_table",
    "phase_pairs",
    "sine_phase_differences",
    "speed_summary",
]

#: The thesis's values as extracted from its text (``None``: lost in the extraction).
#: Speeds in cm/s as (mean, SD); phase differences in degrees.
THESIS: dict[str, Any] = {
    "3.11": {
        "minibot": (3.41, 0.11),
        "tripod": (3.10, 0.41),
        "quadropod": (4.22, 0.08),
        "ybot": (6.23, 0.28),
        "lizard": (4.57, 0.08),  # forward gait
        "lizard_2": (5.28, 0.06),  # lateral gait
    },
    "3.28": {
        "minibot": (2.72, 0.13),
        "tripod": (1.26, 0.23),
        "quadropod": (2.63, 0.27),
        "ybot": (3.75, 0.12),
        "lizard": (2.32, 0.08),
    },
    # Table 3.26: rows = robot, columns = controller (evolved on), (mean, SD) or "N/A"/"U/P"
    "3.26": {
        "minibot": {
            "minibot": (3.12, 0.04),
            "tripod": (2.60, 0.18),
            "quadropod": (2.84, 0.04),
            "ybot": "N/A",
            "lizard": (2.73, 0.06),
        },
        "tripod": {
            "minibot": "U/P",
            "tripod": (1.48, 0.17),
            "quadropod": (1.31, 0.28),
            "ybot": (1.15, 0.56),
            "lizard": (1.26, 0.31),
        },
        "quadropod": {
            "minibot": (2.10, 0.77),
            "tripod": (1.45, 0.22),
            "quadropod": (3.66, 0.42),
            "ybot": (1.61, 0.48),
            "lizard": (2.68, 0.46),
        },
        "ybot": {
            "minibot": (3.0, 0.57),
            "tripod": (1.76, 0.42),
            "quadropod": (3.44, 0.47),
            "ybot": (5.31, 0.89),
            "lizard": (5.08, 0.37),
        },
        "lizard": {
            "minibot": "U/P",
            "tripod": (4.52, 0.57),
            "quadropod": "U/P",
            "ybot": "U/P",
            "lizard": (5.92, 0.32),
        },
    },
    "3.26_robot_average": {
        "minibot": 2.26,
        "tripod": 1.04,
        "quadropod": 2.30,
        "ybot": 3.72,
        "lizard": 2.1,
    },
    "3.26_controller_average": {
        "minibot": 1.64,
        "tripod": 2.36,
        "quadropod": 2.25,
        "ybot": 1.61,
        "lizard": 3.53,
    },
    "3.26_stable_off_diagonal": (15, 20),
    # inverse sinusoid, from the text of 3.3.3.i (the tables themselves are lost)
    "invsin_minibot_phase_deg": 117.17,
    "invsin_tripod_m2_phase_deg": 148.67,
    "lost": (
        "3.3",
        "3.5",
        "3.6",
        "3.7",
        "3.8",
        "3.9",
        "3.10",
        "3.14",
        "3.15",
        "3.16",
        "3.17",
        "3.18",
        "3.23",
        "3.24",
        "3.25",
        "3.27",
        "the Fourier speeds",
        "the neural speeds of 3.3.2.i (Table 3.26's diagonal stands for them)",
        "the seed threshold",
        "the generation count",
        "the unstable-phase SD threshold",
    ),
}


def _sd(values: Sequence[float]) -> float:
    v = np.asarray(values, dtype=float)
    return float(v.std(ddof=1)) if v.size > 1 else 0.0


def speed_summary(records: Sequence, duration: float) -> dict:
    """Mean and SD (ddof 1) of the speed over trials, cm/s (a failed trial scores 0).

    Also ``speeds_cm_s`` per trial, ``failures`` (kinds), ``direction_deg`` of trial 0's
    displacement (world frame, 0 = +x).
    """
    speeds = [100.0 * r.fitness / duration for r in records]
    d = records[0].metrics.get("displacement_m") if records else None
    direction = None if not d else math.degrees(math.atan2(d[1], d[0]))
    return {
        "mean_cm_s": float(np.mean(speeds)) if speeds else 0.0,
        "sd_cm_s": _sd(speeds),
        "speeds_cm_s": speeds,
        "failures": [r.failure_kind for r in records if not r.ok],
        "direction_deg": direction,
    }


def phase_pairs(metrics: dict, min_amplitude: float = 0.0) -> dict | None:
    """Per module pair ``"a-b"``: (mean, SD) of the phase difference, rad, from a record.

    Reads the task's ``phase`` metric (``GaitSpec.phase_metrics``); pairs with a module
    oscillating less than ``min_amplitude`` (rad) are left out. ``None`` when the trial has
    no phase measurement (no steady oscillation of two periods after the settling time);
    ``{}`` when the record has no ``phase`` metric at all.
    """
    if "phase" not in metrics:
        return {}
    phase = metrics["phase"]
    if phase is None:
        return None
    amp = phase.get("amplitude_rad", {})
    out = {}
    for k, v in phase["pairs"].items():
        a, b = k.split("-", 1)
        if min(amp.get(a, math.inf), amp.get(b, math.inf)) < min_amplitude:
            continue
        out[k] = (float(v["mean_rad"]), float(v["sd_rad"]))
    return out


def _tipped(record) -> bool:
    m = record.metrics
    return (
        record.failure_kind == "fell" or bool(m.get("tipped")) or m.get("tipped_at_s") is not None
    )


@dataclass(frozen=True)
class CellVerdict:
    """A cross-evaluation cell: ``status`` is ``"ok"``, ``"N/A"`` or ``"U/P"``.

    Attributes
    ----------
    status : str
        ``"N/A"`` when at least ``min_count`` trials tipped over (or failed otherwise),
        else ``"U/P"`` when at least ``min_count`` trials had a module pair (both modules
        oscillating at least ``min_amplitude``) whose phase difference's SD is above
        ``phase_sd_max``, or no measurable steady oscillation, else ``"ok"``.
    mean_cm_s, sd_cm_s : float
        Speed over the trials (reported for every status).
    tipped, unstable : int
        Trials that tipped over / had an unstable phase.
    """

    status: str
    mean_cm_s: float
    sd_cm_s: float
    tipped: int
    unstable: int

    @property
    def stable(self) -> bool:
        """The thesis's "stable gait": neither N/A nor U/P."""
        return self.status == "ok"


def cell_verdict(records: Sequence, duration: float, settings) -> CellVerdict:
    """The thesis's rules (after Table 3.26) on the trials of one cell.

    ``settings`` is a :class:`~cosim.studies.thesis.StudySettings` (``min_count``,
    ``min_amplitude``, ``phase_sd_max``).
    """
    s = speed_summary(records, duration)
    tipped = sum(1 for r in records if _tipped(r) or (not r.ok and r.failure_kind != "fell"))
    unstable = 0
    for r in records:
        pairs = phase_pairs(r.metrics, settings.min_amplitude)
        if pairs is None or (pairs and max(sd for _, sd in pairs.values()) > settings.phase_sd_max):
            unstable += 1
    if tipped >= settings.min_count:
        status = "N/A"
    elif unstable >= settings.min_count:
        status = "U/P"
    else:
        status = "ok"
    return CellVerdict(status, s["mean_cm_s"], s["sd_cm_s"], tipped, unstable)


def cross_table(verdicts: dict[tuple[str, str], CellVerdict], configs: Sequence[str]) -> dict:
    """Table 3.26 from ``verdicts[(robot, controller)]``: cells, averages, stable count.

    Averages are over all cells of a row / column with an N/A or U/P cell counted as 0, as
    the thesis's (its Minibot row: (3.12 + 2.60 + 2.84 + 0 + 2.73) / 5 = 2.26).
    ``stable_off_diagonal`` counts the cross-evaluations (robot != controller) that are
    neither; ``rows_won_by_own_controller`` the robots fastest with their own controller.
    """
    rows = {}
    for robot in configs:
        rows[robot] = {c: asdict(verdicts[(robot, c)]) for c in configs}

    def value(v: CellVerdict) -> float:
        return v.mean_cm_s if v.stable else 0.0

    robot_avg = {r: float(np.mean([value(verdicts[(r, c)]) for c in configs])) for r in configs}
    ctrl_avg = {c: float(np.mean([value(verdicts[(r, c)]) for r in configs])) for c in configs}
    off = [(r, c) for r in configs for c in configs if r != c]
    stable = sum(1 for k in off if verdicts[k].stable)
    diagonal_best = sum(
        1
        for r in configs
        if all(value(verdicts[(r, r)]) >= value(verdicts[(r, c)]) for c in configs)
    )
    return {
        "cells": rows,
        "robot_average_cm_s": robot_avg,
        "controller_average_cm_s": ctrl_avg,
        "stable_off_diagonal": [stable, len(off)],
        "rows_won_by_own_controller": [diagonal_best, len(configs)],
    }


_NAME = re.compile(r"^(?P<p>[^\[\]]+)\[(?P<m>[^\[\]]+)\]$")


def parameter_table(names: Sequence[str], values: Sequence[float]) -> dict:
    """Best parameters as a table: rows = parameter, columns = module.

    Names ``"A[head]"`` go to row ``A``, column ``head``; names without a module (``f``,
    ``w``, a homogeneous controller's) to column ``"all"``.

    Returns
    -------
    dict
        ``parameters`` (row labels), ``modules`` (columns), ``values`` (rows of float or
        None).
    """
    cells: dict[tuple[str, str], float] = {}
    params: list[str] = []
    modules: list[str] = []
    for n, v in zip(names, values, strict=True):
        m = _NAME.match(n)
        p, mod = (m["p"], m["m"]) if m else (n, "all")
        if p not in params:
            params.append(p)
        if mod not in modules:
            modules.append(mod)
        cells[(p, mod)] = float(v)
    if "all" in modules:  # common parameters last, as the thesis's tables
        modules = [m for m in modules if m != "all"] + ["all"]
    return {
        "parameters": params,
        "modules": modules,
        "values": [[cells.get((p, m)) for m in modules] for p in params],
    }


def sine_phase_differences(names: Sequence[str], values: Sequence[float]) -> dict:
    """Phase difference ``phi[b] - phi[a]`` per module pair of a sine vector, rad in (-pi, pi].

    Tables 3.8 and 3.10 (Lizard) and the text's phase relations of the other configurations.
    """
    phi = {}
    for n, v in zip(names, values, strict=True):
        m = _NAME.match(n)
        if m and m["p"] == "phi":
            phi[m["m"]] = float(v)
    mods = list(phi)
    out = {}
    for i, a in enumerate(mods):
        for b in mods[i + 1 :]:
            d = (phi[b] - phi[a] + math.pi) % (2 * math.pi) - math.pi
            out[f"{a}-{b}"] = math.pi if d == -math.pi else d
    return out


def lizard_axis_deg() -> float:
    """Direction of the Lizard's spine (rear hub -> front hub) at its start pose, degrees."""
    from multibody import build_robot, load_morphology

    sim = build_robot(load_morphology("lizard"))
    sim.reset()
    pos = {}
    for i, name in enumerate(sim.body_names):
        for hub in ("hub_front", "hub_rear"):
            if hub in name.split("+") or f"{hub}.a" in name.split("+"):
                pos[hub] = sim.body_pose(i)[1]
    d = pos["hub_front"] - pos["hub_rear"]
    return math.degrees(math.atan2(d[1], d[0]))


def lizard_gait(direction_deg: float | None, axis_deg: float | None = None) -> str | None:
    """``"forward"`` / ``"backward"`` (within 45 deg of the spine axis) or ``"lateral"``.

    ``direction_deg`` is a displacement's direction (world frame); ``axis_deg`` the spine's
    (rear -> front hub, default: the built Lizard's at its start pose). The thesis's two
    Lizard sine gaits (Table 3.11) are a forward and a lateral one.
    """
    if direction_deg is None:
        return None
    axis = lizard_axis_deg() if axis_deg is None else axis_deg
    rel = (direction_deg - axis + 180.0) % 360.0 - 180.0
    if abs(rel) <= 45.0:
        return "forward"
    if abs(rel) >= 135.0:
        return "backward"
    return "lateral"


def ordering(ours: dict[str, float], thesis: dict[str, float]) -> dict:
    """Entries fastest first, ours and the thesis's (keys both have), and whether they agree."""
    keys = [k for k in thesis if k in ours and thesis[k] is not None]
    o = sorted(keys, key=lambda k: -ours[k])
    t = sorted(keys, key=lambda k: -thesis[k])
    return {"ours_fastest_first": o, "thesis_fastest_first": t, "same": o == t}
