"""FMU import of every FMI 2.0 / 3.0 type and of array variables (test FMUs built here)."""

import fmpy
import fmpy.fmi3
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from cosim import FmuError, FunctionComponent, Master, Port
from cosim.fmu import FmuComponent

FMI3_DTYPES = {
    "f32": "float32", "f64": "float64", "i8": "int8", "u8": "uint8", "i16": "int16",
    "u16": "uint16", "i32": "int32", "u32": "uint32", "i64": "int64", "u64": "uint64",
    "b": "bool", "s": "str", "bin": "bytes", "e": "int64",
}  # fmt: skip


def test_test_fmus_are_valid(test_fmus):
    for path in test_fmus.values():
        assert validate_fmu(str(path)) == []


def test_fmi3_every_type_is_a_typed_port(test_fmus):
    c = FmuComponent("t", test_fmus["typed3"])
    assert c.step == pytest.approx(0.05)  # from fixedInternalStepSize (no default step size)
    for name, dtype in FMI3_DTYPES.items():
        assert c.input_ports[name].dtype == dtype and c.input_ports[name].shape == 1
        assert c.output_ports[f"{name}_out"].dtype == dtype
        assert c.u[name].dtype == (object if dtype in ("str", "bytes") else np.dtype(dtype))
    assert c.input_ports["f64"].unit == "rad"
    # arrays: fixed [3], structural [n] (n = 2 by default), fixed [2][2] Int32
    assert (c.input_ports["a"].shape, c.input_ports["v"].shape, c.input_ports["m"].shape) == (
        3,
        2,
        4,
    )
    assert c.output_ports["m_out"].dtype == "int32"
    assert c.u["bin"][0] == b"foo" and c.u["e"][0] == 1  # inputs start at their start values
    c.close()


def test_fmi3_values_of_every_type_pass_exactly(test_fmus):
    c = FmuComponent("t", test_fmus["typed3"], parameters={"gain": 3.0, "prefix": "P:"})
    vals = {
        "f32": np.float32(0.1), "f64": 0.25, "i8": -7, "u8": 254, "i16": -30000,
        "u16": 65534, "i32": -(2**31), "u32": 2**32 - 2, "i64": -(2**62), "u64": 2**64 - 2,
        "b": True, "s": "héllo", "bin": b"\x00\x01\xff", "e": 3,
    }  # fmt: skip
    for k, v in vals.items():
        c.u[k][0] = v
    c.u["a"][:] = [1.0, -2.0, 0.5]
    c.u["v"][:] = [1.5, 2.5]
    c.u["m"][:] = [1, 2, 3, 4]
    c.do_step(0.0, 0.05)
    y = c.y
    assert y["f32_out"][0] == np.float32(0.1) + np.float32(1)
    assert y["f64_out"][0] == 0.75
    ints = ("i8", "u8", "i16", "u16", "i32", "u32", "i64", "u64")
    assert [int(y[f"{k}_out"][0]) for k in ints] == [
        -6, 255, -29999, 65535, -(2**31) + 1, 2**32 - 1, -(2**62) + 1, 2**64 - 1
    ]  # fmt: skip
    assert y["b_out"][0] is np.False_ or y["b_out"][0] == False  # noqa: E712
    assert y["s_out"][0] == "P:héllo" and y["bin_out"][0] == b"\xff\x01\x00"
    assert y["e_out"][0] == 3
    np.testing.assert_array_equal(y["a_out"], [3.0, -6.0, 1.5])
    np.testing.assert_array_equal(y["v_out"], [1.5, 4.0])
    np.testing.assert_array_equal(y["m_out"], [1, 3, 2, 4])
    c.do_step(0.05, 0.05)
    assert y["steps"][0] == 2
    c.close()


