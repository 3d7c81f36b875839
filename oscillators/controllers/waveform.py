"""Feature-based linear periodic function (thesis ch. 4; the formulas are a reconstruction (R)).

Per joint, with cycle phase ``u = frac((t - C) / D)`` in ``[0, 1)``::

    w(t) = B + lobe_up(2 u) - lobe_down(2 u - 1)

    lobe(s) = A * min(tri(v), q) / q,     v = clip((s - gamma (1 - alpha)) / alpha, 0, 1)
    tri(v)  = min(v / p, (1 - v) / (1 - p)),   p = (1 + E) / 2

The upper lobe occupies the first half-cycle, the lower lobe the second. In each lobe the
pulse covers the fraction ``alpha`` (width) of the half-cycle, starts at ``gamma (1 -
alpha)`` (skew; 0.5 centred), peaks at the fraction ``p`` of the pulse (symmetry ``E``: 0
symmetric, -> +1 peak late, -> -1 peak early) and is clipped at ``q`` and rescaled by
``1/q`` (squareness: 1 triangle, -> 0 square). The pulse is 0 outside its window, so the
waveform is C0-continuous for ``q > 0`` and ``|E| < 1``, lies in ``[B - |A_down|,
B + |A_up|]`` and has period ``D``. Amplitudes are signed (a negative ``A_up`` turns the
upper lobe downwards), which lets the walking symmetry mirror a joint by a sign.

Features and their neutral values (a switched-off feature is held there, reducing the
parameter count): ``symmetry`` (E = 0), ``width`` (alpha = 1), ``skew`` (gamma = 0.5),
``squareness`` (q = 1), ``dual`` halves (off: the lower lobe is the time-mirror of the upper
one, ``A_down = A_up, E_down = -E_up, alpha/q equal, gamma_down = 1 - gamma_up``; then
``E`` alone turns a symmetric triangle (0) into a sawtooth (-> +1) or a reverse sawtooth
(-> -1) over the whole cycle). With every feature on: 13 parameters per joint
(``A_up, A_down, E_up, E_down, alpha_up, alpha_down, gamma_up, gamma_down, q_up, q_down,
B, C, D``).

The same formula serves numpy (:func:`feature_waveform`) and CasADi
(:func:`feature_waveform_sx`) through a tiny operations shim, so the two cannot drift apart.
It is evaluated from 15 derived values per joint (:func:`derive`: the reciprocals of
``alpha``, ``p``, ``1 - p``, ``D`` and ``A / q``), so the compiled controllers, which derive
them once per parameter set, run a step without a single division.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .spec import ParameterLayout, ParameterSpec

__all__ = [
    "FULL_NAMES",
    "Features",
    "feature_layout",
    "feature_map",
    "feature_waveform",
    "feature_waveform_sx",
]

FULL_NAMES = (
    "A_up", "A_down", "E_up", "E_down", "alpha_up", "alpha_down",
    "gamma_up", "gamma_down", "q_up", "q_down", "B", "C", "D",
)  # fmt: skip
_IDX = {n: k for k, n in enumerate(FULL_NAMES)}

E_MAX = 0.98  # |E| < 1 keeps the waveform continuous
ALPHA_MIN = 0.05
Q_MIN = 0.02


@dataclass(frozen=True)
class Features:
    """Which waveform features are free parameters (``False``: held at the neutral value).

    Parameters
    ----------
    symmetry
        Peak position ``E`` per lobe (neutral 0).
    dual
        Independent upper and lower halves (neutral: time-mirrored copy of the upper).
    width
        Pulse width ``alpha`` (neutral 1).
    skew
        Pulse position ``gamma`` (neutral 0.5).
    squareness
        Clipping ``q`` (neutral 1).
    """

    symmetry: bool = True
    dual: bool = True
    width: bool = True
    skew: bool = True
    squareness: bool = True

    @classmethod
    def none(cls) -> Features:
        """All features off: a symmetric triangle wave (amplitude, offset, phase, period)."""
        return cls(False, False, False, False, False)


def _lobe_specs(features: Features) -> list[tuple[str, ParameterSpec]]:
    half = math.pi / 2
    out = [("A", ParameterSpec("A_up", "rad", -half, half, 0.3, "upper lobe amplitude"))]
    if features.symmetry:
        out.append(("E", ParameterSpec("E_up", "1", -E_MAX, E_MAX, 0.0, "peak position")))
    if features.width:
        out.append(("alpha", ParameterSpec("alpha_up", "1", ALPHA_MIN, 1.0, 1.0, "width")))
    if features.skew:
        out.append(("gamma", ParameterSpec("gamma_up", "1", 0.0, 1.0, 0.5, "skew")))
    if features.squareness:
        out.append(("q", ParameterSpec("q_up", "1", Q_MIN, 1.0, 1.0, "squareness")))
    return out


def feature_layout(
    features: Features | None = None, period: tuple[float, float, float] = (0.05, 10.0, 1.0)
) -> ParameterLayout:
    """Parameters of one joint's waveform with the given features switched on.

    Parameters
    ----------
    features
        Free features.
    period
        ``(lower, upper, default)`` of ``D`` (s, or a ratio in the walking layout).
    """
    features = features or Features()
    lobes = _lobe_specs(features)
    specs = [s for _, s in lobes]
    if features.dual:
        specs += [s.renamed(s.name.replace("_up", "_down")) for _, s in lobes]
    specs += [
        ParameterSpec("B", "rad", -math.pi / 2, math.pi / 2, 0.0, "offset"),
        ParameterSpec("C", "s", -10.0, 10.0, 0.0, "phase (time shift)"),
        ParameterSpec("D", "s", period[0], period[1], period[2], "period"),
    ]
    return ParameterLayout(specs, owner=f"feature waveform {features}")


def feature_map(features: Features | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Affine map ``full = M @ p + c`` from a feature-reduced vector to the 13 full values.

    Switched-off features take their neutral value through ``c``; without ``dual`` the
    lower lobe is the time-mirror of the upper one (``E_down = -E_up``,
    ``gamma_down = 1 - gamma_up``, equal ``A``, ``alpha``, ``q``).
    """
    features = features or Features()
    layout = feature_layout(features)
    m = np.zeros((len(FULL_NAMES), len(layout)))
    c = np.array([0, 0, 0, 0, 1, 1, 0.5, 0.5, 1, 1, 0, 0, 0], dtype=float)
    for k, name in enumerate(layout.names):
        m[_IDX[name], k] = 1.0
        c[_IDX[name]] = 0.0
    if not features.dual:
        for kind, gain, const in (("A", 1, 0), ("E", -1, 0), ("alpha", 1, 0), ("q", 1, 0),
                                  ("gamma", -1, 1)):  # fmt: skip
            if f"{kind}_up" in layout.names:
                m[_IDX[f"{kind}_down"], layout.index(f"{kind}_up")] = gain
                c[_IDX[f"{kind}_down"]] = const
    return m, c


