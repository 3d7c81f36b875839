"""Search spaces: the paper's CPG spaces (sizes, symmetries, closed loops), round trips, errors."""

from __future__ import annotations

import functools
import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cosim.errors import RegistryError
from cosim.learning.evaluation import (
    SPACES,
    SearchSpaceError,
    cpg_network_parameters,
    make_space,
    space_names,
)
from multibody import load_morphology
from oscillators import CpgNetwork
from oscillators.controllers import CpgController, SinusoidalController
from oscillators.graph import from_connection_graph, resolve_biases

TWO_PI = 2 * math.pi


def cpg(morphology: str, homogeneous: bool = False) -> CpgController:
    nodes, edges = load_morphology(morphology).connection_graph()
    return CpgController(from_connection_graph(nodes, edges, fill=True), homogeneous)


@functools.cache
def paper_space(name: str):
    return make_space(name, cpg(name.replace("paper_", "yamor_")))


@pytest.fixture(scope="module")
def controllers():
    return {m: cpg(m) for m in ("yamor_snake", "yamor_tripod", "yamor_quadruped", "ybot")}


def box_points(space, n: int = 20, seed: int = 0) -> np.ndarray:
    lo, hi = space.bounds()
    rng = np.random.default_rng(seed)
    return np.vstack([lo, hi, lo + (hi - lo) * rng.random((n, space.size))])


def wrapped(a: float) -> float:
    return math.remainder(a, TWO_PI)


def test_registry_names_and_unknown():
    assert space_names()[:4] == ("full", "paper_snake", "paper_tripod", "paper_quadruped")
    with pytest.raises(RegistryError, match="registered: full, paper_snake"):
        make_space("paper_hexapod", cpg("yamor_snake"))


def test_paper_sizes_and_names(controllers):
    snake = make_space("paper_snake", controllers["yamor_snake"])
    tri = make_space("paper_tripod", controllers["yamor_tripod"])
    quad = make_space("paper_quadruped", controllers["yamor_quadruped"])
    assert (snake.size, tri.size, quad.size) == (2, 6, 5)
    assert tri.names == ("R_i", "R_o", "X_o", "varphi_io", "varphi_13", "varphi_35")
    assert quad.names == ("R_i", "R_o", "X_o", "varphi_io", "varphi_35")
    assert snake.bounds()[0].tolist() == [0.0, 0.0]
    assert snake.bounds()[1].tolist() == pytest.approx([0.6, math.pi], abs=0)
    # Table 2
    assert tri.upper == pytest.approx((math.pi / 4, math.pi / 2, math.pi / 2) + (TWO_PI,) * 3)
    assert tri.lower == (0.0,) * 6


def test_full_is_identity(controllers):
    for c in controllers.values():
        s = make_space("full", c)
        assert s.size == c.n_params and s.names == c.layout.names
        lo, hi = c.layout.bounds()
        assert np.array_equal(s.bounds()[0], lo) and np.array_equal(s.bounds()[1], hi)
        z = box_points(s, 5)
        assert np.array_equal(s.expand(z), z)
        assert np.array_equal(s.start, c.layout.defaults())
    full = make_space("full", SinusoidalController(("a", "b")))
    assert full.size == SinusoidalController(("a", "b")).n_params


