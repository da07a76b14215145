"""The same co-simulation run by a second, independent master: OSP libcosim (libcosimpy, C++),
compared with FMPy's FMU2Slave stepping the same way."""
import numpy as np
import pytest

from conftest import KT100, FAST, OUTPUTS, assert_close_rel, run_fixed_steps

from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimManipulator import CosimManipulator  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

H_NS = 10_000_000  # 0.01 s in libcosim's nanoseconds
N = 100
T_STEP = 0.5
START = dict(FAST, initial_airspeed=KT100)


def run_libcosim(fmu_path, variables):
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(H_NS)
    slave = CosimLocalSlave(fmu_path=fmu_path, instance_name="heli")
    idx = ex.add_local_slave(slave)
    assert idx >= 0
    for name, value in START.items():
        v = variables[name]
        if v.type == "Real":
            ok = ex.real_initial_value(idx, v.valueReference, float(value))
        elif v.type == "Integer":
            ok = ex.integer_initial_value(idx, v.valueReference, int(value))
        elif v.type == "Boolean":
            ok = ex.boolean_initial_value(idx, v.valueReference, bool(value))
        else:
            raise TypeError(v.type)
        assert ok, name
    observer = CosimObserver.create_last_value()
    assert ex.add_observer(observer)
    manip = CosimManipulator.create_override()
    assert ex.add_manipulator(manip)
    vrs = [variables[n].valueReference for n in OUTPUTS]
    vr_coll = variables["collective_delta"].valueReference

    rows = []
    for k in range(N):
        t = k * 0.01
        if abs(t - T_STEP) < 1e-9:
            assert manip.slave_real_values(idx, [vr_coll], [5.0])
        assert ex.step(1), f"libcosim step {k} failed"
        rows.append(observer.last_real_values(idx, vrs))
    assert ex.status().current_time == N * H_NS
    return np.array(rows)


def libcosim_time(k):
    """libcosim's k-th communication point as the FMU sees it: integer nanoseconds / 1e9."""
    return (k * H_NS) / 1e9


def collective(t):
    return {"collective_delta": 5.0 if t >= T_STEP - 1e-9 else 0.0}


@pytest.fixture(scope="module")
def y_cosim(fmu_path, variables):
    return run_libcosim(fmu_path, variables)


def test_libcosim_equals_fmpy_with_the_same_fmi_calls(y_cosim, make_heli):
    """FMPy's FMU2Slave fed libcosim's exact doStep arguments (t_k = k*1e7/1e9, h_k = t_k+1 - t_k)
    must give libcosim's outputs bit for bit: two independent masters, one model."""
    heli = make_heli("fmpy_ns").initialize(START)
    rows = []
    for k in range(N):
        t = libcosim_time(k)
        for name, val in collective(k * 0.01).items():
            heli.set(name, val)
        heli.step(libcosim_time(k + 1) - t, t)
        rows.append(heli.get())
    y = np.array(rows)
    i_vz = OUTPUTS.index("vertical_speed")
    assert y[-1, i_vz] > 0.1  # the step did something both masters must reproduce
    assert np.array_equal(y_cosim, y)


def test_libcosim_matches_fmpy_constant_step(y_cosim, make_heli):
    """FMPy stepping with the constant h = 0.01 at t_k = k*0.01 (other roundoff of the same grid
    than libcosim's): equal within 1e-9."""
    heli = make_heli("fmpy").initialize(START)
    _, y = run_fixed_steps(heli, 0.01, N, collective)
    y_fmpy = y[1:]  # libcosim's observer sees the values after each step
    assert_close_rel(y_cosim, y_fmpy, 1e-9, what="libcosim vs FMPy")