def test_fmi3_structural_parameter_sizes_the_array_ports(test_fmus):
    c = FmuComponent("t", test_fmus["typed3"], parameters={"n": 5})
    assert c.input_ports["v"].shape == 5 and c.output_ports["v_out"].shape == 5
    c.u["v"][:] = [1, 2, 3, 4, 5]
    c.do_step(0.0, 0.05)
    np.testing.assert_array_equal(c.y["v_out"], [1, 3, 6, 10, 15])
    with pytest.raises(FmuError, match="'n' is a structural parameter"):
        c.set_parameters({"n": 3})
    with pytest.raises(FmuError, match=r"'prefix' is fixed, not tunable"):
        c.set_parameters({"prefix": "x"})
    c.reset()  # reset re-enters configuration mode with n = 5
    assert c.y["v_out"].shape == (5,) and c.u["v"].tolist() == [0.0] * 5
    c.do_step(0.0, 0.05)
    c.close()


def test_fmi3_state_save_and_restore_with_typed_values(test_fmus):
    c = FmuComponent("t", test_fmus["typed3"])
    c.u["s"][0] = "a"
    c.do_step(0.0, 0.05)
    snap = c.get_state()
    c.u["s"][0] = "b"
    c.do_step(0.05, 0.05)
    assert c.y["s_out"][0] == "got b" and c.y["steps"][0] == 2
    c.set_state(snap)
    assert c.y["s_out"][0] == "got a" and c.y["steps"][0] == 1
    c.close()


def test_fmi2_every_type_is_a_typed_port_and_passes(test_fmus):
    c = FmuComponent("t", test_fmus["typed2"], parameters={"offset": 5, "prefix": ">", "level": 2})
    dtypes = {k: p.dtype for k, p in c.input_ports.items()}
    assert dtypes == {"x": "float64", "v": "float64", "k": "int32", "b": "bool", "s": "str",
                      "e": "int32"}  # fmt: skip
    assert c.input_ports["v"].shape == 3 and c.output_ports["w"].shape == 3
    assert c.input_ports["v"].unit == "rad"
    c.u["x"][0], c.u["k"][0], c.u["b"][0], c.u["s"][0], c.u["e"][0] = 0.5, -3, False, "ü", 3
    c.u["v"][:] = [1.0, 2.0, 3.0]
    c.do_step(0.0, 0.1)
    assert c.y["y"][0] == 1.0 and c.y["k_out"][0] == 2 and c.y["b_out"][0]
    assert c.y["s_out"][0] == ">ü" and c.y["e_out"][0] == 3 and c.y["steps"][0] == 1
    np.testing.assert_array_equal(c.y["w"], [2.0, 4.0, 6.0])
    c.set_parameters({"gain": 4.0})
    c.do_step(0.1, 0.1)
    assert c.y["y"][0] == 2.0
    c.close()


def test_typed_ports_in_the_master(test_fmus):
    """An integer source feeds an Int32 and a Float32 input through links."""
    m = Master(tick="50ms")
    src = FunctionComponent(
        "src", 0.05, lambda t, dt, u: {"k": round((t + dt) * 100)}, outputs=[Port("k", 1)]
    )
    fmu = FmuComponent("t", test_fmus["typed3"])
    m.add(src, fmu)
    m.connect("src.k", "t.i32")
    m.allow_unconnected = True
    m.record("t.i32_out")
    t, y = m.run("0.5s")["t.i32_out"]
    m.close()
    assert y[:, 0].tolist()[1:] == [round(x * 100) + 1 - 5 for x in t[1:]]


