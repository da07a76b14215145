"""The paper's two scenarios run through the packaged FMU with FMPy, against `heli simulate`.

`heli simulate SCENARIO` (the library, called from Rust) and the FMU driven by FMPy's FMU2Slave
with the same parameters, the same input schedule and the same 0.01 s communication points must
give the same trajectories: they run the same model through two different front ends (the CLI
and the C ABI with the modelDescription's variables), so any difference is a bug in one of them
(a parameter mapped to the wrong variable, an input applied at the wrong time, ...). The CSV of
the CLI holds 10 significant digits, hence the 1e-8 tolerance relative to each signal's range.
"""
import csv
import subprocess

import numpy as np
import pytest

from conftest import ROOT, run_fixed_steps

HELI = ROOT / "target" / "release" / "heli"
SIGNALS = ["vertical_speed", "phi", "theta", "psi", "p", "q", "r", "altitude", "thrust",
           "beta1c", "beta1s", "lambda0", "rotor_M"]

# the scenario definitions of `heli simulate` (src/bin/heli/simulate.rs), as FMU start values
KNOT = 1852 / 3600  # m/s (helielastic::units::KNOT)
COLLECTIVE_STEP = {
    "elastic": {"initial_airspeed": 100 * KNOT, "initial_altitude": 1600.2, "elastic_blade": True},
    "rigid": {"initial_airspeed": 100 * KNOT, "initial_altitude": 1600.2, "elastic_blade": False},
}
SHEAR = {"initial_airspeed": 252.0 / 3.6, "initial_altitude": 600.0, "wind_shear_W20": 1.0,
         "wind_shear_z0": 0.61, "wind_shear_start_time": 0.5}
WIND_SHEAR = {
    "elastic_46.39": dict(SHEAR, elastic_blade=True, blade_frequency=46.39),
    "elastic_149.15": dict(SHEAR, elastic_blade=True, blade_frequency=149.15),
    "rigid": dict(SHEAR, elastic_blade=False, blade_frequency=46.39),
}


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r[s]) for s in SIGNALS] for r in rows])


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory):
    out = {}
    for scenario in ("collective-step", "wind-shear"):
        d = tmp_path_factory.mktemp(scenario)
        subprocess.run([str(HELI), "simulate", scenario, "--dir", str(d), "--no-plots"],
                       check=True, capture_output=True, cwd=ROOT)
        out[scenario] = d
    return out


@pytest.mark.parametrize("scenario,case,start,duration,collective", [
    *[("collective-step", c, s, 10.0, 5.0) for c, s in COLLECTIVE_STEP.items()],
    *[("wind-shear", c, s, 20.0, 0.0) for c, s in WIND_SHEAR.items()],
])
def test_scenario_through_the_fmu_equals_the_cli(make_heli, cli_runs, scenario, case, start, duration, collective):
    heli = make_heli(f"{scenario}-{case}").initialize(start)
    # the collective step of the scenario: +0.5 in (5 %) from t = 1 s
    inputs = (lambda t: {"collective_delta": collective if t >= 1.0 else 0.0}) if collective else None
    n = int(round(duration / 0.01))
    _, fmu = run_fixed_steps(heli, 0.01, n, inputs, names=SIGNALS)
    cli = read_csv(cli_runs[scenario] / f"{case}.csv")
    assert cli.shape == fmu.shape
    # the FMU reports phi and psi wrapped to (-pi, pi] (their descriptions), the CLI's CSV the
    # continuous angles of the state (for plots): the CLI's, wrapped the same way
    for name in ("phi", "psi"):
        k = SIGNALS.index(name)
        wrapped = cli[:, k] - 2 * np.pi * np.ceil((cli[:, k] - np.pi) / (2 * np.pi))
        assert np.all(np.abs(fmu[:, k] - wrapped) < 1e-8 * 2 * np.pi + 1e-9), name
        cli[:, k] = fmu[:, k]
    scale = np.maximum(np.max(np.abs(cli), axis=0) - np.min(cli, axis=0), 1e-6)
    # the CLI's CSV holds 10 significant digits ({:.9e}): half its last digit is the print's
    err = np.maximum(np.abs(fmu - cli) - 5e-10 * np.abs(cli), 0.0) / scale
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err[worst] < 1e-8, (
        f"{scenario}/{case}: {SIGNALS[worst[1]]} at step {worst[0]}: FMU {fmu[worst]!r} vs CLI {cli[worst]!r}")
    # and the scenario did something: the disturbance moved the aircraft
    vz = cli[:, SIGNALS.index("vertical_speed")]
    assert np.max(np.abs(vz - vz[0])) > 0.1
