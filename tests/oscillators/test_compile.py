import time

import casadi as ca
import numpy as np
import pytest

from oscillators import (
    BufferedCall,
    CompilationError,
    CompileOptions,
    CompilerNotFoundError,
    CpgNetwork,
    chain,
    compile_function,
    compile_loop,
    ring,
)
from oscillators.integrate import discrete_step

VM = CompileOptions(compiler="/nonexistent/cc", fallback="vm")


def _cpg_step(n=5):
    net = CpgNetwork(chain(n, 5.0, 2 * np.pi / n))
    step, out = discrete_step(net.ode, "euler"), net.output_function()
    x, p, dt = ca.SX.sym("x", step.size1_in(0)), ca.SX.sym("p", step.size1_in(1)), ca.SX.sym("dt")
    xn = step(x, p, dt)
    return net, ca.Function("one", [x, p, dt], [xn, out(xn)])


def test_compiled_equals_symbolic(tmp_path):
    net, one = _cpg_step()
    f = compile_loop(one, 50, "cpg_blk50", options=VM)  # symbolic mapaccum, not compiled
    g = compile_loop(one, 50, "cpg_blk50", options=CompileOptions(cache=tmp_path))
    h = compile_function(one, CompileOptions(cache=tmp_path))
    assert not f.is_a("External") and g.is_a("External") and h.is_a("External")
    rng = np.random.default_rng(3)
    for _ in range(3):
        x0, p = net.random_state(rng), net.parameters(amplitude=rng.uniform(0, 1, 5))
        for a, b in zip(f(x0, p, 0.01), g(x0, p, 0.01), strict=True):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=0, atol=1e-12)
        for a, b in zip(one(x0, p, 0.01), h(x0, p, 0.01), strict=True):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=0, atol=1e-12)


def test_loop_with_per_step_inputs_matches_a_python_loop(tmp_path):
    x, u, c = ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("c", 2)
    one = ca.Function("lag", [x, c, u], [c[0] * x + u * c[1], ca.sin(x), x[0] * u])
    n = 7
    us = np.linspace(-1.0, 2.0, n)
    x0, cv = np.array([0.3, -0.2]), np.array([0.9, 0.5])
    for opts in (VM, CompileOptions(cache=tmp_path)):
        f = compile_loop(one, n, "lag_loop", per_step=(2,), options=opts)
        x_end, y1, y2 = (np.asarray(v) for v in f(x0, cv, us.reshape(1, n)))
        xk, ref1, ref2 = x0.copy(), [], []
        for k in range(n):
            xn, a, b = (np.asarray(v).ravel() for v in one(xk, cv, us[k]))
            ref1.append(a)
            ref2.append(b)
            xk = xn
        np.testing.assert_allclose(x_end.ravel(), xk, atol=1e-14)
        np.testing.assert_allclose(y1, np.array(ref1).T, atol=1e-14)
        np.testing.assert_allclose(y2, np.array(ref2).T, atol=1e-14)
    with pytest.raises(CompilationError, match="per-step"):
        compile_loop(one, n, "bad", per_step=(0,), options=VM)


def test_mapped_and_flat_expressions_agree(tmp_path):
    g = ring(7)
    flat, looped = CpgNetwork(g, flat=True), CpgNetwork(g, flat=False)
    rng = np.random.default_rng(0)
    x, p = flat.random_state(rng), flat.parameters(amplitude=0.3)
    np.testing.assert_allclose(flat.ode(x, p), looped.ode(x, p), atol=1e-13)
    assert flat.ode.is_a("SXFunction") and not looped.ode.is_a("SXFunction")


def test_cache_hit_reuses_library(tmp_path):
    x = ca.SX.sym("x", 2)
    f = ca.Function("cache_probe", [x], [ca.sin(x)])
    opts = CompileOptions(cache=tmp_path)
    compile_function(f, opts)
    libs = list(tmp_path.glob("cache_probe_*.so"))
    assert len(libs) == 1
    mtime = libs[0].stat().st_mtime_ns
    t0 = time.perf_counter()
    compile_function(f, opts)
    assert time.perf_counter() - t0 < 1.0  # loads, does not rebuild (generous bound)
    assert libs[0].stat().st_mtime_ns == mtime
    g = ca.Function("cache_probe", [x], [ca.cos(x)])  # same name, new expression
    compile_function(g, opts)
    assert len(list(tmp_path.glob("cache_probe_*.so"))) == 2


def test_missing_compiler_is_a_clear_error_and_vm_fallback_is_opt_in(tmp_path):
    x = ca.SX.sym("x")
    f = ca.Function("nocc", [x], [2 * x])
    opts = CompileOptions(compiler="no-such-compiler-xyz", cache=tmp_path)
    with pytest.raises(CompilerNotFoundError, match="fallback='vm'"):
        compile_function(f, opts)
    vm = compile_function(f, CompileOptions(compiler="no-such-compiler-xyz", fallback="vm"))
    assert float(vm(3.0)) == 6.0
    with pytest.raises(ValueError, match="fallback"):
        CompileOptions(fallback="maybe")


def test_buffered_call_matches_plain_call(tmp_path):
    net, one = _cpg_step(3)
    g = compile_loop(one, 50, "cpg3_blk50", options=CompileOptions(cache=tmp_path))
    b = BufferedCall(g)
    x0, p = net.random_state(np.random.default_rng(1)), net.parameters()
    b.inputs[0][:] = x0
    b.inputs[1][:] = p
    b.inputs[2][0] = 0.01
    b()
    xe, y = g(x0, p, 0.01)
    np.testing.assert_allclose(b.outputs[0], np.asarray(xe).ravel(), atol=0)
    np.testing.assert_allclose(b.outputs[1], np.asarray(y).ravel(order="F"), atol=0)
