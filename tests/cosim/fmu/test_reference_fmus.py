"""The Modelica Reference FMUs through FmuComponent, compared with FMPy's own simulation.

Third-party FMUs the project did not write. CI has no copy (no package ships them), so this
runs where ``COSIM_REFERENCE_FMUS`` names a folder holding the CMake builds ``<dir>/2/*.fmu``
and ``<dir>/3/*.fmu`` (see docs/notes/fmu-reference-fmus.md) and is skipped elsewhere.
"""

import os
from pathlib import Path

import fmpy
import numpy as np
import pytest

from cosim import FmuError
from cosim.fmu import FmuComponent

ROOT = os.environ.get("COSIM_REFERENCE_FMUS")
NAMES = ["BouncingBall", "Dahlquist", "Feedthrough", "Resource", "Stair", "VanDerPol"]
CASES = [("2", n) for n in NAMES] + [("3", n) for n in [*NAMES, "Roberts", "StateSpace"]]
NO_DEFAULT_STEP = {("2", "Feedthrough"), ("2", "Resource"), ("3", "Resource"),
                   ("3", "Roberts"), ("3", "StateSpace")}  # fmt: skip

pytestmark = pytest.mark.skipif(not ROOT, reason="COSIM_REFERENCE_FMUS not set")


def _path(version: str, name: str) -> Path:
    p = Path(ROOT or ".") / version / f"{name}.fmu"
    if not p.is_file():
        pytest.skip(f"{p} not built")
    return p


@pytest.mark.parametrize(("version", "name"), CASES, ids=[f"fmi{v}-{n}" for v, n in CASES])
def test_reference_fmu_loads_and_equals_fmpy(version, name):
    path = _path(version, name)
    c = FmuComponent(name, path, step=0.1 if (version, name) in NO_DEFAULT_STEP else None)
    n = 10
    for k in range(n):
        c.do_step(k * c.step, c.step)
    res = fmpy.simulate_fmu(
        str(path), start_time=0.0, stop_time=n * c.step, output_interval=c.step,
        step_size=c.step, fmi_type="CoSimulation",
    )  # fmt: skip
    compared = 0
    for port, y in c.y.items():
        if y.dtype != object and port in res.dtype.names:
            np.testing.assert_array_equal(np.ravel(res[port][-1]), y)
            compared += 1
    c.close()
    assert compared == len([y for y in c.y.values() if y.dtype != object])


def test_reference_clocks_fmu_is_refused_for_scheduled_execution():
    with pytest.raises(FmuError, match="offers only scheduled execution"):
        FmuComponent("clocks", _path("3", "Clocks"))
