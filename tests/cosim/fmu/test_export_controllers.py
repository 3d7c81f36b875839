"""Every controller family exported as FMI 2.0 and 3.0 FMUs: FMPy validates and simulates them.

Reference: the controller's own compiled runner (:meth:`Controller.make_instance`), stepped
with the same measured positions. Tolerance 1e-9 rad: the FMU computes time as ``k dt`` in
double, the runner as integer nanoseconds times 1e-9 (a few ulp of difference in ``t``).
"""

import math

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from cosim.fmu import FmuComponent, controller_model, export_fmu
from oscillators import chain
from oscillators.controllers import (
    CpgController,
    FeatureWaveformController,
    FourierController,
    InverseSinusoidalController,
    NeuralOscillatorController,
    ServoLimits,
    SinusoidalController,
    WalkingController,
)

DT, STEPS, TOL = 0.01, 200, 1e-9

FAMILIES = {
    "sinusoidal": lambda: SinusoidalController(3),
    "ffc": lambda: FourierController(3, harmonics=1),
    "tfc": lambda: FourierController(2, harmonics=2),
    "neural": lambda: NeuralOscillatorController(2),
    "invsin": lambda: InverseSinusoidalController(2),
    "waveform": lambda: FeatureWaveformController(2),
    "cpg": lambda: CpgController(chain(3, 5.0, 2 * math.pi / 3)),
    "walking": lambda: WalkingController(),  # the HOAP-3 waveform controller, 10 joints
}


def _params(c, seed=3):
    """Random parameters inside the bounds (defaults where a bound is infinite)."""
    rng = np.random.default_rng(seed)
    lo, hi = c.layout.lower, c.layout.upper
    p = c.layout.defaults().copy()
    ok = np.isfinite(lo) & np.isfinite(hi)
    p[ok] = lo[ok] + (hi[ok] - lo[ok]) * rng.uniform(0.2, 0.8, ok.sum())
    return p


def _measured(n, t):
    return np.column_stack([0.4 * np.sin(3 * t + i) for i in range(n)])


def _reference(c, p, limits, meas):
    inst = c.make_instance(p, limits)
    out = [inst.command]
    for k in range(STEPS):
        out.append(inst.step(DT, meas[k]).copy())
    return np.array(out)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    cache = {}

    def get(family, version):
        if (family, version) not in cache:
            c = FAMILIES[family]()
            p = _params(c)
            limits = ServoLimits(max_rate=6.0) if family == "sinusoidal" else ServoLimits()
            model = controller_model(c, p, limits, dt=DT, identifier=f"{family}_ctl")
            path = tmp_path_factory.mktemp("ctl") / f"{family}_{version[0]}.fmu"
            cache[family, version] = (c, p, limits, export_fmu(model, path, fmi_version=version))
        return cache[family, version]

    return get


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("family", list(FAMILIES))
def test_exported_controller_validates_and_fmpy_simulates_it(exported, family, version):
    c, p, limits, path = exported(family, version)
    assert validate_fmu(str(path)) == []
    assert fmpy.read_model_description(str(path)).fmiVersion == version
    n = c.n_modules
    t = np.arange(STEPS + 1) * DT
    meas = _measured(n, t) if c.closed_loop else np.zeros((STEPS + 1, n))
    kw = {}
    if c.closed_loop:
        if version == "3.0":  # one array input y
            sig = np.zeros(STEPS + 1, dtype=[("time", float), ("y", float, (n,))])
            sig["y"] = meas
        else:
            names = [f"y[{i}]" for i in range(n)]
            sig = np.zeros(STEPS + 1, dtype=[("time", float)] + [(m, float) for m in names])
            for i, m in enumerate(names):
                sig[m] = meas[:, i]
        sig["time"] = t
        kw["input"] = sig
    res = fmpy.simulate_fmu(
        str(path), stop_time=STEPS * DT, output_interval=DT, fmi_type="CoSimulation", **kw
    )
    np.testing.assert_allclose(res["time"], t, atol=1e-9)
    if version == "3.0":
        theta = np.asarray(res["theta"]).reshape(STEPS + 1, n)
    else:
        theta = np.column_stack([res[f"theta[{i}]"] for i in range(n)])
    ref = _reference(c, p, limits, meas)
    assert np.ptp(ref) > 0.05  # the controller moves: the comparison means something
    np.testing.assert_allclose(theta, ref, rtol=0, atol=TOL)


@pytest.mark.parametrize("family", ["neural", "invsin"])
def test_closed_loop_fmi3_controller_through_the_importer(exported, family):
    """FMI 3.0 closed-loop controllers: the measured array input through FmuComponent."""
    c, p, limits, path = exported(family, "3.0")
    fmu = FmuComponent("ctl", path, step=DT)
    assert fmu.input_ports["y"].shape == c.n_modules
    meas = _measured(c.n_modules, np.arange(STEPS + 1) * DT)
    got = [fmu.y["theta"].copy()]
    for k in range(STEPS):
        fmu.u["y"][:] = meas[k]
        fmu.do_step(k * DT, DT)
        got.append(fmu.y["theta"].copy())
    fmu.close()
    np.testing.assert_allclose(np.array(got), _reference(c, p, limits, meas), rtol=0, atol=TOL)


def test_exported_controller_parameters_are_tunable_by_name(exported):
    c, p, limits, path = exported("sinusoidal", "2.0")
    res = fmpy.simulate_fmu(
        str(path), stop_time=1.0, output_interval=DT, fmi_type="CoSimulation",
        start_values={"A[1]": 0.1, "upper[2]": 0.2},
    )  # fmt: skip
    p2 = p.copy()
    p2[c.layout.index("A[1]")] = 0.1
    lim = ServoLimits(upper=(math.pi / 2, math.pi / 2, 0.2), max_rate=6.0)
    inst = c.make_instance(p2, lim)
    ref = np.array([inst.command] + [inst.step(DT).copy() for _ in range(100)])
    got = np.column_stack([res[f"theta[{i}]"] for i in range(3)])
    np.testing.assert_allclose(got, ref, rtol=0, atol=TOL)
    assert got[:, 2].max() <= 0.2 + 1e-15
    md = fmpy.read_model_description(str(path))
    a1 = next(v for v in md.modelVariables if v.name == "A[1]")
    assert (float(a1.min), float(a1.max)) == (0.0, math.pi / 2)  # the spec's bounds


def test_fmi3_export_rebuilds_from_its_sources_with_fmpy(exported, tmp_path):
    import shutil
    import zipfile

    from fmpy.build import build_platform_binary

    c, p, limits, path = exported("waveform", "3.0")
    unz = tmp_path / "unz"
    with zipfile.ZipFile(path) as z:
        z.extractall(unz)
    (unz / "binaries" / "x86_64-linux" / "waveform_ctl.so").unlink()
    (tmp_path / "build").mkdir()
    build_platform_binary(unz.resolve(), build_dir=(tmp_path / "build").resolve())
    rebuilt = tmp_path / "rebuilt.fmu"
    shutil.make_archive(str(rebuilt.with_suffix("")), "zip", unz)
    rebuilt.with_suffix(".zip").rename(rebuilt)
    a, b = FmuComponent("a", rebuilt), FmuComponent("b", path)
    for k in range(50):
        a.do_step(k * DT, DT)
        b.do_step(k * DT, DT)
    np.testing.assert_allclose(a.y["theta"], b.y["theta"], rtol=0, atol=1e-12)
    a.close()
    b.close()
