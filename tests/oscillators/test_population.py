"""The population kernel: every operation against CasADi's own compiled C, thread splits,
block padding and bad input."""

import casadi as ca
import numpy as np
import pytest

from oscillators import CompilationError, ParameterError, compile_function
from oscillators.population import PopulationKernel, PopulationOptions


def _all_ops():
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    p = ca.vertcat(a, b)
    pos = ca.fabs(a) + 0.5
    unit = ca.sin(a) * 0.9
    ex = [
        a + b, a - b, a * b, a / b, -a, 2 * a, a**2, 1 / b, ca.sqrt(pos), ca.fabs(a),
        ca.floor(a), ca.ceil(a), ca.copysign(a, b), ca.fmin(a, b), ca.fmax(a, b), a < b,
        a <= b, a == b, a != b, ca.logic_not(a > 0), ca.logic_and(a > 0, b > 0),
        ca.logic_or(a > 0, b > 0), ca.if_else(a < b, a, b), ca.sign(a), pos**b, pos**2.5,
        ca.fmod(a, b), ca.atan2(a, b), ca.hypot(a, b), ca.sin(a), ca.cos(a), ca.tan(unit),
        ca.exp(unit), ca.log(pos), ca.asin(unit), ca.acos(unit), ca.atan(a), ca.sinh(unit),
        ca.cosh(unit), ca.tanh(a), ca.asinh(a), ca.acosh(pos + 1), ca.atanh(unit), ca.erf(a),
        ca.log1p(pos), ca.expm1(unit),
    ]  # fmt: skip
    none = ca.SX.sym("none", 0)
    return ca.Function("allops", [none, p], [none, ca.vertcat(*ex)])


def _inputs(m, seed=0):
    rng = np.random.default_rng(seed)
    v = rng.normal(0, 2, (m, 2))
    v[:5] = [[0.0, 1.0], [1.0, 1.0], [-2.0, -2.0], [2.5, -0.5], [-0.0, 3.0]]
    return v


def test_libm_kernel_equals_casadi_compiled_for_every_operation():
    f = _all_ops()
    kern = PopulationKernel(f, "t_allops_libm", ("member",), PopulationOptions(math="libm"))
    v = _inputs(203)
    _, (y,) = kern.run(np.zeros((203, 0)), [v], 1)
    ref_f = compile_function(ca.Function("allops_ref", f.sx_in()[1:], [f(*f.sx_in())[1]]))
    ref = np.asarray(ref_f(v.T)).T
    np.testing.assert_array_equal(y[:, 0, :], ref)


@pytest.mark.parametrize("math", ["simd", "own"])
def test_vector_math_kernels_stay_close_to_casadi(math):
    f = _all_ops()
    kern = PopulationKernel(f, f"t_allops_{math}", ("member",), PopulationOptions(math=math))
    v = _inputs(64, seed=1)
    _, (y,) = kern.run(np.zeros((64, 0)), [v], 1)
    ref_f = compile_function(ca.Function("allops_ref", f.sx_in()[1:], [f(*f.sx_in())[1]]))
    ref = np.asarray(ref_f(v.T)).T
    np.testing.assert_allclose(y[:, 0, :], ref, rtol=1e-15, atol=1e-15)


def _stateful():
    """A chaotic map (any difference in arithmetic would grow to O(1) in 300 steps)."""
    x = ca.SX.sym("x", 2)
    c, k, h = ca.SX.sym("c", 2), ca.SX.sym("k"), ca.SX.sym("h")
    xn = ca.vertcat(ca.sin(3.9 * x[0] + c[0] * x[1]) + h * k, ca.cos(x[1] - c[1] * x[0]))
    return ca.Function("chaos", [x, c, k, h], [xn, x[0] + x[1], xn * 2])


@pytest.mark.parametrize("math", ["simd", "libm"])
def test_thread_split_gives_identical_results(math):
    kern = PopulationKernel(
        _stateful(), f"t_chaos_{math}", ("member", "step", "shared"), PopulationOptions(math=math)
    )
    m = 101  # not a multiple of the block: the last block is padded
    rng = np.random.default_rng(3)
    x0, c = rng.uniform(-1, 1, (m, 2)), rng.uniform(0.5, 2, (m, 2))
    runs = [kern.run(x0, [c, None, [1e-3]], 300, threads=t) for t in (1, 2, 3)]
    for x_end, ys in runs[1:]:
        np.testing.assert_array_equal(x_end, runs[0][0])
        for a, b in zip(ys, runs[0][1], strict=True):
            np.testing.assert_array_equal(a, b)
    # the member's result does not depend on which other members share its block
    x_end_one, _ = kern.run(x0[40:41], [c[40:41], None, [1e-3]], 300)
    np.testing.assert_array_equal(x_end_one[0], runs[0][0][40])


def test_step_input_counts_from_k0_and_outputs_are_member_major():
    kern = PopulationKernel(_stateful(), "t_chaos_k0", ("member", "step", "shared"))
    rng = np.random.default_rng(4)
    x0, c = rng.uniform(-1, 1, (5, 2)), rng.uniform(0.5, 2, (5, 2))
    x_a, (s_a, y_a) = kern.run(x0, [c, None, [0.01]], 7)
    x_b, (s_b, y_b) = kern.run(x_a, [c, None, [0.01]], 5, k0=7)
    x_all, (s_all, _) = kern.run(x0, [c, None, [0.01]], 12, outputs=(True, False))
    np.testing.assert_array_equal(x_b, x_all)
    np.testing.assert_array_equal(np.concatenate([s_a, s_b], axis=1), s_all)
    assert s_all.shape == (5, 12, 1) and y_a.shape == (5, 7, 2)
    np.testing.assert_array_equal(s_all[:, 0, 0], x0.sum(axis=1))  # y_k is f(x_k)


def test_bad_input_is_rejected_before_work():
    kern = PopulationKernel(_stateful(), "t_chaos_bad", ("member", "step", "shared"))
    with pytest.raises(ParameterError, match=r"initial states must have shape \(M, 2\)"):
        kern.run(np.zeros((3, 3)), [np.zeros((3, 2)), None, [0.0]], 1)
    with pytest.raises(ParameterError, match=r"must have shape \(3, 2\)"):
        kern.run(np.zeros((3, 2)), [np.zeros((2, 2)), None, [0.0]], 1)
    with pytest.raises(ParameterError, match="n_steps"):
        kern.run(np.zeros((3, 2)), [np.zeros((3, 2)), None, [0.0]], -1)
    with pytest.raises(CompilationError, match="one kind"):
        PopulationKernel(_stateful(), "t_bad_kinds", ("member", "shared"))
    with pytest.raises(ParameterError, match="math"):
        PopulationOptions(math="fast")
    with pytest.raises(ParameterError, match="block"):
        PopulationOptions(block=12)


def test_unsupported_operation_names_the_instruction():
    x = ca.SX.sym("x")
    none = ca.SX.sym("none", 0)
    f = ca.Function("erfinv_f", [none, x], [none, ca.erfinv(x)])
    with pytest.raises(CompilationError, match="has no population code"):
        PopulationKernel(f, "t_erfinv", ("member",))
