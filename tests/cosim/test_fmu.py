import shutil
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from cosim import CpgModule, FmuError, LinkSettings, Master, check_component, distributed_cpg
from cosim.fmu import FmuComponent, cpg_module_model, cpg_network_model, export_fmu
from oscillators import CpgNetwork, chain

TWO_PI = 2 * np.pi


@pytest.fixture(scope="module")
def chain5():
    net = CpgNetwork(chain(5, 5.0, TWO_PI / 5))
    p = net.parameters(amplitude=[0.3, 0.4, 0.5, 0.6, 0.7])
    x0 = net.random_state(np.random.default_rng(2))
    return net, p, x0


@pytest.fixture(scope="module")
def network_fmu(tmp_path_factory, chain5):
    net, p, x0 = chain5
    path = tmp_path_factory.mktemp("fmu") / "cpg_chain5.fmu"
    return export_fmu(cpg_network_model("cpg_chain5", net, p, x0), path)


def test_exported_controller_fmu_validates_and_fmpy_simulates_it(network_fmu, chain5):
    net, p, x0 = chain5
    assert validate_fmu(str(network_fmu)) == []
    res = fmpy.simulate_fmu(
        str(network_fmu), stop_time=10.0, output_interval=0.01, fmi_type="CoSimulation"
    )
    theta = np.column_stack([res[f"theta[{i}]"] for i in range(5)])
    ref = net.simulator(dt=0.01).run(x0, p, 1000).y
    np.testing.assert_allclose(res["time"], np.arange(1001) * 0.01, atol=1e-9)
    np.testing.assert_allclose(theta, ref, atol=1e-12)


def test_fmu_parameters_are_exposed(network_fmu, chain5):
    net, p, x0 = chain5
    res = fmpy.simulate_fmu(
        str(network_fmu),
        stop_time=5.0,
        output_interval=0.01,
        fmi_type="CoSimulation",
        start_values={"omega_m2": 3.0, "R_m0": 0.9, "w_m1_m2": 1.0},
    )
    p2 = p.copy()
    p2[2] = 3.0
    p2[5] = 0.9
    directed = net.graph.directed()
    p2[3 * 5 + 2 + [k for k, d in enumerate(directed) if d[:2] == (1, 2)][0]] = 1.0
    ref = net.simulator(dt=0.01).run(x0, p2, 500).y
    np.testing.assert_allclose(
        np.column_stack([res[f"theta[{i}]"] for i in range(5)]), ref, atol=1e-12
    )


@pytest.fixture(scope="module")
def module_fmus(tmp_path_factory, chain5):
    net, p, x0 = chain5
    d = distributed_cpg(net, p, x0)
    folder = tmp_path_factory.mktemp("modules")
    out = {}
    for m in d.modules:
        nbrs = [
            (n, m._p[5 + 2 * m.k + i], m._p[5 + 3 * m.k + i]) for i, n in enumerate(m.neighbours)
        ]
        model = cpg_module_model(f"cpg_{m.name}", nbrs, *m._p[:5], x0=m.x0, dt=0.01)
        out[m.name] = export_fmu(model, folder / f"{m.name}.fmu")
    return out


def test_imported_fmu_follows_the_component_contract(module_fmus):
    c = FmuComponent("m2", module_fmus["m2"])
    assert c.supports_state
    assert c.input_ports["from_m1"].shape == 2 and c.input_ports["from_m1"].unit == "rad"
    check_component(c, n_steps=6)
    c.close()


def test_distributed_cpg_of_fmus_equals_native_modules(module_fmus, chain5):
    net, p, x0 = chain5
    link = LinkSettings(period="50ms", delay="30ms", policy="hold")

    def run(use_fmu):
        d = distributed_cpg(net, p, x0, link=link)
        m = Master(tick="10ms")
        if use_fmu:
            comps = [FmuComponent(k, module_fmus[k], step=0.01) for k in d.names]
            m.add(*comps)
            for s, t, ls in d.links:
                m.connect(s, t, ls)
        else:
            d.add_to(m)
        m.record(*[f"{n}.theta" for n in d.names])
        res = m.run("5s")
        m.close()
        return np.column_stack([res[f"{n}.theta"][1][:, 0] for n in d.names])

    np.testing.assert_allclose(run(True), run(False), atol=1e-12)


def test_fmu_rebuilt_from_its_sources_with_fmpy_tooling(module_fmus, tmp_path):
    from fmpy.build import build_platform_binary

    unz = tmp_path / "unz"
    with zipfile.ZipFile(module_fmus["m1"]) as z:
        z.extractall(unz)
    (unz / "binaries" / "linux64" / "cpg_m1.so").unlink()
    build = tmp_path / "build"
    build.mkdir()
    build_platform_binary(unz.resolve(), build_dir=build.resolve())
    rebuilt = tmp_path / "rebuilt.fmu"
    shutil.make_archive(str(rebuilt.with_suffix("")), "zip", unz)
    rebuilt.with_suffix(".zip").rename(rebuilt)
    a, b = FmuComponent("a", rebuilt), FmuComponent("b", module_fmus["m1"])
    rng = np.random.default_rng(0)
    for k in range(50):
        u0, u1 = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        for c in (a, b):
            c.u["from_m0"][:] = u0
            c.u["from_m2"][:] = u1
            c.do_step(k * 0.01, 0.01)
    np.testing.assert_allclose(a.y["theta"], b.y["theta"], atol=1e-12)
    a.close()
    b.close()


def test_fmu_errors_are_clear(module_fmus, tmp_path):
    c = FmuComponent("m0", module_fmus["m0"])
    with pytest.raises(FmuError, match="doStep failed"):
        c.do_step(0.0, 0.015)  # not a whole number of 10 ms internal steps
    c.close()
    with pytest.raises(FmuError, match="no variable"):
        FmuComponent("m0", module_fmus["m0"], parameters={"omgea": 1.0})
    with pytest.raises(FmuError, match="does not exist"):
        FmuComponent("x", tmp_path / "missing.fmu")


def test_fmu_parameter_change_while_running(module_fmus):
    c = FmuComponent("m0", module_fmus["m0"], parameters={"R": 0.3})
    ref = CpgModule(
        "r", [("m1", 5.0, TWO_PI / 5)], amplitude=0.3, x0=c.fmu.getReal([7, 8, 9, 10, 11])
    )
    for k in range(100):
        ref.do_step(k * 0.01, 0.01)
        c.do_step(k * 0.01, 0.01)
    np.testing.assert_allclose(c.y["theta"], ref.y["theta"], atol=1e-12)
    c.set_parameters({"R": 0.8})
    for k in range(100, 400):
        c.do_step(k * 0.01, 0.01)
    assert abs(c.y["pr"][1] - 0.8) < 1e-3  # r converged to the new R
    c.close()
