"""The packaged FMU as a system-simulation tool reads it (issue 14): display units that FMPy uses
for start values and plots, the ModelStructure FMPy reads, the metadata, the inputs' bounds, the
bounded step and the ground, through FMPy."""
import ctypes
import math
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import FAST, INPUTS, KNOT, OUTPUTS, ROOT

FOOT = 0.3048  # m, the international foot


def test_fmpy_takes_start_values_in_display_units(fmu_path):
    """FMPy converts (value, display unit) with the DisplayUnit's factor: 100 kt is 1852*100/3600
    m/s, 5000 ft is 1524 m (both exact by definition of the units)."""
    r = simulate_fmu(fmu_path, stop_time=0.02, output_interval=0.01,
                     start_values={**FAST, "initial_airspeed": (100, "kn"), "initial_altitude": (5000, "ft"),
                                   "initial_heading": (90, "deg")},
                     output=["airspeed", "altitude", "psi"])
    assert r["airspeed"][0] == pytest.approx(100 * KNOT, rel=1e-12)
    assert r["altitude"][0] == pytest.approx(5000 * FOOT, rel=1e-12)
    assert r["psi"][0] == pytest.approx(math.pi / 2, abs=1e-3)  # trimmed heading, wrapped


def test_fmpy_plots_angles_in_degrees(fmu_path):
    """fmpy.util's plot (create_plotly_figure) shows a variable in the first DisplayUnit of its
    unit: rad in deg, rad/s in deg/s, m/s in kn (FMPy 0.3.32 ignores a variable's own
    displayUnit, so vertical_speed is plotted in kn there, not in its ft/min)."""
    from fmpy.util import create_plotly_figure
    r = simulate_fmu(fmu_path, stop_time=0.05, output_interval=0.01, start_values=FAST,
                     output=["phi", "p", "airspeed"])
    fig = create_plotly_figure(r, names=["phi", "p", "airspeed"])
    titles = [fig.layout[f"yaxis{i}"].title.text for i in (1, 2, 3)]
    assert titles == ["phi [deg]", "p [deg/s]", "airspeed [kn]"]
    assert np.allclose(fig.data[0].y, np.degrees(r["phi"]), rtol=1e-12, atol=1e-15)


def test_model_structure_as_fmpy_reads_it(md):
    """FMPy's reader sees the dependencies: none for the states, the winds for the airspeed,
    one stick for each stick position, and for initialization the parameters besides."""
    names = {v.name: v for v in md.modelVariables}
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.outputs}
    assert set(deps) == set(OUTPUTS)
    for state in "u v w p q r phi theta psi north east altitude beta0 beta1c beta1s lambda0 lambda1c lambda1s".split():
        assert deps[state] == [], state
    assert deps["airspeed"] == sorted(["wind_north", "wind_east", "wind_down"])
    assert deps["collective_pct"] == ["collective_delta"]
    assert set(deps["thrust"]) <= set(INPUTS) and deps["thrust"]
    init = {u.variable.name: {d.name for d in u.dependencies} for u in md.initialUnknowns}
    parameters = {n for n, v in names.items() if v.causality == "parameter"}
    assert init["u"] == parameters
    assert init["airspeed"] == parameters | {"wind_north", "wind_east", "wind_down"}


def test_validation_and_metadata(md, fmu_path):
    """FMPy's validation passes for the three FMUs; the description names its author, version,
    copyright, licence, tool and a generation date taken from the source, not the clock."""
    for name in ("HeliElastic", "WindShear", "RateDamper"):
        assert validate_fmu(str(ROOT / "dist" / f"{name}.fmu")) == [], name
    assert md.author and md.version and md.copyright.startswith("Copyright") and md.license == "MIT"
    assert md.generationTool
    date = md.generationDateAndTime
    assert date and date.endswith("Z"), date
    try:
        head = subprocess.run(["git", "-C", str(ROOT), "log", "-1", "--format=%ct"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("no git: the commit time cannot be compared")
    import datetime
    commit = datetime.datetime.fromtimestamp(int(head), datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    assert date == commit, "built from another commit: run scripts/build-fmu at HEAD"


def test_inputs_declare_bounds_and_sign_conventions(variables):
    for name in ("collective_delta", "lateral_delta", "longitudinal_delta", "pedal_delta"):
        v = variables[name]
        assert (float(v.min), float(v.max)) == (-100.0, 100.0), name
        assert "positive" in v.description and "saturates" in v.description, name
    for name in ("wind_north", "wind_east", "wind_down"):
        v = variables[name]
        assert (float(v.min), float(v.max)) == (-50.0, 50.0) and "positive" in v.description, name


def test_saturation_warns_once_through_fmpy(make_heli):
    h = make_heli().initialize(FAST)
    h.set("collective_delta", 80.0)  # FMPy does not raise on fmi2Warning
    warnings = [m for s, c, m in h.messages if c == "logStatusWarning"]
    assert len(warnings) == 1 and "collective stick saturated" in warnings[0], h.log_text()
    assert h.get(["collective_pct"])[0] == 100.0
    with pytest.raises(FMICallException):
        h.set("wind_down", 1e4)
    assert "input `wind_down` = 10000 is out of range" in h.log_text()


def test_huge_steps_are_discarded_at_once_and_the_time_is_told(make_heli):
    h = make_heli().initialize(FAST)
    with pytest.raises(FMICallException):
        h.step(1e300)
    t = ctypes.c_double()
    h.fmu.fmi2GetRealStatus(h.fmu.component, 2, ctypes.byref(t))  # fmi2LastSuccessfulTime
    assert t.value == 0.0
    assert "internal steps" in h.log_text()


def test_ground_contact_ends_the_run(make_heli):
    h = make_heli().initialize({**FAST, "ground_altitude": 1595.0})
    h.set("collective_delta", -40.0)
    with pytest.raises(FMICallException):
        for _ in range(3000):
            h.step(0.01)
    t = ctypes.c_double()
    h.fmu.fmi2GetRealStatus(h.fmu.component, 2, ctypes.byref(t))
    assert 0.0 < t.value < 30.0
    assert f"ground contact at t = {t.value!r} s" in h.log_text()
    assert abs(h.get(["altitude"])[0] - 1595.0) <= 1e-3
