"""The FMU archive and its modelDescription."""
import zipfile

from fmpy.validation import validate_fmu

from conftest import INPUTS, OUTPUTS

PARAMETERS = {
    # name: (type, default)
    "blade_frequency": ("Real", 46.39),
    "elastic_blade": ("Boolean", True),
    "Nr": ("Integer", 10),
    "Nw": ("Integer", 20),
    "mass": ("Real", 7257.9),
    "rotor_speed": ("Real", None),
    "initial_airspeed": ("Real", 100 * (1852 / 3600)),
    "initial_altitude": ("Real", 1600.2),
    "initial_heading": ("Real", 0.0),
    "trim_on_init": ("Boolean", True),
    "wind_shear_W20": ("Real", None),
    "wind_shear_z0": ("Real", None),
    "wind_shear_start_time": ("Real", None),
    "integrator": ("Integer", 0),
    "aircraft_file": ("String", "uh60a.json"),
    "newmark_max_step": ("Real", None),
    "ground_altitude": ("Real", 0.0),
}


def test_validate_fmu_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_archive_layout(fmu_path, md):
    with zipfile.ZipFile(fmu_path) as z:
        names = z.namelist()
        assert z.testzip() is None
        for info in z.infolist():
            assert info.compress_type in (zipfile.ZIP_DEFLATED, zipfile.ZIP_STORED)
    for n in names:
        assert not n.startswith("/") and ".." not in n.split("/") and "\\" not in n, n
    assert md.coSimulation.modelIdentifier == "HeliElastic"
    assert md.fmiVersion == "2.0"
    for required in (
        "modelDescription.xml",
        "binaries/linux64/HeliElastic.so",
        "resources/uh60a.json",
        "documentation/index.html",
    ):
        assert required in names


def test_interface_variables(variables):
    for name in OUTPUTS:
        v = variables.get(name)
        assert v is not None, f"output {name} missing"
        assert (v.causality, v.type) == ("output", "Real"), name
    for name in INPUTS:
        v = variables.get(name)
        assert v is not None, f"input {name} missing"
        assert (v.causality, v.type) == ("input", "Real"), name
        assert float(v.start) == 0.0, name
    for name, (typ, default) in PARAMETERS.items():
        v = variables.get(name)
        assert v is not None, f"parameter {name} missing"
        assert v.causality == "parameter" and v.type == typ, name
        if default is None:
            continue
        if typ == "Real":
            assert float(v.start) == default, name
        elif typ == "Integer":
            assert int(v.start) == default, name
        elif typ == "Boolean":
            assert str(v.start).lower() in (("true", "1") if default else ("false", "0")), name
        else:
            assert v.start == default, name


def test_units_are_declared(md, variables):
    """A few units the interface promises (SI); a unit is either on the variable or on its type."""

    def unit(name):
        v = variables[name]
        return v.unit or (v.declaredType.unit if v.declaredType is not None else None)

    assert unit("blade_frequency") == "rad/s"
    assert unit("initial_airspeed") == "m/s"
    assert unit("airspeed") == "m/s"
    assert unit("mass") == "kg"
    assert unit("initial_altitude") == "m"
    assert unit("phi") == "rad"
    assert unit("p") == "rad/s"
    assert unit("thrust") == "N"
