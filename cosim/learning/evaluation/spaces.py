"""Search spaces: the few numbers an optimiser searches, mapped onto a controller's full vector.

A :class:`SearchSpace` is a box of ``size`` search coordinates ``z`` (names, bounds) and an
invertible affine map onto the controller's full parameter vector (its
:class:`~oscillators.controllers.ParameterLayout` order)::

    full = base + C z        then, for the loop-closing biases, wrapped to (-pi, pi]

Every search coordinate is copied unchanged into at least one full parameter (its *pick*),
so :meth:`SearchSpace.reduce` (``full -> z``) is the exact left inverse of
:meth:`SearchSpace.expand`. A space is plain data (tuples): it pickles, compares and hashes,
and a worker expands candidates itself.

:data:`SPACES` is the registry of builders ``builder(controller) -> SearchSpace`` taking the
built :class:`oscillators.controllers.Controller`:

``"full"``
    Every parameter of the layout within its bounds (identity; the default).
``"paper_snake"``
    Paper 5.3 on a chain CPG: shared ``R`` in [0, 0.6] rad and shared lag ``varphi`` in
    [0, pi] rad (every chain coupling ``m_k -> m_k+1``), ``omega = 0.6 pi`` rad/s, ``X = 0``.
``"paper_tripod"``
    Paper 5.4, Table 2 on a CPG whose graph is a loop of 3 inner modules, each with one outer
    module: ``R_i`` [0, pi/4], ``R_o`` [0, pi/2], ``X_o`` [0, pi/2], ``varphi_io``
    (= varphi_12 = varphi_34 = varphi_56) [0, 2 pi], ``varphi_13``, ``varphi_35`` [0, 2 pi];
    the loop's last bias ``varphi_51`` filled so that the loop sums to a multiple of 2 pi.
``"paper_quadruped"``
    Paper 5.5 on a loop of 4 inner modules with one outer module each: ``R_i``, ``R_o``,
    ``X_o``, ``varphi_io``, ``varphi_35`` (ranges as the tripod's), ``varphi_13 = varphi_57 = 0``
    and ``varphi_71`` filled.

Fixed values of the paper spaces: coupling weights 5 /s and ``a_r = a_x = 20`` /s (paper 5,
SPEC 2.1), ``omega = 0.6 pi`` rad/s (snake: the paper's; tripod and quadruped (R): the paper
does not state it; its quadruped gaits ran at nu = omega / 2 pi = 0.3, Fig. 21, which is the
snake's 0.6 pi), inner offsets ``X_i = 0`` (R: only ``X_o`` is open in Table 2). Inner and
outer modules and the loop's order come from the CPG's coupling graph (the morphology's
connection graph, :meth:`multibody.Morphology.connection_graph`): inner modules form the one
loop, the loop is walked from its first module (node order) towards its lower-indexed
neighbour, which on ``yamor_tripod`` / ``yamor_quadruped`` gives the paper's 1 -> 3 -> 5 (-> 7).

:func:`cpg_network_parameters` turns a :class:`~oscillators.controllers.CpgController` full
vector into the :class:`oscillators.CpgNetwork` parameter vector that
:meth:`cosim.adapters.cpg.DistributedCpg.set_parameters` takes.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ...registry import Registry
from .records import EvaluationError

__all__ = [
    "PAPER_FIXED",
    "SPACES",
    "SearchSpace",
    "SearchSpaceError",
    "cpg_network_parameters",
    "full_space",
    "make_space",
    "paper_quadruped",
    "paper_snake",
    "paper_tripod",
    "space_names",
]

TWO_PI = 2.0 * math.pi
_TOL = 1e-9

#: Fixed values of the paper spaces: omega (rad/s), inner offset X_i (rad), coupling
#: weight (1/s), a_r and a_x (1/s).
PAPER_FIXED: Mapping[str, float] = {
    "omega": 0.6 * math.pi,
    "X_i": 0.0,
    "w": 5.0,
    "a_r": 20.0,
    "a_x": 20.0,
}


class SearchSpaceError(EvaluationError):
    """A search space does not fit a controller, or a vector does not fit a space."""


@dataclass(frozen=True)
class SearchSpace:
    """Search coordinates ``z`` and their affine, invertible map onto a full vector.

    Parameters
    ----------
    name : str
        Registry name (``"paper_tripod"``) or a description.
    names : tuple of str
        Names of the search coordinates.
    lower, upper : tuple of float
        Bounds of the search coordinates (units as the parameters they set).
    layout : tuple of str
        Names of the full vector (the controller's layout order).
    base : tuple of float
        Full vector at ``z = 0`` (the fixed values).
    terms : tuple of (int, int, float)
        ``(full index, z index, coefficient)``: ``full[i] += c z[k]``.
    wrap : tuple of int
        Full indices wrapped to (-pi, pi] after the sum (loop-closing phase biases).
    start : tuple of float
        A starting point inside the bounds (for local searches).
    doc : str
        One line: what the space is and where it comes from.
    """

    name: str
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    layout: tuple[str, ...]
    base: tuple[float, ...]
    terms: tuple[tuple[int, int, float], ...]
    wrap: tuple[int, ...] = ()
    start: tuple[float, ...] = ()
    doc: str = ""
    picks: tuple[int, ...] = field(init=False, repr=False, compare=False)
    identity: bool = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for attr in ("names", "layout", "wrap"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        for attr in ("lower", "upper", "base", "start"):
            object.__setattr__(self, attr, tuple(float(v) for v in getattr(self, attr)))
        object.__setattr__(
            self, "terms", tuple((int(i), int(k), float(c)) for i, k, c in self.terms)
        )
        n, m = len(self.names), len(self.layout)
        where = f"search space {self.name!r}"
        if len(self.lower) != n or len(self.upper) != n:
            raise SearchSpaceError(
                f"{where}: {n} names but {len(self.lower)} / {len(self.upper)} bounds"
            )
        if len(self.base) != m:
            raise SearchSpaceError(f"{where}: base has {len(self.base)} values, layout {m}")
        bad = [
            x for x, lo, hi in zip(self.names, self.lower, self.upper, strict=True) if not lo <= hi
        ]
        if bad:
            raise SearchSpaceError(f"{where}: lower > upper (or NaN) for {bad}")
        for i, k, _c in self.terms:
            if not (0 <= i < m and 0 <= k < n):
                raise SearchSpaceError(f"{where}: term ({i}, {k}) outside {m} x {n}")
        if not self.start:
            mid = [0.5 * (lo + hi) for lo, hi in zip(self.lower, self.upper, strict=True)]
            object.__setattr__(self, "start", tuple(mid))
        elif len(self.start) != n:
            raise SearchSpaceError(f"{where}: start has {len(self.start)} values, want {n}")
        into: dict[int, list[tuple[int, float]]] = {}
        for i, k, c in self.terms:
            into.setdefault(i, []).append((k, c))
        picks = []
        for k in range(n):
            cand = [
                i
                for i, ts in sorted(into.items())
                if ts == [(k, 1.0)] and self.base[i] == 0.0 and i not in self.wrap
            ]
            if not cand:
                raise SearchSpaceError(
                    f"{where}: search coordinate {self.names[k]!r} is copied into no full "
                    "parameter unchanged, so the space cannot be reduced"
                )
            picks.append(cand[0])
        object.__setattr__(self, "picks", tuple(picks))
        diagonal = tuple((k, k, 1.0) for k in range(m))
        same = n == m and self.terms == diagonal and not any(self.base) and not self.wrap
        object.__setattr__(self, "identity", same)

    # ------------------------------------------------------------------ sizes and bounds
    @property
    def size(self) -> int:
        """Number of search coordinates."""
        return len(self.names)

    @property
    def n_full(self) -> int:
        """Length of the full vector."""
        return len(self.layout)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` arrays of the search coordinates."""
        return np.array(self.lower), np.array(self.upper)

    def matrix(self) -> np.ndarray:
        """The dense ``(n_full, size)`` coefficient matrix ``C``."""
        c = np.zeros((self.n_full, self.size))
        for i, k, v in self.terms:
            c[i, k] += v
        return c

    def full_range(self) -> tuple[np.ndarray, np.ndarray]:
        """Smallest and largest value of every full parameter over the box (before wraps).

        Wrapped entries lie in [-pi, pi] whatever the sum.
        """
        c = self.matrix()
        lo, hi = self.bounds()
        base = np.array(self.base)
        fmin = base + np.where(c > 0, c * lo, c * hi).sum(axis=1)
        fmax = base + np.where(c > 0, c * hi, c * lo).sum(axis=1)
        w = list(self.wrap)
        fmin[w], fmax[w] = -math.pi, math.pi
        return fmin, fmax

    # ------------------------------------------------------------------ maps
    def _check(self, z: Sequence[float] | np.ndarray, where: str) -> np.ndarray:
        arr = np.asarray(z, dtype=float)
        if arr.shape[-1:] != (self.size,) or arr.ndim > 2:
            raise SearchSpaceError(
                f"{where}: search space {self.name!r} takes {self.size} values "
                f"({', '.join(self.names)}), got shape {arr.shape}"
            )
        if not np.all(np.isfinite(arr)):
            raise SearchSpaceError(f"{where}: non-finite value in {arr.tolist()}")
        lo, hi = self.bounds()
        slack = _TOL * np.maximum(1.0, np.abs(hi - lo))
        out = (arr < lo - slack) | (arr > hi + slack)
        if np.any(out):
            k = int(np.flatnonzero(out.reshape(-1, self.size).any(axis=0))[0])
            v = arr.reshape(-1, self.size)[:, k]
            raise SearchSpaceError(
                f"{where}: {self.names[k]} = {v.tolist()} outside "
                f"[{self.lower[k]:.6g}, {self.upper[k]:.6g}] of search space {self.name!r}"
            )
        return arr

    def expand(self, z: Sequence[float] | np.ndarray) -> np.ndarray:
        """Full parameter vector(s) of ``z`` (shape ``(size,)`` or ``(M, size)``).

        Raises
        ------
        SearchSpaceError
            Wrong length, non-finite values or values outside the bounds (named).
        """
        arr = self._check(z, "expand")
        if self.identity:  # bit for bit (no -0.0 + 0.0)
            return arr.copy()
        full = np.asarray(self.base) + arr @ self.matrix().T
        if self.wrap:
            w = list(self.wrap)
            full[..., w] = np.vectorize(math.remainder)(full[..., w], TWO_PI)
        return full

    def reduce(self, full: Sequence[float] | np.ndarray, check: bool = True) -> np.ndarray:
        """Search coordinates of a full vector (shape ``(n_full,)`` or ``(M, n_full)``).

        Parameters
        ----------
        full
            Full vector(s) in the layout order.
        check
            Require that ``full`` lies in the space (``expand(reduce(full)) == full`` within
            1e-9, wrapped entries modulo 2 pi); a vector outside is an error naming the first
            parameter that differs.
        """
        arr = np.asarray(full, dtype=float)
        if arr.shape[-1:] != (self.n_full,) or arr.ndim > 2:
            raise SearchSpaceError(
                f"reduce: search space {self.name!r} maps onto {self.n_full} parameters, "
                f"got shape {arr.shape}"
            )
        z = arr[..., list(self.picks)]
        if check:
            back = self.expand(z)
            diff = back - arr
            if self.wrap:
                w = list(self.wrap)
                diff[..., w] = np.vectorize(math.remainder)(diff[..., w], TWO_PI)
            bad = np.abs(diff) > _TOL * np.maximum(1.0, np.abs(arr))
            if np.any(bad):
                i = int(np.flatnonzero(bad.reshape(-1, self.n_full).any(axis=0))[0])
                got = arr.reshape(-1, self.n_full)[:, i]
                want = back.reshape(-1, self.n_full)[:, i]
                raise SearchSpaceError(
                    f"reduce: the vector is not in search space {self.name!r}: "
                    f"{self.layout[i]} = {got.tolist()} but the space gives {want.tolist()}"
                )
        return z

    def to_dict(self, z: Sequence[float] | np.ndarray) -> dict[str, float]:
        """``{name: value}`` of one ``z``."""
        arr = self._check(z, "to_dict").ravel()
        return {n: float(v) for n, v in zip(self.names, arr, strict=True)}

    def fits(self, controller) -> None:
        """Raise :class:`SearchSpaceError` unless this space maps onto ``controller``'s layout.

        The layout names must match and the full range of every parameter must lie within
        the controller's bounds.
        """
        names = tuple(controller.layout.names)
        if names != self.layout:
            raise SearchSpaceError(
                f"search space {self.name!r} was built for another layout "
                f"({len(self.layout)} parameters) than {controller.describe()} ({len(names)})"
            )
        fmin, fmax = self.full_range()
        lo, hi = controller.layout.bounds()
        bad = np.flatnonzero((fmin < lo - _TOL) | (fmax > hi + _TOL))
        if bad.size:
            i = int(bad[0])
            raise SearchSpaceError(
                f"search space {self.name!r} sets {names[i]} in [{fmin[i]:.6g}, {fmax[i]:.6g}], "
                f"outside its bounds [{lo[i]:.6g}, {hi[i]:.6g}] in {controller.describe()}"
            )


# ---------------------------------------------------------------------- builders
def full_space(controller) -> SearchSpace:
    """Every parameter of the layout within its bounds (identity map).

    For a :class:`~oscillators.controllers.CpgController` this includes every bias on its
    own, so loops need not close (the CPG then does not phase-lock on a fixed pattern).
    """
    lay = controller.layout
    n = len(lay)
    lo, hi = lay.bounds()
    return SearchSpace(
        "full",
        tuple(lay.names),
        tuple(lo),
        tuple(hi),
        tuple(lay.names),
        (0.0,) * n,
        tuple((k, k, 1.0) for k in range(n)),
        start=tuple(lay.defaults()),
        doc=f"every parameter of {controller.describe()}",
    )


class _CpgMap:
    """Builds the terms of a CPG space by parameter name (checks the controller first)."""

    def __init__(self, space: str, controller) -> None:
        from oscillators.controllers import CpgController

        if not isinstance(controller, CpgController):
            raise SearchSpaceError(
                f"search space {space!r} is for the CPG controller (controller 'cpg'), "
                f"not {controller.describe()}"
            )
        self.space = space
        self.controller = controller
        self.graph = controller.graph
        self.layout = controller.layout
        self.base = np.zeros(len(self.layout))
        self.terms: list[tuple[int, int, float]] = []
        self.wrap: list[int] = []
        self.names: list[str] = []
        self.lower: list[float] = []
        self.upper: list[float] = []
        # the paper's fixed values; each may be overwritten by a search coordinate
        self.fix("a_r", PAPER_FIXED["a_r"])
        self.fix("a_x", PAPER_FIXED["a_x"])
        for c in self.graph.couplings:
            self.fix(f"w[{c.i}-{c.j}]", PAPER_FIXED["w"])

    def module(self, name: str, node: str) -> str:
        """Layout name of module parameter ``name`` of ``node``."""
        if self.controller.homogeneous:
            return name
        return f"{name}[{node}]"

    def fix(self, name: str, value: float) -> None:
        """Full parameter ``name`` = ``value`` (no search coordinate)."""
        i = self.layout.index(name)
        self.base[i] = value
        self.terms = [t for t in self.terms if t[0] != i]

    def coordinate(self, name: str, lower: float, upper: float) -> int:
        """A new search coordinate; returns its index."""
        self.names.append(name)
        self.lower.append(lower)
        self.upper.append(upper)
        return len(self.names) - 1

    def set(self, name: str, k: int, coefficient: float = 1.0) -> None:
        """Full parameter ``name`` = ``coefficient * z[k]`` (replacing a fixed value)."""
        i = self.layout.index(name)
        self.base[i] = 0.0
        self.terms = [t for t in self.terms if t[0] != i]
        self.terms.append((i, k, coefficient))

    def add(self, name: str, k: int, coefficient: float) -> None:
        """Full parameter ``name`` += ``coefficient * z[k]``."""
        self.terms.append((self.layout.index(name), k, coefficient))

    def bias(self, a: str, b: str) -> tuple[str, float]:
        """Layout name of the coupling bias between ``a`` and ``b``, and its sign.

        The full parameter is ``sign * varphi_ab`` with ``varphi_ab = phi_b - phi_a``.
        """
        for c in self.graph.couplings:
            if (c.i, c.j) == (a, b):
                return f"varphi[{a}-{b}]", 1.0
            if (c.i, c.j) == (b, a):
                return f"varphi[{b}-{a}]", -1.0
        raise SearchSpaceError(f"search space {self.space!r}: no coupling {a}-{b} in the CPG graph")

    def set_lag(self, a: str, b: str, k: int) -> None:
        """``varphi_ab`` = z[k] (phi_b - phi_a in the locked state)."""
        name, sign = self.bias(a, b)
        self.set(name, k, sign)

    def fix_lag(self, a: str, b: str, value: float) -> None:
        """``varphi_ab`` = ``value`` (rad)."""
        name, sign = self.bias(a, b)
        self.fix(name, sign * value)

    def build(self, doc: str) -> SearchSpace:
        space = SearchSpace(
            self.space,
            tuple(self.names),
            tuple(self.lower),
            tuple(self.upper),
            tuple(self.layout.names),
            tuple(self.base.tolist()),
            tuple(self.terms),
            tuple(self.wrap),
            doc=doc,
        )
        space.fits(self.controller)
        return space


def _neighbours(graph) -> dict[str, list[str]]:
    adj: dict[str, list[str]] = {n: [] for n in graph.nodes}
    for c in graph.couplings:
        adj[c.i].append(c.j)
        adj[c.j].append(c.i)
    order = {n: k for k, n in enumerate(graph.nodes)}
    return {n: sorted(v, key=order.__getitem__) for n, v in adj.items()}


def _chain(space: str, graph) -> list[str]:
    """The nodes of a path graph from its first end (node order), or an error."""
    adj = _neighbours(graph)
    ends = [n for n in graph.nodes if len(adj[n]) <= 1]
    n = graph.n
    if (
        n < 2
        or len(graph.couplings) != n - 1
        or any(len(v) > 2 for v in adj.values())
        or len(ends) != 2
    ):
        raise SearchSpaceError(
            f"search space {space!r} needs a chain of coupled modules (the snake); this CPG "
            f"has {n} modules and couplings {[(c.i, c.j) for c in graph.couplings]}"
        )
    path, prev = [ends[0]], None
    while len(path) < n:
        nxt = [x for x in adj[path[-1]] if x != prev]
        prev = path[-1]
        path.append(nxt[0])
    return path


def _loop_with_legs(space: str, graph, k: int) -> tuple[list[str], dict[str, str]]:
    """Inner loop (walk order) of ``k`` modules and the outer module of each, or an error."""
    adj = _neighbours(graph)
    outer = [n for n in graph.nodes if len(adj[n]) == 1]
    inner = [n for n in graph.nodes if n not in outer]
    legs = {}
    ok = graph.n == 2 * k and len(graph.couplings) == 2 * k and len(inner) == k
    if ok:
        for o in outer:
            legs.setdefault(adj[o][0], []).append(o)
        ok = sorted(legs) == sorted(inner) and all(len(v) == 1 for v in legs.values())
        ok = ok and all(len([x for x in adj[i] if x in inner]) == 2 for i in inner)
    if not ok:
        raise SearchSpaceError(
            f"search space {space!r} needs a loop of {k} inner modules, each with one outer "
            f"module ({2 * k} modules, {2 * k} couplings); this CPG has {graph.n} modules and "
            f"couplings {[(c.i, c.j) for c in graph.couplings]}"
        )
    loop, prev = [inner[0]], None
    while len(loop) < k:
        nxt = [x for x in adj[loop[-1]] if x in inner and x != prev and x not in loop]
        prev = loop[-1]
        loop.append(nxt[0])
    if loop[0] not in adj[loop[-1]]:  # pragma: no cover - guaranteed by the degree checks
        raise SearchSpaceError(f"search space {space!r}: inner modules {loop} do not close a loop")
    return loop, {i: legs[i][0] for i in loop}


def paper_snake(controller) -> SearchSpace:
    """Paper 5.3: shared amplitude ``R`` [0, 0.6] rad and lag ``varphi`` [0, pi] rad on a chain.

    ``varphi`` is ``phi_{k+1} - phi_k`` along the chain (from its first end in node order);
    ``omega = 0.6 pi`` rad/s and ``X = 0`` for every module; weights and gains as
    :data:`PAPER_FIXED`. Works on a homogeneous or heterogeneous CPG.
    """
    m = _CpgMap("paper_snake", controller)
    path = _chain("paper_snake", m.graph)
    r = m.coordinate("R", 0.0, 0.6)
    lag = m.coordinate("varphi", 0.0, math.pi)
    nodes = path[:1] if controller.homogeneous else path
    for node in nodes:
        m.fix(m.module("omega", node), PAPER_FIXED["omega"])
        m.fix(m.module("X", node), 0.0)
        m.set(m.module("R", node), r)
    for a, b in zip(path, path[1:], strict=False):
        m.set_lag(a, b, lag)
    return m.build("paper 5.3 (snake): shared R in [0, 0.6] rad, shared lag in [0, pi] rad")


def _paper_legged(space: str, controller, k: int, lags: Sequence[float | None]) -> _CpgMap:
    """Tripod / quadruped: the common part (R_i, R_o, X_o, varphi_io, inner lags).

    ``lags`` gives the inner lags along the loop except the closing one: a value fixes it,
    ``None`` makes it a search coordinate ``varphi_<a><b>`` (paper numbering). The closing
    lag is the sum of the others (mod 2 pi).
    """
    m = _CpgMap(space, controller)
    if controller.homogeneous:
        raise SearchSpaceError(
            f"search space {space!r} has different inner and outer amplitudes; it needs a "
            "heterogeneous CPG (homogeneous=False)"
        )
    loop, legs = _loop_with_legs(space, m.graph, k)
    number = {}
    for idx, node in enumerate(loop):  # the paper's numbers: inner 1, 3, 5, (7); outer +1
        number[node], number[legs[node]] = 2 * idx + 1, 2 * idx + 2
    r_i = m.coordinate("R_i", 0.0, math.pi / 4)
    r_o = m.coordinate("R_o", 0.0, math.pi / 2)
    x_o = m.coordinate("X_o", 0.0, math.pi / 2)
    io = m.coordinate("varphi_io", 0.0, TWO_PI)
    for node in loop:
        leg = legs[node]
        for n in (node, leg):
            m.fix(m.module("omega", n), PAPER_FIXED["omega"])
        m.set(m.module("R", node), r_i)
        m.fix(m.module("X", node), PAPER_FIXED["X_i"])
        m.set(m.module("R", leg), r_o)
        m.set(m.module("X", leg), x_o)
        m.set_lag(node, leg, io)
    edges = list(zip(loop, loop[1:] + loop[:1], strict=True))
    closing_name, closing_sign = m.bias(*edges[-1][::-1])  # varphi_{first,last} = sum
    m.fix(closing_name, 0.0)
    fixed_sum = 0.0
    for (a, b), value in zip(edges[:-1], lags, strict=True):
        if value is None:
            kk = m.coordinate(f"varphi_{number[a]}{number[b]}", 0.0, TWO_PI)
            m.set_lag(a, b, kk)
            m.add(closing_name, kk, closing_sign)
        else:
            m.fix_lag(a, b, value)
            fixed_sum += value
    m.base[m.layout.index(closing_name)] = closing_sign * fixed_sum
    m.wrap.append(m.layout.index(closing_name))
    return m


def paper_tripod(controller) -> SearchSpace:
    """Paper 5.4, Table 2: ``R_i, R_o, X_o, varphi_io, varphi_13, varphi_35`` (6), loop filled.

    ``varphi_15 = -varphi_51 = varphi_13 + varphi_35`` wrapped to (-pi, pi], so the loop
    1 -> 3 -> 5 -> 1 sums to a multiple of 2 pi.
    """
    m = _paper_legged("paper_tripod", controller, 3, (None, None))
    return m.build("paper 5.4, Table 2 (tripod): 6 parameters, varphi_51 fills the loop")


def paper_quadruped(controller) -> SearchSpace:
    """Paper 5.5: ``R_i, R_o, X_o, varphi_io, varphi_35`` (5), ``varphi_13 = varphi_57 = 0``.

    ``varphi_17 = -varphi_71 = varphi_13 + varphi_35 + varphi_57 = varphi_35`` wrapped to
    (-pi, pi]. Ranges as the tripod's Table 2 (R: the paper gives none for the quadruped).
    """
    m = _paper_legged("paper_quadruped", controller, 4, (0.0, None, 0.0))
    return m.build(
        "paper 5.5 (quadruped): 5 parameters, varphi_13 = varphi_57 = 0, varphi_71 filled"
    )


#: Search-space builders ``builder(controller) -> SearchSpace`` by name.
SPACES: Registry[SearchSpace] = Registry("search space")
SPACES.register("full", full_space)
SPACES.register("paper_snake", paper_snake)
SPACES.register("paper_tripod", paper_tripod)
SPACES.register("paper_quadruped", paper_quadruped)


def space_names() -> tuple[str, ...]:
    """Registered search-space names."""
    return SPACES.names()


def make_space(name: str, controller, where: str = "") -> SearchSpace:
    """Build the search space ``name`` for ``controller``.

    Raises
    ------
    cosim.errors.RegistryError
        Unknown name (listing the registered ones).
    SearchSpaceError
        The space does not fit the controller (its kind, homogeneity or coupling graph).
    """
    builder: Callable = SPACES.entry(SPACES.canonical(name, where))
    space = builder(controller)
    if not isinstance(space, SearchSpace):
        raise SearchSpaceError(
            f"search-space builder {name!r} returned {type(space).__name__}, not a SearchSpace"
        )
    return space


def cpg_network_parameters(controller, full: Sequence[float] | np.ndarray) -> np.ndarray:
    """The :class:`oscillators.CpgNetwork` parameter vector of a CPG controller's full vector.

    ``[omega (N), R (N), X (N), a_r, a_x, w (E), varphi (E)]`` with the ``E`` directed terms
    of ``controller.graph.directed()`` (each bidirectional coupling twice, the reverse with
    ``-varphi``): what :meth:`cosim.adapters.cpg.DistributedCpg.set_parameters` takes with
    ``network=controller.network`` (or any :class:`~oscillators.CpgNetwork` on
    ``controller.graph``). Evaluated from the controller's symbolic ``prepare`` (no compiler).

    Parameters
    ----------
    controller : oscillators.controllers.CpgController
        The controller whose layout ``full`` follows.
    full : array_like
        Full parameter vector (validated against the layout's bounds).
    """
    from oscillators.controllers import CpgController

    if not isinstance(controller, CpgController):
        raise SearchSpaceError(
            f"cpg_network_parameters needs a CpgController, not {controller.describe()}"
        )
    p = controller.layout.validate(full, where="full vector")
    return np.asarray(controller.prepare_function(p), dtype=float).ravel()
