import warnings

import control
import numpy as np
import pytest

import identification
from oscillators.analysis import (
    analyse_cpg_amplitude,
    cpg_amplitude_step,
    cpg_amplitude_system,
    cpg_settling_time,
)
from oscillators.errors import ParameterError


def test_cpg_amplitude_dynamics_against_closed_form():
    a = 20.0
    sys = cpg_amplitude_system(a)
    np.testing.assert_allclose(control.poles(sys), [-a / 2, -a / 2], atol=1e-6)
    t = np.linspace(0.0, 1.0, 501)
    response = control.step_response(sys, T=t)
    np.testing.assert_allclose(response.outputs, cpg_amplitude_step(a, t), atol=1e-9)
    report = analyse_cpg_amplitude(a)
    assert report.dc_gain == pytest.approx(1.0)
    assert report.overshoot_pct == pytest.approx(0.0, abs=1e-9)
    assert report.settling_time_s == pytest.approx(report.settling_time_analytic_s, abs=1e-3)
    # (1 + x) e^-x = 0.02 at x = 5.8339: t = 2 x / a
    assert cpg_settling_time(a) == pytest.approx(2 * 5.833922 / a, rel=1e-6)
    # |G(j w)| = 1 / (1 + (2 w / a)^2); python-control takes -3 dB as 10^(-3/20)
    assert report.bandwidth_rad_s == pytest.approx(a / 2 * np.sqrt(10**0.15 - 1), rel=1e-4)


def test_validation():
    with pytest.raises(ParameterError, match="must be > 0"):
        cpg_amplitude_system(0.0)
    with pytest.raises(ParameterError, match="tolerance"):
        cpg_settling_time(20.0, tolerance=1.5)


def test_deprecated_alias_in_identification_is_the_same_function():
    with pytest.warns(DeprecationWarning, match="import it from oscillators.analysis"):
        alias = identification.analyse_cpg_amplitude
    assert alias is analyse_cpg_amplitude
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        from oscillators.analysis import CpgDynamicsReport  # noqa: F401  (no warning here)
