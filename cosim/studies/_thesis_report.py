"""The thesis study's results as one Markdown page per study (``<study>_tables.md``).

Built from the JSON summary alone (:func:`markdown_report`), so a finished run's page can be
re-written, or read, without the records: speeds beside the thesis's, the orderings, the best
parameters (Tables 3.3-3.9, 3.14-3.18), the phase tables and Table 3.26 with its averages.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["markdown_report"]

_ROBOT = {
    "minibot": "Minibot",
    "tripod": "Tripod",
    "quadropod": "Quadropod",
    "ybot": "Y-bot",
    "lizard": "Lizard",
}


def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines + [""]


def _ms(mean: float, sd: float) -> str:
    return f"{mean:.2f} ± {sd:.2f}"


def _thesis_cell(t) -> str:
    if t is None:
        return "lost"
    return t if isinstance(t, str) else _ms(t[0], t[1])


def _header(s: dict, title: str) -> list[str]:
    st = s["settings"]
    evals = sum(b["evaluations"] for b in s["best"].values())
    wall = s.get("wall_time_s")
    lines = [
        f"# {title}",
        "",
        f"Population {st['population']}, {st['generations']} generations, {st['elites']} elites, "
        f"{st['duration']:g} s evaluations during the evolution; the best of each evolution "
        f"evaluated {st['trials']} times for {st['eval_duration']:g} s from starts perturbed by "
        f"+-{st['start_spread']:g} rad; run seed {st['seed']}. Engine: {s['engine']}. "
        f"{evals} evolution evaluations"
        + (f"; this invocation's wall time {wall:.0f} s" if wall is not None else "")
        + " (a resumed run counts only its own part).",
        "",
    ]
    return lines


def _speed_section(rows: dict, best: dict, thesis_label: str) -> list[str]:
    out = []
    for key, r in rows.items():
        fails = ", ".join(r.get("failures", [])) or "none"
        out.append(
            [
                key,
                _ms(r["mean_cm_s"], r["sd_cm_s"]),
                _thesis_cell(r.get("thesis")),
                f"{best[key]['best_speed_cm_s']:.2f}",
                fails,
            ]
        )
    return _table(
        ["entry", "ours (cm/s)", thesis_label, "best during evolution (cm/s)", "failed trials"],
        out,
    )


def _ordering(o: dict | None) -> list[str]:
    if not o:
        return []
    same = "the same" if o["same"] else "different"
    return [
        f"Fastest first, ours: {' > '.join(o['ours_fastest_first'])}; the thesis's: "
        f"{' > '.join(o['thesis_fastest_first'])} ({same}).",
        "",
    ]


def _parameters(tables: dict) -> list[str]:
    out = []
    for key, t in tables.items():
        label = f" (thesis Table {t['thesis_table']}, values lost)" if t["thesis_table"] else ""
        out += [f"**{key}**{label}", ""]
        rows = [
            [p] + ["" if v is None else f"{v:.4g}" for v in vals]
            for p, vals in zip(t["parameters"], t["values"], strict=True)
        ]
        out += _table(["parameter", *t["modules"]], rows)
    return out


def _phase_tables(tables: dict) -> list[str]:
    out = []
    for key, t in tables.items():
        label = f" (thesis Table {t['thesis_table']})" if t.get("thesis_table") else ""
        freq = t.get("frequency_hz")
        out += [
            f"**{key}**{label}, trial {t.get('trial', 0)}"
            + (f", gait {freq:.3f} Hz" if freq else ""),
            "",
        ]
        if not t["pairs"]:
            out += [f"No phase table: {t['note']}.", ""]
            continue
        rows = [
            [
                p,
                f"{math.degrees(v['mean_rad']):.1f}",
                f"{math.degrees(v['sd_rad']):.1f}",
                "yes" if v["moving"] else "no (a module still)",
            ]
            for p, v in t["pairs"].items()
        ]
        out += _table(["pair", "mean (deg)", "SD (deg)", "both moving"], rows)
    return out


def _speed_page(s: dict, title: str, table: str) -> list[str]:
    """Header, the speed table of thesis Table ``table`` and the orderings (sine, invsin)."""
    key = "table_" + table.replace(".", "_")
    lines = _header(s, title)
    lines += [f"## Table {table}: speed of the best over the trials", ""]
    lines += _speed_section(s[key], s["best"], "thesis (cm/s)")
    return lines + _ordering(s.get("ordering"))


def _sine(s: dict) -> list[str]:
    lines = _speed_page(s, "Sinusoidal controller: thesis Tables 3.3-3.11, ours", "3.11")
    gaits = s.get("lizard_gaits", {})
    if gaits:
        lines += [
            "Lizard gaits (trial 0's displacement against the spine axis): "
            + ", ".join(f"{k} {v}" for k, v in gaits.items())
            + "; the thesis's `lizard` row is its forward gait, `lizard_2` its lateral one.",
            "",
        ]
    lines += ["## Phase differences of the bests (Tables 3.8, 3.10), deg", ""]
    rows = [
        [k, p, f"{math.degrees(v):.1f}"]
        for k, d in s["phase_differences_rad"].items()
        for p, v in d.items()
    ]
    lines += _table(["entry", "pair (phi_b - phi_a)", "deg"], rows)
    lines += ["## Best parameters (Tables 3.3-3.7, 3.9; rad, Hz)", ""]
    return lines + _parameters(s["parameter_tables"])


def _fourier(s: dict) -> list[str]:
    lines = _header(s, "Fourier controllers: thesis Tables 3.14-3.18, ours")
    lines += ["## Speeds of the bests (the thesis's are lost)", ""]
    rows = []
    for key, r in s["speeds"].items():
        sine = r.get("sine_thesis_same_robot")
        rows.append(
            [
                key,
                r["thesis_table"],
                "yes" if r["seeded"] else "no",
                _ms(r["mean_cm_s"], r["sd_cm_s"]),
                f"{s['best'][key]['best_speed_cm_s']:.2f}",
                "" if sine is None else f"{sine[0]:.2f}",
                ", ".join(r.get("failures", [])) or "none",
            ]
        )
    lines += _table(
        [
            "entry",
            "thesis table",
            "seeded",
            "ours (cm/s)",
            "best during evolution (cm/s)",
            "thesis sine, same robot (cm/s)",
            "failed trials",
        ],
        rows,
    )
    lines += ["## Best parameters (rad, Hz)", ""]
    return lines + _parameters(s["parameter_tables"])


def _neural(s: dict) -> list[str]:
    lines = _header(s, "Neural oscillator: thesis Tables 3.23-3.26, ours")
    t, th = s["table_3_26"], s["thesis_3_26"]
    configs = list(t["cells"])
    lines += [
        "## Table 3.26: cross-evaluation (rows: robot, columns: controller evolved on), cm/s",
        "",
        "Each cell: ours / the thesis's. N/A: tipped over in at least "
        f"{s['rules']['na_min_trials']} trials; U/P: unstable phase in at least "
        f"{s['rules']['unstable_min_trials']} (phase SD above "
        f"{math.degrees(s['rules']['phase_sd_max_rad']):.1f} deg); an N/A or U/P cell counts 0 "
        "in the averages."
        + (
            ""
            if len(configs) == len(th["robot_average_cm_s"])
            else " The thesis's averages are over its five configurations, ours over these."
        ),
        "",
    ]
    rows = []
    for r in configs:
        row = [_ROBOT.get(r, r)]
        for c in configs:
            v = t["cells"][r][c]
            ours = _ms(v["mean_cm_s"], v["sd_cm_s"]) if v["status"] == "ok" else v["status"]
            row.append(f"{ours} / {_thesis_cell(th['cells'][r][c])}")
        row.append(f"{t['robot_average_cm_s'][r]:.2f} / {th['robot_average_cm_s'][r]:.2f}")
        rows.append(row)
    rows.append(
        ["average"]
        + [
            f"{t['controller_average_cm_s'][c]:.2f} / {th['controller_average_cm_s'][c]:.2f}"
            for c in configs
        ]
        + [""]
    )
    lines += _table(["robot", *(_ROBOT.get(c, c) for c in configs), "average"], rows)
    so, st = t["stable_off_diagonal"], th["stable_off_diagonal"]
    won = t["rows_won_by_own_controller"]
    lines += [
        f"Stable cross-evaluations (off the diagonal): ours {so[0]} of {so[1]}, the thesis's "
        f"{st[0]} of {st[1]}. Robots fastest with their own controller: {won[0]} of {won[1]}.",
        "",
        "Trials that tipped / had an unstable phase, per cell (ours):",
        "",
    ]
    rows = [
        [_ROBOT.get(r, r)]
        + [f"{t['cells'][r][c]['tipped']} / {t['cells'][r][c]['unstable']}" for c in configs]
        for r in configs
    ]
    lines += _table(["robot", *(_ROBOT.get(c, c) for c in configs)], rows)
    lines += ["## Phase differences, own controller (Tables 3.23-3.25; thesis values lost)", ""]
    return lines + _phase_tables(s["phase_tables"])


def _invsin(s: dict) -> list[str]:
    lines = _speed_page(s, "Inverse sinusoid: thesis Tables 3.27-3.28, ours", "3.28")
    text = s.get("thesis_text_phases_deg", {})
    if text:
        lines += [
            "The thesis's text: "
            + "; ".join(f"{k} {v:.2f} deg" for k, v in text.items())
            + " (its Table 3.27 is lost).",
            "",
        ]
    lines += ["## Phase differences of the bests (Table 3.27: the Quadropod)", ""]
    lines += _phase_tables(s["phase_tables"])
    lines += ["## Best parameters (rad, Hz)", ""]
    return lines + _parameters(s["parameter_tables"])


_PAGES = {"sine": _sine, "fourier": _fourier, "neural": _neural, "invsin": _invsin}


def markdown_report(summary: dict) -> str:
    """The Markdown page of a study from its JSON summary (``<study>_tables.json``)."""
    return "\n".join(_PAGES[summary["study"]](summary)).rstrip() + "\n"
