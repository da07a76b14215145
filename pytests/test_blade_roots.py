"""The packaged FMU's blade root and flap modes (issue 12): `blade_root` and `blade_modes` are
fixed Integer parameters; one hinged mode flies as the articulated rigid blade; a hinged blade
with three modes runs; values out of range are refused at initialization."""
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import FAST, FMU_PATH

# the small discretisation of the other tests, with the elastic blade
BASE = {**FAST, "elastic_blade": True}
OUT = ["collective_pct", "lateral_pct", "longitudinal_pct", "pedal_pct", "theta", "beta0"]


def trimmed(start):
    r = simulate_fmu(FMU_PATH, start_values={**BASE, **start}, stop_time=0.05, output_interval=0.01, output=OUT)
    return {n: float(r[n][0]) for n in OUT}


def test_blade_root_and_blade_modes_are_fixed_integer_parameters():
    md = read_model_description(str(FMU_PATH))
    v = {x.name: x for x in md.modelVariables}
    for name, start, lo, hi in [("blade_root", "0", "0", "1"), ("blade_modes", "1", "1", "4")]:
        x = v[name]
        assert (x.type, x.causality, x.variability) == ("Integer", "parameter", "fixed")
        assert (str(x.start), str(x.min), str(x.max)) == (start, lo, hi)


def test_one_hinged_mode_trims_as_the_articulated_rigid_blade():
    # the hinged blade's mode 1 is the rigid flap of the distribution (Iβ, Sβ within 1 % of
    # GenHel's rigid blade, docs/model.md §3): the sticks agree to 0.5 % of travel
    hinged = trimmed({"blade_root": 1, "blade_frequency": 0.0, "blade_modes": 1})
    rigid = trimmed({"elastic_blade": False})
    for n in ["collective_pct", "lateral_pct", "longitudinal_pct", "pedal_pct"]:
        assert abs(hinged[n] - rigid[n]) < 0.5, (n, hinged[n], rigid[n])


def test_a_hinged_blade_with_three_modes_runs_and_differs_from_one_mode():
    three = trimmed({"blade_root": 1, "blade_frequency": 0.0, "blade_modes": 3})
    one = trimmed({"blade_root": 1, "blade_frequency": 0.0, "blade_modes": 1})
    # the elastic modes bend the blade: its tip slope (the output beta0) is smaller than the
    # rigid flap's for the same thrust
    assert three["beta0"] < one["beta0"]


@pytest.mark.parametrize("start", [{"blade_modes": 5}, {"blade_root": 2}, {"blade_root": 1}])
def test_out_of_range_blades_are_refused(start):
    # blade_root = 1 with the default 46.39 rad/s: below what the hinged blade's mode 2 can reach
    with pytest.raises(Exception):
        simulate_fmu(FMU_PATH, start_values={**BASE, **start}, stop_time=0.02, output_interval=0.01)