class _NumpyOps:
    minimum, maximum, floor = staticmethod(np.minimum), staticmethod(np.maximum), np.floor


class _CasadiOps:
    minimum, maximum, floor = staticmethod(ca.fmin), staticmethod(ca.fmax), staticmethod(ca.floor)


#: Values per joint of the derived form used by the evaluation (see :func:`derive`).
N_DERIVED = 15


def derive(full):
    """The 13 full values -> the 15 derived ones the evaluation uses (all divisions here).

    Per lobe ``[gamma (1 - alpha), 1 / alpha, 1 / p, 1 / (1 - p), q, A / q]`` with
    ``p = (1 + E) / 2`` (upper, then lower), then ``[B, C, 1 / D]``. Computed once per
    parameter set (in the controller's ``prepare``), so a step has no division.
    """
    a_u, a_d, e_u, e_d, al_u, al_d, g_u, g_d, q_u, q_d, b, c, d = full

    def lobe(amp, e, alpha, gamma, q):
        return [gamma * (1 - alpha), 1 / alpha, 2 / (1 + e), 2 / (1 - e), q, amp / q]

    return [*lobe(a_u, e_u, al_u, g_u, q_u), *lobe(a_d, e_d, al_d, g_d, q_d), b, c, 1 / d]


def _lobe(s, s0, inv_alpha, inv_p, inv_1mp, q, amp_q, ops):
    # v = clip((s - gamma (1 - alpha)) / alpha, 0, 1)
    v = ops.minimum(ops.maximum((s - s0) * inv_alpha, 0.0), 1.0)
    # tri = min(v / p, (1 - v) / (1 - p));  lobe = A min(tri, q) / q
    tri = ops.minimum(v * inv_p, (1 - v) * inv_1mp)
    return amp_q * ops.minimum(tri, q)


def _evaluate_derived(t, g, ops):
    """The waveform at ``t`` from the derived values ``g`` (:func:`derive`)."""
    b, c, inv_d = g[12:15]
    x = (t - c) * inv_d
    u = x - ops.floor(x)
    return b + _lobe(2 * u, *g[0:6], ops) - _lobe(2 * u - 1, *g[6:12], ops)


def feature_waveform(t: np.ndarray | float, full: np.ndarray) -> np.ndarray:
    """Evaluate the waveform (rad) at times ``t`` (s) from the 13 full parameters.

    Parameters
    ----------
    t
        Times (s), any shape.
    full
        ``A_up, A_down, E_up, E_down, alpha_up, alpha_down, gamma_up, gamma_down, q_up,
        q_down, B, C, D`` (see :data:`FULL_NAMES`); each may also be an array broadcasting
        against ``t`` (e.g. one column per joint).
    """
    g = derive([np.asarray(v, dtype=float) for v in full])
    return _evaluate_derived(np.asarray(t, dtype=float), g, _NumpyOps)


def feature_waveform_sx(t: ca.SX, full: ca.SX) -> ca.SX:
    """Symbolic :func:`feature_waveform`; ``full`` is an SX vector of 13 entries."""
    return derived_waveform_sx(t, derive([full[k] for k in range(len(FULL_NAMES))]))


def derived_waveform_sx(t: ca.SX, derived) -> ca.SX:
    """Symbolic waveform from the 15 derived values of :func:`derive` (no division)."""
    return _evaluate_derived(t, derived, _CasadiOps)