def test_tripod_symmetries_and_closed_loop(controllers):
    c = controllers["yamor_tripod"]
    s = make_space("paper_tripod", c)
    for z in box_points(s):
        d = c.layout.to_dict(s.expand(z))  # also checks the controller's bounds
        ri, ro, xo, io, p13, p35 = z
        for inner, outer in (("m1", "m2"), ("m3", "m4"), ("m5", "m6")):
            assert d[f"varphi[{inner}-{outer}]"] == io  # varphi_12 = varphi_34 = varphi_56
            assert d[f"R[{inner}]"] == ri and d[f"R[{outer}]"] == ro
            assert d[f"X[{inner}]"] == 0.0 and d[f"X[{outer}]"] == xo
        assert d["varphi[m1-m3]"] == p13 and d["varphi[m3-m5]"] == p35
        # the loop 1 -> 3 -> 5 -> 1 sums to a multiple of 2 pi (varphi_51 = -varphi_15)
        total = d["varphi[m1-m3]"] + d["varphi[m3-m5]"] - d["varphi[m1-m5]"]
        assert abs(wrapped(total)) < 1e-12
        assert -math.pi <= d["varphi[m1-m5]"] <= math.pi
        # independent check: the graph with these biases passes the loop test unfilled
        biases = [d[f"varphi[{k.i}-{k.j}]"] for k in c.graph.couplings]
        resolve_biases(c.graph.with_biases(biases), fill=False)
        assert all(d[f"omega[m{k}]"] == pytest.approx(0.6 * math.pi, abs=0) for k in range(1, 7))
        assert all(d[f"w[{k.i}-{k.j}]"] == 5.0 for k in c.graph.couplings)
        assert d["a_r"] == d["a_x"] == 20.0


def test_quadruped_symmetries_and_closed_loop(controllers):
    c = controllers["yamor_quadruped"]
    s = make_space("paper_quadruped", c)
    for z in box_points(s):
        d = c.layout.to_dict(s.expand(z))
        ri, ro, xo, io, p35 = z
        for k in (1, 3, 5, 7):
            assert d[f"varphi[m{k}-m{k + 1}]"] == io
            assert d[f"R[m{k}]"] == ri and d[f"R[m{k + 1}]"] == ro
            assert d[f"X[m{k}]"] == 0.0 and d[f"X[m{k + 1}]"] == xo
        assert d["varphi[m1-m3]"] == 0.0 and d["varphi[m5-m7]"] == 0.0  # varphi_13 = varphi_57
        assert d["varphi[m3-m5]"] == p35
        loop = d["varphi[m1-m3]"] + d["varphi[m3-m5]"] + d["varphi[m5-m7]"] - d["varphi[m1-m7]"]
        assert abs(wrapped(loop)) < 1e-12
        biases = [d[f"varphi[{k.i}-{k.j}]"] for k in c.graph.couplings]
        resolve_biases(c.graph.with_biases(biases), fill=False)


def test_snake_space_on_homogeneous_and_heterogeneous():
    for homogeneous in (False, True):
        c = cpg("yamor_snake", homogeneous)
        s = make_space("paper_snake", c)
        d = c.layout.to_dict(s.expand([0.59, 0.81]))
        lags = [d[f"varphi[m{k}-m{k + 1}]"] for k in range(1, 5)]
        assert lags == [0.81] * 4
        names = ["R"] if homogeneous else [f"R[m{k}]" for k in range(1, 6)]
        assert [d[n] for n in names] == [0.59] * len(names)
        omegas = ["omega"] if homogeneous else [f"omega[m{k}]" for k in range(1, 6)]
        assert all(d[n] == 0.6 * math.pi for n in omegas)


@pytest.mark.parametrize(
    ("space", "morphology", "homogeneous", "match"),
    [
        ("paper_tripod", "yamor_snake", False, "loop of 3 inner modules"),
        ("paper_quadruped", "yamor_tripod", False, "loop of 4 inner modules"),
        ("paper_tripod", "yamor_quadruped", False, "loop of 3 inner modules"),
        ("paper_snake", "yamor_tripod", False, "chain of coupled modules"),
        ("paper_tripod", "yamor_tripod", True, "heterogeneous CPG"),
        ("paper_tripod", "ybot", False, "loop of 3 inner modules"),
    ],
)
def test_space_that_does_not_fit_the_graph(space, morphology, homogeneous, match):
    with pytest.raises(SearchSpaceError, match=match):
        make_space(space, cpg(morphology, homogeneous))


def test_paper_space_on_another_controller():
    with pytest.raises(SearchSpaceError, match="for the CPG controller"):
        make_space("paper_snake", SinusoidalController(tuple(f"m{k}" for k in range(5))))


