"""Coupling graphs of CPG networks: nodes, couplings, and loop consistency of the phase biases.

Conventions (Ijspeert's and the paper's): oscillator ``i`` receives from ``j`` through the term
``w_ij r_j sin(phi_j - phi_i - varphi_ij)``, so in the locked state ``phi_j - phi_i = varphi_ij``.
A bidirectional :class:`Coupling` ``(i, j, weight, bias)`` stands for both directed terms with
``varphi_ij = bias`` and ``varphi_ji = -bias``. Around any closed loop of couplings the biases
(taken in the direction of travel) must sum to a multiple of ``2 pi``; :func:`resolve_biases`
checks this on a fundamental-cycle basis (a spanning tree plus one loop per remaining edge),
which covers every loop of the graph, and can fill the last bias of each loop as the paper's
software did for the tripod and quadruped.

References
----------
A. Sproewitz, R. Moeckel, J. Maye, A. J. Ijspeert, "Learning to move in modular robots using
central pattern generators and online optimization", Int. J. Robotics Research 27(3-4), 2008.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from .errors import LoopConsistencyError, NetworkError, ParameterError

__all__ = [
    "Coupling",
    "CouplingGraph",
    "chain",
    "from_connection_graph",
    "phase_offsets",
    "resolve_biases",
    "ring",
    "star",
]

TWO_PI = 2.0 * math.pi
_LOOP_TOL = 1e-9


@dataclass(frozen=True)
class Coupling:
    """One coupling between two oscillators.

    Parameters
    ----------
    i, j
        Node names. The bias is the desired ``phi_j - phi_i`` in the locked state.
    weight
        Coupling weight ``w_ij`` (1/s), >= 0. The paper uses 5.
    bias
        Phase bias ``varphi_ij`` (rad); ``None`` asks :func:`resolve_biases` to fill it.
    bidirectional
        ``True`` (default): ``j`` also receives from ``i`` with ``varphi_ji = -varphi_ij``.
    weight_back
        Weight ``w_ji`` (1/s) of the reverse direction; ``None`` means equal to ``weight``.
    """

    i: str
    j: str
    weight: float = 5.0
    bias: float | None = 0.0
    bidirectional: bool = True
    weight_back: float | None = None


@dataclass(frozen=True)
class CouplingGraph:
    """Nodes (oscillator names, in state order) and their couplings.

    Validated on construction: unique node names, couplings between known, distinct nodes,
    at most one coupling per node pair (directed couplings in both directions must agree on
    ``varphi_ij = -varphi_ji``), finite non-negative weights, finite biases.
    """

    nodes: tuple[str, ...]
    couplings: tuple[Coupling, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", tuple(str(n) for n in self.nodes))
        object.__setattr__(self, "couplings", tuple(self.couplings))
        _validate(self)

    @property
    def n(self) -> int:
        """Number of oscillators."""
        return len(self.nodes)

    def index(self, name: str) -> int:
        """Position of node ``name`` in the state vector."""
        try:
            return self.nodes.index(name)
        except ValueError:
            raise NetworkError(
                f"unknown node {name!r}; the graph's nodes are {list(self.nodes)}"
            ) from None

    def directed(self) -> list[tuple[int, int, float, float]]:
        """Directed terms ``(i, j, w_ij, varphi_ij)``: ``i`` receives from ``j``.

        Raises :class:`LoopConsistencyError` if a bias is still ``None``.
        """
        out: list[tuple[int, int, float, float]] = []
        for c in self.couplings:
            if c.bias is None:
                raise LoopConsistencyError(
                    f"the bias of coupling {c.i}-{c.j} is unset (None); call "
                    "resolve_biases(graph, fill=True) or give it a value"
                )
            i, j = self.index(c.i), self.index(c.j)
            out.append((i, j, float(c.weight), float(c.bias)))
            if c.bidirectional:
                wb = c.weight if c.weight_back is None else c.weight_back
                out.append((j, i, float(wb), -float(c.bias)))
        return out

    def with_biases(self, biases: Sequence[float | None]) -> CouplingGraph:
        """Copy with the couplings' biases replaced (one value per coupling, in order)."""
        if len(biases) != len(self.couplings):
            raise ParameterError(
                f"expected {len(self.couplings)} biases (one per coupling), got {len(biases)}"
            )
        cs = tuple(replace(c, bias=b) for c, b in zip(self.couplings, biases, strict=True))
        return CouplingGraph(self.nodes, cs)

    def with_weights(self, weight: float) -> CouplingGraph:
        """Copy with every coupling weight (both directions) set to ``weight`` (1/s)."""
        cs = tuple(replace(c, weight=weight, weight_back=None) for c in self.couplings)
        return CouplingGraph(self.nodes, cs)


