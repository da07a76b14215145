"""Physics seen through FMPy's own master (fmpy.simulate_fmu): trim, collective step."""
import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import KT100, FAST, INPUTS

G = 9.80665
OUT = ["thrust", "vertical_speed", "altitude", "airspeed", "p", "q", "r", "phi", "theta",
       "collective_pct", "theta0_main", "u", "w"]


def simulate(fmu_path, start, stop, collective=None):
    kw = {}
    if collective is not None:
        # all inputs get a column (FMPy warns about missing ones); only collective_delta moves
        sig = np.zeros(len(collective), dtype=[("time", np.float64)] + [(n, np.float64) for n in INPUTS])
        sig["time"] = [t for t, _ in collective]
        sig["collective_delta"] = [c for _, c in collective]
        kw["input"] = sig
    return simulate_fmu(
        fmu_path,
        start_values=start,
        stop_time=stop,
        output_interval=0.01,
        output=OUT,
        **kw,
    )


# rigid blades on a coarse rotor grid, and the shipped defaults (elastic blades, Nr = 10, Nw = 20)
CONFIGS = {"rigid-coarse": dict(FAST, initial_airspeed=KT100), "elastic-default": {}}


@pytest.fixture(scope="module", params=list(CONFIGS))
def config(request):
    return request.param


_cache = {}


def _run(fmu_path, config, kind):
    key = (config, kind)
    if key not in _cache:
        if kind == "trim":
            _cache[key] = simulate(fmu_path, dict(CONFIGS[config]), 1.0)
        else:
            # +5 % collective (0.5 in of the 10 in travel) at t = 0.5 s
            sig = [(0.0, 0.0), (0.5, 0.0), (0.5, 5.0), (2.0, 5.0)]
            _cache[key] = simulate(fmu_path, dict(CONFIGS[config]), 2.0, sig)
    return _cache[key]


@pytest.fixture
def trim_run(fmu_path, config):
    return _run(fmu_path, config, "trim")


@pytest.fixture
def step_run(fmu_path, config):
    return _run(fmu_path, config, "step")


def test_trim_starts_at_the_requested_flight_condition(trim_run):
    r = trim_run[0]
    assert r["time"] == pytest.approx(0.0)
    assert r["airspeed"] == pytest.approx(KT100, abs=0.05)
    assert r["altitude"] == pytest.approx(1600.2, abs=1e-6)
    # level flight: the rotor carries the weight (thrust within 15 % of m g; fuselage/tail share the rest)
    assert 0.85 * 7257.9 * G < r["thrust"] < 1.15 * 7257.9 * G


def test_trim_is_steady_without_inputs(trim_run):
    r = trim_run
    assert r["time"][-1] == pytest.approx(1.0)
    assert np.max(np.abs(r["vertical_speed"])) < 0.05
    for rate in ("p", "q", "r"):
        assert np.max(np.abs(r[rate])) < 1e-3, rate
    assert np.ptp(r["airspeed"]) < 0.05
    assert np.ptp(r["phi"]) < 2e-3 and np.ptp(r["theta"]) < 2e-3
    assert abs(r["altitude"][-1] - 1600.2) < 0.05
    assert np.ptp(r["collective_pct"]) == 0.0


def test_collective_step_makes_the_helicopter_climb(step_run, trim_run):
    r = step_run
    t = r["time"]
    before = t < 0.5 - 1e-9
    after = t > 0.5 + 1e-9
    # the input reaches the controls: +5 % of travel, and a higher main-rotor collective pitch
    assert np.ptp(r["collective_pct"][before]) == 0.0
    assert r["collective_pct"][-1] - r["collective_pct"][0] == pytest.approx(5.0, abs=1e-9)
    assert r["theta0_main"][-1] > r["theta0_main"][0] + np.radians(0.2)
    # before the step: trimmed, level
    assert np.max(np.abs(r["vertical_speed"][before])) < 0.05
    # thrust rises right after the step (mean over the first 0.5 s after it)
    t_trim = r["thrust"][0]
    win = after & (t <= 1.0 + 1e-9)
    assert np.mean(r["thrust"][win]) > 1.02 * t_trim
    # climb within 1-1.5 s of the step
    assert r["vertical_speed"][-1] > 0.2
    i15 = np.searchsorted(t, 1.5 - 1e-9)
    assert r["vertical_speed"][i15] > 0.1
    assert r["altitude"][-1] > r["altitude"][0] + 0.1
    # and it is the input that does it: the same first second as the undisturbed trim
    n = np.count_nonzero(before)
    assert np.allclose(r["vertical_speed"][:n], trim_run["vertical_speed"][:n], rtol=0, atol=1e-9)