@pytest.mark.parametrize(
    ("fmu", "params", "match"),
    [
        ("typed3", {"gain": "x"}, r"variable 'gain' \(Float64\) needs a number, got 'x'"),
        ("typed3", {"n": 2.5}, r"variable 'n' \(UInt64\) needs an integer, got 2.5"),
        ("typed3", {"n": -1}, r"'n' \(UInt64\) needs an integer in \[0, 18446744073709551615\]"),
        ("typed3", {"n": 0}, r"array variable 'v' has 0 elements"),
        ("typed3", {"level": 7}, r"'level' \(Enumeration\) needs one of the items 1 \(low\), 2"),
        ("typed3", {"prefix": 3}, r"variable 'prefix' \(String\) needs a string"),
        ("typed2", {"offset": 1.5}, r"variable 'offset' \(Integer\) needs an integer"),
        ("typed2", {"level": 0}, r"'level' \(Enumeration\) needs one of the items"),
        ("typed2", {"prefix": b"x"}, r"variable 'prefix' \(String\) needs a string"),
        ("typed2", {"y": 1.0}, r"variable 'y' has causality 'output'"),
        ("typed2", {"x": 1.0}, r"variable 'x' has causality 'input'.*write it to the input port"),
    ],
)
def test_bad_parameter_values_name_the_variable_and_type(test_fmus, fmu, params, match):
    with pytest.raises(FmuError, match=match):
        FmuComponent("t", test_fmus[fmu], parameters=params)


def test_failing_call_names_the_variable_and_the_fmu_log(test_fmus):
    c = FmuComponent("t", test_fmus["typed3"])
    c.u["e"][0] = 7  # not an item of the enumeration: the FMU refuses it
    with pytest.raises(
        FmuError, match=r"set input e \(Enumeration\) failed.*FMU log: .*items are 1\.\.3"
    ):
        c.do_step(0.0, 0.05)
    c.close()


def test_no_terminate_after_a_failed_construction(test_fmus, monkeypatch):
    calls = []
    orig = fmpy.fmi3.FMU3Slave.terminate
    monkeypatch.setattr(
        fmpy.fmi3.FMU3Slave, "terminate", lambda self: calls.append(1) or orig(self)
    )
    with pytest.raises(FmuError, match=r"set structural parameter n failed.*n must be in 1\.\.8"):
        FmuComponent("t", test_fmus["typed3"], parameters={"n": 99})
    assert calls == []
    c = FmuComponent("t", test_fmus["typed3"])
    c.close()
    assert calls == [1]  # an initialised instance is terminated


_HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="x" instantiationToken="{0}">
"""
_VARS = """  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    {}
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"""


@pytest.mark.parametrize(
    ("iface", "var", "match"),
    [
        (
            '<ModelExchange modelIdentifier="x"/>',
            "",
            r"FMU '.*me\.fmu' has no co-simulation .*model exchange only",
        ),
        (
            '<ScheduledExecution modelIdentifier="x"/>',
            "",
            r"FMU '.*se\.fmu' offers only scheduled execution",
        ),
        (
            '<CoSimulation modelIdentifier="x"/>',
            '<Clock name="tick" valueReference="1" causality="input" '
            'intervalVariability="constant" intervalDecimal="1"/>',
            r"FMU '.*clk\.fmu': variable 'tick' is a Clock; FMI 3.0 clocks .* not supported",
        ),
    ],
    ids=["model-exchange-only", "scheduled-execution-only", "clock"],
)
def test_unsupported_fmus_are_refused_with_the_reason(xml_fmu, iface, var, match):
    name = {"Mod": "me", "Sch": "se", "CoS": "clk"}[iface[1:4]]
    path = xml_fmu(name, _HEAD + "  " + iface + "\n" + _VARS.format(var))
    assert fmpy.read_model_description(str(path)) is not None  # a valid description
    with pytest.raises(FmuError, match=match):
        FmuComponent("x", path, step=0.1)


def test_fmi2_no_terminate_after_a_failed_initialisation(test_fmus, monkeypatch):
    import fmpy.fmi2

    calls = []
    orig = fmpy.fmi2.FMU2Slave.terminate
    monkeypatch.setattr(
        fmpy.fmi2.FMU2Slave, "terminate", lambda self: calls.append(1) or orig(self)
    )
    # a 300-character prefix passes the type check but the FMU refuses it (256 at most)
    with pytest.raises(FmuError, match=r"set parameter prefix failed.*FMU log: .*fmi2SetString"):
        FmuComponent("t", test_fmus["typed2"], parameters={"prefix": "x" * 300})
    assert calls == []