def _validate(g: CouplingGraph) -> None:
    seen_nodes: set[str] = set()
    for n in g.nodes:
        if n in seen_nodes:
            raise NetworkError(f"node name {n!r} appears twice in {list(g.nodes)}")
        seen_nodes.add(n)
    pairs: dict[tuple[str, str], Coupling] = {}
    for k, c in enumerate(g.couplings):
        where = f"coupling #{k} ({c.i}-{c.j})"
        for name in (c.i, c.j):
            if name not in seen_nodes:
                raise NetworkError(
                    f"{where} names unknown node {name!r}; known nodes: {list(g.nodes)}"
                )
        if c.i == c.j:
            raise NetworkError(f"{where} couples node {c.i!r} to itself")
        for label, w in (("weight", c.weight), ("weight_back", c.weight_back)):
            if w is None:
                continue
            if not math.isfinite(w) or w < 0:
                raise ParameterError(f"{where}: {label} must be finite and >= 0 (1/s), got {w}")
        if c.bias is not None and not math.isfinite(c.bias):
            raise ParameterError(f"{where}: bias must be finite (rad), got {c.bias}")
        key = (c.i, c.j)
        rev = (c.j, c.i)
        if key in pairs or (rev in pairs and (c.bidirectional or pairs[rev].bidirectional)):
            other = pairs.get(key) or pairs[rev]
            raise NetworkError(
                f"{where} duplicates coupling {other.i}-{other.j}; give one bidirectional "
                "coupling per pair of nodes"
            )
        if rev in pairs:  # two one-way couplings: the biases must be opposite
            o = pairs[rev]
            if o.bias is not None and c.bias is not None:
                if abs(_wrap(o.bias + c.bias)) > _LOOP_TOL:
                    raise LoopConsistencyError(
                        f"{where}: varphi_{c.i}{c.j} = {c.bias} but varphi_{o.i}{o.j} = "
                        f"{o.bias}; bidirectional couplings need varphi_ij = -varphi_ji"
                    )
        pairs[key] = c


def _wrap(a: float) -> float:
    """Wrap an angle to (-pi, pi]."""
    return math.remainder(a, TWO_PI)


