"""FMI 2.0 Co-Simulation semantics, driven call by call through FMPy's FMU2Slave."""
import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from conftest import FAST, OUTPUTS, ROOT, assert_close_rel, run_fixed_steps

H = 0.01


def step_input(t):
    return {"collective_delta": 5.0 if t >= 0.3 - 1e-12 else 0.0}


def test_two_interleaved_instances_equal_each_alone(make_heli):
    sv_a = dict(FAST, initial_airspeed=40.0)
    sv_b = dict(FAST, initial_airspeed=60.0)
    n = 60

    a_alone = make_heli("a_alone").initialize(sv_a)
    _, ya = run_fixed_steps(a_alone, H, n, step_input)
    b_alone = make_heli("b_alone").initialize(sv_b)
    _, yb = run_fixed_steps(b_alone, H, n, step_input)

    a = make_heli("a").initialize(sv_a)
    b = make_heli("b").initialize(sv_b)
    ra, rb = [a.get()], [b.get()]
    for k in range(n):
        t = k * H
        for inst, rows in ((a, ra), (b, rb)):
            for name, val in step_input(t).items():
                inst.set(name, val)
            inst.step(H, t)
            rows.append(inst.get())
    # the two flight conditions really differ, so a shared state would show
    i_air = OUTPUTS.index("airspeed")
    assert abs(ya[0, i_air] - yb[0, i_air]) > 15.0
    assert np.array_equal(np.array(ra), ya), "instance A changed by the interleaved instance B"
    assert np.array_equal(np.array(rb), yb), "instance B changed by the interleaved instance A"


def test_get_set_fmu_state_rolls_back(make_heli):
    heli = make_heli().initialize(FAST)
    run_fixed_steps(heli, H, 20, lambda t: {"collective_delta": 5.0})
    state = heli.fmu.getFMUstate()
    t_s = heli.time
    _, first = run_fixed_steps(heli, H, 30, lambda t: {"collective_delta": 5.0})
    heli.fmu.setFMUstate(state)
    heli.time = t_s
    _, again = run_fixed_steps(heli, H, 30, lambda t: {"collective_delta": 5.0})
    heli.fmu.freeFMUstate(state)
    assert np.array_equal(first, again)
    assert np.ptp(first[:, OUTPUTS.index("vertical_speed")]) > 1e-3  # it moved


