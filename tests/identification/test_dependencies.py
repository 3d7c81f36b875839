import ast
import importlib
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

import identification

SUBPACKAGES = ("calibration", "noise", "kalman", "servo", "io")
# every name identification exported flat in 0.2 (besides its exceptions)
OLD_FLAT_NAMES = (
    "Calibration",
    "CalibrationConfig",
    "CalibrationResiduals",
    "ConsistencyTest",
    "CpgDynamicsReport",
    "DegreeSelection",
    "FilterResult",
    "HeteroscedasticityTest",
    "MonotonicityReport",
    "PolynomialMap",
    "PotentiometerNoise",
    "ProcessModel",
    "ScaledLeastSquares",
    "ServoFit",
    "ServoModel",
    "ServoResponse",
    "SineMotion",
    "SmootherResult",
    "Split",
    "SweepData",
    "SynthSweepConfig",
    "TraceData",
    "TraceFilterConfig",
    "TraceFilterResult",
    "TuningResult",
    "analyse_cpg_amplitude",
    "breusch_pagan_test",
    "calibration_residuals",
    "chi2_band",
    "chi2_quantile",
    "constant_acceleration_model",
    "constant_velocity_model",
    "cpg_amplitude_step",
    "cpg_amplitude_system",
    "cpg_settling_time",
    "dominant_frequency",
    "filter_trace",
    "fit_calibration",
    "fit_noise_model",
    "fit_polynomial",
    "fit_servo_model",
    "innovation_log_likelihood",
    "make_filter",
    "nees",
    "nees_test",
    "nis_test",
    "read_sweeps_csv",
    "read_trace_csv",
    "residual_sd_by_position",
    "rts_smooth",
    "run_filter",
    "scaled_cost",
    "select_degree",
    "sinusoidal_model",
    "sinusoidal_offset_model",
    "synthesize_sweeps",
    "synthesize_trace",
    "train_test_split",
    "tune_noise",
    "van_loan",
    "write_sweeps_csv",
    "write_table_csv",
    "write_trace_csv",
)

FORBIDDEN = {"oscillators", "multibody", "cosim", "hardware"}


def test_identification_imports_no_other_project_package():
    root = Path(identification.__file__).parent
    offenders = []
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] in FORBIDDEN]
    assert offenders == []


def test_public_api_sorted_and_importable():
    names = identification.__all__
    assert names == sorted(names)
    for name in names:
        assert getattr(identification, name) is not None


@pytest.mark.parametrize("sub", SUBPACKAGES)
def test_subpackages_declare_their_api(sub):
    mod = importlib.import_module(f"identification.{sub}")
    assert mod.__doc__ and mod.__all__ == sorted(mod.__all__)
    for name in mod.__all__:
        assert getattr(mod, name).__module__.startswith(f"identification.{sub}.")


def test_every_old_flat_name_still_works_with_a_deprecation_warning():
    homes = {}
    for sub in SUBPACKAGES:
        mod = importlib.import_module(f"identification.{sub}")
        homes.update({name: (f"identification.{sub}", getattr(mod, name)) for name in mod.__all__})
    for name in OLD_FLAT_NAMES:
        with pytest.warns(DeprecationWarning, match=f"identification.{name} is deprecated") as rec:
            value = getattr(identification, name)
        if name in homes:
            assert value is homes[name][1] and homes[name][0] in str(rec[0].message)
        else:  # the CPG amplitude dynamics moved to oscillators.analysis
            assert value is getattr(importlib.import_module("oscillators.analysis"), name)
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        identification.nonsense  # noqa: B018


def test_new_paths_import_without_warnings():
    code = (
        "import warnings; warnings.simplefilter('error');"
        "import identification, identification.calibration, identification.kalman;"
        "from identification import IdentificationError, calibrate, filter, synth;"
        "from identification.io import SweepData; import hardware.board, hardware.sweeps"
    )
    env_path = str(Path(__file__).resolve().parents[2])
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True,
        env={"PYTHONPATH": env_path, "PATH": ""}, check=False,
    )
    assert done.returncode == 0, done.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        from identification.calibration import Calibration  # noqa: F401
