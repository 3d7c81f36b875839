import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oscillators import (
    Coupling,
    CouplingGraph,
    LoopConsistencyError,
    NetworkError,
    ParameterError,
    chain,
    from_connection_graph,
    resolve_biases,
    ring,
    star,
)

TWO_PI = 2 * math.pi


def test_chain_ring_star_shapes():
    assert chain(5).n == 5 and len(chain(5).couplings) == 4
    r = ring(6)
    assert len(r.couplings) == 6
    assert all(c.bias == pytest.approx(TWO_PI / 6) for c in r.couplings)
    s = star(3, bias=[0.1, 0.2, 0.3])
    assert s.n == 4 and [c.bias for c in s.couplings] == [0.1, 0.2, 0.3]


def test_directed_terms_are_antisymmetric():
    g = chain(3, weight=2.0, bias=0.4)
    d = g.directed()
    assert (0, 1, 2.0, 0.4) in d and (1, 0, 2.0, -0.4) in d


def test_tripod_rule_fills_the_last_bias():
    # inner loop 1-3-5 of the paper's tripod: varphi_51 = -(varphi_13 + varphi_35)
    nodes = ["1", "2", "3", "4", "5", "6"]
    cs = [
        Coupling("1", "2", 5, 0.3),
        Coupling("3", "4", 5, 0.3),
        Coupling("5", "6", 5, 0.3),
        Coupling("1", "3", 5, 1.0),
        Coupling("3", "5", 5, 2.5),
        Coupling("5", "1", 5, None),
    ]
    g = resolve_biases(CouplingGraph(nodes, cs))
    filled = g.couplings[-1].bias
    assert math.remainder(filled + 1.0 + 2.5, TWO_PI) == pytest.approx(0.0, abs=1e-12)


def test_inconsistent_loop_is_named_and_fill_repairs_it():
    cs = [Coupling("a", "b", 5, 1.0), Coupling("b", "c", 5, 1.0), Coupling("c", "a", 5, 1.0)]
    g = CouplingGraph(("a", "b", "c"), cs)
    with pytest.raises(LoopConsistencyError) as err:
        resolve_biases(g)
    msg = str(err.value)
    assert "c -> a -> b -> c" in msg or "a -> b -> c" in msg
    fixed = resolve_biases(g, fill=True)
    assert math.remainder(sum(c.bias for c in fixed.couplings), TWO_PI) == pytest.approx(
        0, abs=1e-12
    )
    # only the last coupling of the loop changed
    assert [c.bias for c in fixed.couplings[:2]] == [1.0, 1.0]


def test_every_inconsistent_loop_is_reported():
    # two independent triangles sharing node b, both inconsistent
    cs = [
        Coupling("a", "b", 5, 1.0),
        Coupling("b", "c", 5, 1.0),
        Coupling("c", "a", 5, 1.0),
        Coupling("b", "d", 5, 0.5),
        Coupling("d", "e", 5, 0.5),
        Coupling("e", "b", 5, 0.5),
    ]
    with pytest.raises(LoopConsistencyError, match="2 inconsistent loop"):
        resolve_biases(CouplingGraph(("a", "b", "c", "d", "e"), cs))


def test_ring_with_inconsistent_bias_raises():
    with pytest.raises(LoopConsistencyError):
        ring(5, bias=0.3)
    assert len(ring(4, bias=math.pi / 2).couplings) == 4


def test_undetermined_bias_on_a_bridge_raises():
    g = CouplingGraph(("a", "b"), (Coupling("a", "b", 5, None),))
    with pytest.raises(LoopConsistencyError, match="closes no loop"):
        resolve_biases(g)
    with pytest.raises(LoopConsistencyError, match="unset"):
        g.directed()


@pytest.mark.parametrize(
    ("nodes", "couplings", "error", "match"),
    [
        (("a", "b"), [Coupling("a", "x")], NetworkError, "unknown node 'x'"),
        (("a", "b"), [Coupling("a", "a")], NetworkError, "itself"),
        (("a", "b"), [Coupling("a", "b"), Coupling("b", "a")], NetworkError, "duplicates"),
        (("a", "a"), [], NetworkError, "twice"),
        (("a", "b"), [Coupling("a", "b", -1.0)], ParameterError, "weight"),
        (("a", "b"), [Coupling("a", "b", 5.0, float("nan"))], ParameterError, "bias"),
        (("a", "b"), [Coupling("a", "b", float("inf"))], ParameterError, "weight"),
    ],
)
def test_bad_graphs_raise_clear_errors(nodes, couplings, error, match):
    with pytest.raises(error, match=match):
        CouplingGraph(nodes, tuple(couplings))


def test_one_way_couplings_must_have_opposite_biases():
    ok = [Coupling("a", "b", 5, 0.4, False), Coupling("b", "a", 5, -0.4, False)]
    CouplingGraph(("a", "b"), tuple(ok))
    bad = [Coupling("a", "b", 5, 0.4, False), Coupling("b", "a", 5, 0.4, False)]
    with pytest.raises(LoopConsistencyError, match="varphi_ij = -varphi_ji"):
        CouplingGraph(("a", "b"), tuple(bad))


def test_from_connection_graph_uses_mapping_and_fills():
    nodes = ("c", "l", "r")
    edges = [("c", "l"), ("l", "r"), ("r", "c")]
    g = from_connection_graph(nodes, edges, bias={("c", "l"): 1.0, ("r", "l"): -2.0})
    b = {(c.i, c.j): c.bias for c in g.couplings}
    assert b[("l", "r")] == pytest.approx(2.0)
    assert math.remainder(1.0 + 2.0 + b[("r", "c")], TWO_PI) == pytest.approx(0, abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(3, 9),
    extra=st.integers(0, 6),
    seed=st.integers(0, 2**31),
)
def test_biases_from_potentials_are_always_consistent(n, extra, seed):
    rng = np.random.default_rng(seed)
    pot = rng.uniform(-10, 10, n)
    names = [f"n{k}" for k in range(n)]
    pairs = {(k, k + 1) for k in range(n - 1)}  # spanning path
    for _ in range(extra):
        a, b = sorted(rng.choice(n, 2, replace=False).tolist())
        pairs.add((a, b))
    cs = [Coupling(names[a], names[b], 1.0, float(pot[b] - pot[a])) for a, b in sorted(pairs)]
    g = CouplingGraph(tuple(names), tuple(cs))
    assert resolve_biases(g) == g
    chords = [k for k, ab in enumerate(sorted(pairs)) if ab[1] != ab[0] + 1]
    if chords:  # an edge off the spanning path lies on a loop: break it
        broken = list(cs)
        k = chords[0]
        broken[k] = Coupling(broken[k].i, broken[k].j, 1.0, broken[k].bias + 0.3)
        with pytest.raises(LoopConsistencyError):
            resolve_biases(CouplingGraph(tuple(names), tuple(broken)))