@pytest.mark.parametrize("n_before", [10, 25])
def test_serialized_state_resumes_in_another_process(make_heli, fmu_path, tmp_path, n_before):
    start = dict(FAST, initial_airspeed=45.0)
    heli = make_heli().initialize(start)
    run_fixed_steps(heli, H, n_before, lambda t: {"collective_delta": 5.0})
    state = heli.fmu.getFMUstate()
    blob = heli.fmu.serializeFMUstate(state)
    heli.fmu.freeFMUstate(state)
    assert len(blob) > 0
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(blob)
    t_s = heli.time
    n = 40
    _, here = run_fixed_steps(heli, H, n, lambda t: {"collective_delta": 5.0})

    out = tmp_path / "resumed.npy"
    arg = json.dumps(dict(start, _collective_delta=5.0))
    proc = subprocess.run(
        [sys.executable, str(ROOT / "pytests" / "resume_state.py"), fmu_path, str(state_file), arg,
         str(n), repr(H), repr(t_s), str(out)],
        capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    there = np.load(out)
    assert there.shape == here.shape
    assert np.ptp(here[:, OUTPUTS.index("vertical_speed")]) > 1e-3
    assert_close_rel(there, here, 1e-12, what="resumed in a new process")


def test_foreign_state_is_refused_or_continues_like_its_source(make_heli):
    """A state set into an instance initialized with other parameters must either be refused or
    make it continue exactly like the source (the state then carries the whole configuration)."""
    src = make_heli("src").initialize(dict(FAST, initial_airspeed=45.0))
    run_fixed_steps(src, H, 10, lambda t: {"collective_delta": 5.0})
    state = src.fmu.getFMUstate()
    blob = src.fmu.serializeFMUstate(state)
    src.fmu.freeFMUstate(state)
    t_s = src.time
    _, ref = run_fixed_steps(src, H, 20, lambda t: {"collective_delta": 5.0})

    dst = make_heli("dst").initialize(dict(FAST, Nr=FAST["Nr"] + 2, initial_airspeed=30.0))
    try:
        s = dst.fmu.deSerializeFMUstate(blob)
        dst.fmu.setFMUstate(s)
        dst.fmu.freeFMUstate(s)
    except FMICallException:
        return
    dst.time = t_s
    _, got = run_fixed_steps(dst, H, 20, lambda t: {"collective_delta": 5.0})
    assert_close_rel(got, ref, 1e-12, what="foreign state")


def last_message(heli):
    """(status, category, text) of the last message the instance logged."""
    assert heli.messages, "nothing was logged"
    return heli.messages[-1]


SHORT = "fmi2DeSerializeFMUstate: serialized FMU state of {} bytes is too short to be one"
CORRUPTED = "fmi2DeSerializeFMUstate: serialized FMU state is corrupted: its CRC-32 is "


@pytest.mark.parametrize("corrupt,why", [
    (lambda blob: blob[:0], SHORT.format(0)),
    (lambda blob: blob[:20], SHORT.format(20)),
    # truncated or changed: the checksum over the whole byte string (state.rs) refuses it
    (lambda blob: blob[:-8], CORRUPTED + "..."),
    (lambda blob: blob[:100] + bytes([blob[100] ^ 4]) + blob[101:], CORRUPTED + "..."),
    (lambda blob: b"not a serialized state" + blob[22:],
     "fmi2DeSerializeFMUstate: not a serialized HeliElastic FMU state (bad magic number)"),
])
def test_corrupt_serialized_state_is_refused(make_heli, corrupt, why):
    heli = make_heli().initialize(dict(FAST))
    state = heli.fmu.getFMUstate()
    blob = heli.fmu.serializeFMUstate(state)
    heli.fmu.freeFMUstate(state)
    with pytest.raises(FMICallException) as e:
        heli.fmu.deSerializeFMUstate(corrupt(blob))
    assert e.value.status == fmi2Error
    status, category, text = last_message(heli)
    assert (status, category) == (fmi2Error, "logStatusError"), heli.messages[-1]
    if why.endswith("..."):
        assert text.startswith(why[:-3]) and "(a changed, missing or added byte)" in text, text
    else:
        assert text == why


@pytest.mark.parametrize("name", ["collective_delta", "wind_east"])
def test_nan_input_is_an_error_naming_the_variable(make_heli, name):
    heli = make_heli().initialize(FAST)
    heli.step(H, 0.0)
    with pytest.raises(FMICallException) as e:
        heli.set(name, math.nan)
    assert e.value.status == fmi2Error
    assert last_message(heli) == (fmi2Error, "logStatusError",
                                  f"fmi2SetReal: variable `{name}` = NaN is not a finite number")


def _refused_before_step(heli, start):
    """Set the start values and initialize; return the exception of the first refusing call."""
    try:
        heli.initialize(start)
    except FMICallException as e:
        return e
    return None


@pytest.mark.parametrize("name,value", [("Nr", 0), ("Nw", 3), ("mass", -1.0)])
def test_out_of_range_parameter_is_refused(make_heli, variables, name, value):
    heli = make_heli()
    err = _refused_before_step(heli, dict(FAST, **{name: value}))
    assert err is not None, f"{name}={value} was accepted"
    assert err.status == fmi2Error
    # the whole message: the function, the parameter, its value and the range of
    # modelDescription.xml (an independent statement of it: the XML the importer reads)
    v = variables[name]
    assert last_message(heli) == (
        fmi2Error, "logStatusError",
        f"fmi2ExitInitializationMode: parameter `{name}` = {value:g} is out of range: "
        f"allowed [{float(v.min):g}, {float(v.max):g}]")
    with pytest.raises(FMICallException):
        heli.step(H, 0.0)


def test_blade_frequency_below_its_floor_is_refused_naming_the_floor(make_heli):
    # at 30 rad/s the elastic blade's first frequency cannot go below ~1.038/rev = 31.1 rad/s
    # (EI -> 0): 29 rad/s is inside the declared range (min 0) but below the floor
    heli = make_heli()
    err = _refused_before_step(heli, {"elastic_blade": True, "rotor_speed": 30.0, "blade_frequency": 29.0, "Nr": 5, "Nw": 12})
    assert err is not None and err.status >= fmi2Error, "29 rad/s at 30 rad/s rotor speed was accepted"
    status, category, text = last_message(heli)
    assert (status, category) == (fmi2Error, "logStatusError"), heli.messages[-1]
    # the whole message; the floor (1.038/rev = 31.1 rad/s plus the model's 0.1 % margin) is the
    # run-dependent number in it, bounded by the EI -> 0 limit's argument above
    m = re.fullmatch(r"fmi2ExitInitializationMode: parameters `blade_frequency` = 29 rad/s and `rotor_speed` = 30 rad/s: "
                     r"flap mode 1 of the clamped blade \(`blade_root` = 0\), the mode blade_frequency sets, reaches by "
                     r"scaling EI only at least (\d+\.\d+) rad/s \(the floor, EI -> 0\) at this rotor speed; raise "
                     r"blade_frequency, lower rotor_speed, or set blade_frequency = 0 for the blade's own stiffness", text)
    assert m, text
    assert 30.0 < float(m.group(1)) < 33.0, text


def test_do_step_before_initialization_is_an_error(make_heli):
    heli = make_heli()
    with pytest.raises(FMICallException) as e:
        heli.step(H, 0.0)
    assert e.value.status == fmi2Error
    assert last_message(heli) == (
        fmi2Error, "logStatusError",
        "fmi2DoStep: not allowed in the state `instantiated` (allowed in: step complete; FMI 2.0 section 4.2.4)")


def test_unknown_value_reference_is_an_error(make_heli, md):
    heli = make_heli().initialize(FAST)
    bad = 1 + max(v.valueReference for v in md.modelVariables)
    for call, name in ((lambda: heli.fmu.setReal([bad], [1.0]), "fmi2SetReal"),
                       (lambda: heli.fmu.getReal([bad]), "fmi2GetReal")):
        with pytest.raises(FMICallException):
            call()
        assert last_message(heli) == (fmi2Error, "logStatusError", f"{name}: unknown value reference {bad}")


def test_communication_step_roundoff_does_not_change_the_trajectory(make_heli):
    runs = []
    for h in (0.009999999999999953, 0.010000000000000009, 0.01):
        heli = make_heli(f"h{h!r}").initialize(FAST)
        _, y = run_fixed_steps(heli, h, 100, lambda t: {"collective_delta": 5.0})
        runs.append(y)
    assert np.ptp(runs[2][:, OUTPUTS.index("vertical_speed")]) > 1e-2
    assert_close_rel(runs[0], runs[2], 1e-9, what="h = 0.01 - 5e-17")
    assert_close_rel(runs[1], runs[2], 1e-9, what="h = 0.01 + 9e-18")
