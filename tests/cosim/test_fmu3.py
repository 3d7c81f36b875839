"""FMI 3.0 import: a hand-written co-simulation FMU (tests/cosim/fmi3_lag) built here with gcc."""

import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from cosim import FmuError, FunctionComponent, Master, Port, check_component
from cosim.fmu import FmuComponent, fmi_headers

SRC = Path(__file__).with_name("fmi3_lag")


@pytest.fixture(scope="module")
def lag_fmu(tmp_path_factory):
    if shutil.which("gcc") is None:
        pytest.skip("gcc not available")
    root = tmp_path_factory.mktemp("lag3")
    (root / "sources").mkdir()
    binaries = root / "binaries" / "x86_64-linux"
    binaries.mkdir(parents=True)
    shutil.copy(SRC / "lag3.c", root / "sources")
    shutil.copy(SRC / "modelDescription.xml", root)
    cmd = [
        "gcc",
        "-O2",
        "-shared",
        "-fPIC",
        "-I",
        str(fmi_headers()),
        str(root / "sources" / "lag3.c"),
        "-o",
        str(binaries / "lag3.so"),
        "-lm",
    ]
    subprocess.run(cmd, check=True, capture_output=True)
    fmu = root / "lag3.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        for f in sorted(root.rglob("*")):
            if f.is_file() and f != fmu:
                z.write(f, f.relative_to(root).as_posix())
    return fmu


def exact_lag(u: np.ndarray, tau: float, h: float, y0: float = 0.0) -> np.ndarray:
    """y_{k+1} = u_k + (y_k - u_k) exp(-h / tau), y_0 = y0."""
    y = [y0]
    for uk in u:
        y.append(uk + (y[-1] - uk) * np.exp(-h / tau))
    return np.array(y)


def test_fmi3_fmu_is_valid_and_follows_the_contract(lag_fmu):
    assert fmpy.read_model_description(str(lag_fmu)).fmiVersion == "3.0"
    assert validate_fmu(str(lag_fmu)) == []
    c = FmuComponent("lag", lag_fmu)
    assert c.version == "3.0" and c.supports_state and c.step == pytest.approx(0.01)
    assert c.input_ports["u"].unit == "rad" and c.output_ports["y"].shape == 1
    check_component(c, n_steps=6)
    c.close()


def test_fmi3_fmu_in_the_master_matches_the_exact_solution(lag_fmu):
    m = Master(tick="1ms")
    src = FunctionComponent(
        "src", 0.02, lambda t, dt, u: {"u": np.sin(3 * (t + dt))}, outputs=[Port("u", 1, "rad")]
    )
    m.add(src, FmuComponent("lag", lag_fmu, step=0.02, parameters={"tau": 0.25, "y0": 0.5}))
    m.connect("src.u", "lag.u")
    m.record("lag.y")
    t, y = m.run("2s")["lag.y"]
    m.close()
    u = np.concatenate([[0.0], np.sin(3 * t[1:-1])])  # the value read at each step start
    np.testing.assert_allclose(y[:, 0], exact_lag(u, 0.25, 0.02, 0.5), rtol=0, atol=1e-13)


def test_fmi3_parameter_errors_are_clear(lag_fmu):
    with pytest.raises(FmuError, match="no variable"):
        FmuComponent("lag", lag_fmu, parameters={"tua": 1.0})
    with pytest.raises(FmuError, match="exitInitializationMode failed"):
        FmuComponent("lag", lag_fmu, parameters={"tau": -1.0})