def resolve_biases(graph: CouplingGraph, fill: bool = False) -> CouplingGraph:
    """Check every closed loop of couplings and optionally fill missing or closing biases.

    A spanning forest is grown over the couplings in their given order; each coupling that
    closes a loop is that loop's *last* coupling. Its bias must equal the sum of the tree
    biases around the loop modulo ``2 pi``.

    Parameters
    ----------
    graph
        The network. Couplings with ``bias=None`` are filled from their loop.
    fill
        ``False``: raise on any inconsistent loop, naming every such loop. ``True``: overwrite
        the last bias of each inconsistent loop so it closes (the paper's tripod rule
        ``varphi_51 = -(varphi_13 + varphi_35)``).

    Returns
    -------
    CouplingGraph
        The graph with every bias set and every loop consistent.

    Raises
    ------
    LoopConsistencyError
        Inconsistent loops (with ``fill=False``), or a ``None`` bias on a coupling that
        closes no loop (nothing determines it).
    """
    # Tree edges first among known biases (in order), then unknown ones.
    order = sorted(range(len(graph.couplings)), key=lambda k: graph.couplings[k].bias is None)
    tree, closing = _spanning_forest(graph, order)
    for k in tree:
        if graph.couplings[k].bias is None:
            c = graph.couplings[k]
            raise LoopConsistencyError(
                f"the bias of coupling {c.i}-{c.j} is None but it closes no loop, so nothing "
                "determines it; give it a value"
            )
    potential, prev = _potentials(graph, tree)
    biases: list[float | None] = [c.bias for c in graph.couplings]
    errors: list[str] = []
    for k in sorted(closing):
        c = graph.couplings[k]
        i, j = graph.index(c.i), graph.index(c.j)
        expected = _wrap(potential[j] - potential[i])
        if c.bias is not None and abs(_wrap(c.bias - expected)) <= _LOOP_TOL:
            continue
        if c.bias is None or fill:
            biases[k] = expected
            continue
        loop = _tree_path(prev, i, j, graph.nodes) + [c.j]
        total = c.bias - expected
        errors.append(
            f"loop {' -> '.join(loop)}: biases sum to {_wrap(total):+.6f} rad (mod 2 pi), "
            f"not 0; set varphi_{c.i}{c.j} = {expected:.6f} or pass fill=True"
        )
    if errors:
        raise LoopConsistencyError(
            f"{len(errors)} inconsistent loop(s) of phase biases:\n  " + "\n  ".join(errors)
        )
    return graph.with_biases(biases)


def _spanning_forest(graph: CouplingGraph, order: Sequence[int]) -> tuple[list[int], list[int]]:
    """Split couplings (visited in ``order``) into spanning-forest and loop-closing ones."""
    parent = list(range(graph.n))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    tree: list[int] = []
    closing: list[int] = []
    for k in order:
        c = graph.couplings[k]
        a, b = find(graph.index(c.i)), find(graph.index(c.j))
        if a == b:
            closing.append(k)
        else:
            parent[a] = b
            tree.append(k)
    return tree, closing


def phase_offsets(graph: CouplingGraph) -> list[float]:
    """Desired phase of every node relative to the first node of its component (rad).

    In the locked state ``phi_i = psi_i + phi_0`` (per connected component). The graph's
    biases must be set and loop consistent (see :func:`resolve_biases`).
    """
    g = resolve_biases(graph)
    tree, _ = _spanning_forest(g, range(len(g.couplings)))
    return _potentials(g, tree)[0]


def _potentials(graph: CouplingGraph, tree: list[int]) -> tuple[list[float], list[int]]:
    """Desired phase of every node relative to its tree root, and BFS parents."""
    adj: dict[int, list[tuple[int, float]]] = {k: [] for k in range(graph.n)}
    for k in tree:
        c = graph.couplings[k]
        i, j = graph.index(c.i), graph.index(c.j)
        assert c.bias is not None
        adj[i].append((j, c.bias))  # phi_j = phi_i + bias
        adj[j].append((i, -c.bias))
    potential = [0.0] * graph.n
    prev = [-1] * graph.n
    seen = [False] * graph.n
    for root in range(graph.n):
        if seen[root]:
            continue
        seen[root] = True
        queue = deque([root])
        while queue:
            a = queue.popleft()
            for b, bias in adj[a]:
                if not seen[b]:
                    seen[b] = True
                    potential[b] = potential[a] + bias
                    prev[b] = a
                    queue.append(b)
    return potential, prev


def _tree_path(prev: list[int], start: int, goal: int, names: tuple[str, ...]) -> list[str]:
    """Node names on the tree path from ``goal`` to ``start`` (goal first)."""

    def up(a: int) -> list[int]:
        out = [a]
        while prev[out[-1]] != -1:
            out.append(prev[out[-1]])
        return out

    pa, pb = up(start), up(goal)
    common = next(x for x in pa if x in set(pb))
    path = pb[: pb.index(common) + 1] + list(reversed(pa[: pa.index(common)]))
    return [names[x] for x in path]