@settings(max_examples=60, deadline=None)
@given(data=st.data(), name=st.sampled_from(["paper_snake", "paper_tripod", "paper_quadruped"]))
def test_expand_reduce_round_trip(data, name):
    s = paper_space(name)
    z = np.array(
        [
            data.draw(st.floats(lo, hi, allow_nan=False))
            for lo, hi in zip(s.lower, s.upper, strict=True)
        ]
    )
    full = s.expand(z)
    assert np.array_equal(s.reduce(full), z)
    assert np.array_equal(s.expand(s.reduce(full)), full)
    batch = np.vstack([z, z[::-1].clip(s.lower, s.upper)])
    assert np.array_equal(s.reduce(s.expand(batch)), batch)


def test_reduce_refuses_a_vector_outside_the_space(controllers):
    c = controllers["yamor_tripod"]
    s = make_space("paper_tripod", c)
    full = s.expand(s.start)
    full[c.layout.index("varphi[m3-m4]")] += 0.1  # breaks varphi_12 = varphi_34
    with pytest.raises(SearchSpaceError, match=r"varphi\[m3-m4\]|varphi\[m1-m2\]"):
        s.reduce(full)
    full = s.expand(s.start)
    full[c.layout.index("varphi[m1-m5]")] += 0.1  # opens the loop
    with pytest.raises(SearchSpaceError, match=r"varphi\[m1-m5\]"):
        s.reduce(full)
    assert s.reduce(full, check=False).shape == (6,)


def test_expand_errors_name_the_coordinate(controllers):
    s = make_space("paper_tripod", controllers["yamor_tripod"])
    with pytest.raises(SearchSpaceError, match="takes 6 values"):
        s.expand([0.1] * 5)
    with pytest.raises(SearchSpaceError, match=r"R_i = \[1.0\] outside \[0, 0.785398\]"):
        s.expand([1.0, 0.1, 0.1, 0.1, 0.1, 0.1])
    with pytest.raises(SearchSpaceError, match="non-finite"):
        s.expand([math.nan, 0.1, 0.1, 0.1, 0.1, 0.1])


def test_spaces_pickle_and_compare(controllers):
    s = make_space("paper_quadruped", controllers["yamor_quadruped"])
    t = pickle.loads(pickle.dumps(s))
    assert t == s and hash(t) == hash(s) and t.picks == s.picks
    assert np.array_equal(t.expand(t.start), s.expand(s.start))


def test_cpg_network_parameters_match_an_independent_network(controllers):
    c = controllers["yamor_tripod"]
    s = make_space("paper_tripod", c)
    z = np.array([0.3, 1.1, 0.7, 2.0, 4.0, 5.5])
    d = c.layout.to_dict(s.expand(z))
    p = cpg_network_parameters(c, s.expand(z))
    net = CpgNetwork(c.graph)
    nodes = c.graph.nodes
    want = net.parameters(
        omega=[d[f"omega[{n}]"] for n in nodes],
        amplitude=[d[f"R[{n}]"] for n in nodes],
        offset=[d[f"X[{n}]"] for n in nodes],
        a_r=20.0,
        a_x=20.0,
        weight=5.0,
        biases=[d[f"varphi[{k.i}-{k.j}]"] for k in c.graph.couplings],
    )
    assert np.allclose(p, want, rtol=0, atol=1e-15)
    net.check_parameters(p)
    with pytest.raises(SearchSpaceError, match="needs a CpgController"):
        cpg_network_parameters(SinusoidalController(("a", "b")), np.zeros(7))


def test_registry_is_extensible(controllers):
    def only_r(controller):
        return make_space("paper_snake", controller)

    SPACES.register("test_only_r", only_r)
    try:
        assert make_space("test_only_r", controllers["yamor_snake"]).size == 2
    finally:
        SPACES.unregister("test_only_r")