def _names(n: int, names: Sequence[str] | None, prefix: str = "m") -> tuple[str, ...]:
    if n < 1:
        raise ParameterError(f"a network needs at least one oscillator, got n = {n}")
    if names is None:
        return tuple(f"{prefix}{k}" for k in range(n))
    if len(names) != n:
        raise ParameterError(f"expected {n} node names, got {len(names)}: {list(names)}")
    return tuple(names)


def chain(
    n: int, weight: float = 5.0, bias: float = 0.0, names: Sequence[str] | None = None
) -> CouplingGraph:
    """Open chain ``0 - 1 - ... - n-1`` with ``varphi_{k,k+1} = bias`` (rad).

    With ``bias = 2 pi / n`` this is the paper's travelling-wave chain (Fig. 6).
    """
    nodes = _names(n, names)
    cs = tuple(Coupling(nodes[k], nodes[k + 1], weight, bias) for k in range(n - 1))
    return CouplingGraph(nodes, cs)


def ring(
    n: int,
    weight: float = 5.0,
    bias: float | None = None,
    names: Sequence[str] | None = None,
) -> CouplingGraph:
    """Closed ring; ``bias=None`` gives the consistent travelling wave ``2 pi / n``.

    A given ``bias`` must satisfy ``n * bias = 0 (mod 2 pi)`` or :func:`resolve_biases`
    reports the loop.
    """
    nodes = _names(n, names)
    if n < 3:
        raise ParameterError(f"a ring needs at least 3 oscillators, got n = {n}")
    b = TWO_PI / n if bias is None else bias
    cs = tuple(Coupling(nodes[k], nodes[(k + 1) % n], weight, b) for k in range(n))
    return resolve_biases(CouplingGraph(nodes, cs))


def star(
    n_leaves: int,
    weight: float = 5.0,
    bias: float | Sequence[float] = 0.0,
    names: Sequence[str] | None = None,
) -> CouplingGraph:
    """Hub (first node) coupled to ``n_leaves`` leaves with ``varphi_{hub,leaf}``."""
    nodes = _names(n_leaves + 1, names)
    bs = [bias] * n_leaves if isinstance(bias, int | float) else list(bias)
    if len(bs) != n_leaves:
        raise ParameterError(f"expected {n_leaves} leaf biases, got {len(bs)}")
    cs = tuple(Coupling(nodes[0], nodes[k + 1], weight, bs[k]) for k in range(n_leaves))
    return CouplingGraph(nodes, cs)


def from_connection_graph(
    nodes: Iterable[str],
    edges: Iterable[tuple[str, str]],
    weight: float = 5.0,
    bias: float | dict[tuple[str, str], float | None] = 0.0,
    fill: bool = False,
) -> CouplingGraph:
    """Couple oscillators along a robot's mechanical connections.

    Parameters
    ----------
    nodes
        Module names (e.g. ``Morphology.connection_graph()[0]`` from :mod:`multibody`).
    edges
        Undirected module pairs that touch.
    weight
        Coupling weight for every edge (1/s).
    bias
        One bias for every edge (rad), or a mapping ``(i, j) -> varphi_ij``; a missing pair
        or ``None`` is filled from its loop. A mapping keyed ``(j, i)`` is negated.
    fill
        Passed to :func:`resolve_biases`.
    """
    nodes = tuple(nodes)
    cs = []
    for i, j in edges:
        if isinstance(bias, dict):
            if (i, j) in bias:
                b = bias[(i, j)]
            elif (j, i) in bias:
                bj = bias[(j, i)]
                b = None if bj is None else -bj
            else:
                b = None
        else:
            b = float(bias)
        cs.append(Coupling(i, j, weight, b))
    return resolve_biases(CouplingGraph(nodes, tuple(cs)), fill=fill)
