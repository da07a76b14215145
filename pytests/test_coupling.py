"""HeliElastic coupled with the project's companion FMUs (dist/WindShear.fmu, dist/RateDamper.fmu)
in a co-simulation: FMPy FMU2Slave instances stepped by the small master of scripts/coupling.py
(fixed step 0.01 s), and the same coupled run by OSP libcosim (libcosimpy).

* WindShear + HeliElastic (built-in shear off) against HeliElastic alone with its built-in shear.
* RateDamper + HeliElastic (closed loop) against the open loop after a collective step.
* libcosim (a fixed-step Jacobi master) against the Python master running the same scheme.
"""
import pathlib
import sys

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from conftest import KT100, FAST, ROOT, Heli

sys.path.insert(0, str(ROOT / "scripts"))
import coupling  # noqa: E402

DIST = ROOT / "dist"
H = 0.01
SIGNALS = ["vertical_speed", "theta", "psi", "phi", "p", "q", "r"]
HEADING = 0.3  # rad: the shear blows from this direction, with north and east components
HELI_SHEAR = dict(FAST, initial_airspeed=70.0, initial_altitude=600.0, initial_heading=HEADING)  # 252 km/h
SHEAR = dict(W20=1.0, z0=0.61, start_time=0.5, heading=HEADING)
WINDS = ["wind_north", "wind_east", "wind_down"]
RATES = ["p", "q", "r"]
STICKS = ["lateral_delta", "longitudinal_delta", "pedal_delta"]


@pytest.fixture(scope="module")
def companions(models):
    """{"WindShear": (md, unzipdir), "RateDamper": (md, unzipdir)}."""
    return {k: v for k, v in models.items() if k != "HeliElastic"}


@pytest.fixture
def make(md, unzipdir, companions):
    """make(model, start_values) -> an initialized conftest.Heli of HeliElastic or a companion."""
    made = []

    def _make(model, start):
        md_, dir_ = (md, unzipdir) if model == "HeliElastic" else companions[model]
        s = Heli(md_, dir_)
        made.append(s)
        return s.initialize(start)

    yield _make
    for s in made:
        s.close()


def shear_run(make, integrator, scheme="gauss-seidel", coupled=True, n=1000):
    """10 s at 252 km/h, 600 m: the coupled WindShear run, or (coupled=False) HeliElastic alone
    with its built-in shear. Returns the SIGNALS, one row per communication point."""
    heli = make("HeliElastic", dict(HELI_SHEAR, integrator=integrator, wind_shear_W20=0.0 if coupled else 1.0))
    slaves, conn = [heli], []
    if coupled:
        shear = make("WindShear", SHEAR)
        slaves.append(shear)
        conn = [(heli, "altitude", shear, "altitude")] + [(shear, w, heli, w) for w in WINDS]
    return coupling.run(slaves, conn, coupling.grid(H, n), [(heli, SIGNALS)], scheme)[id(heli)]


def relative_to_range(y, ref):
    """max |y - ref| of each signal over its range in ref."""
    return np.abs(y - ref).max(axis=0) / np.ptp(ref, axis=0)


def test_companions_pass_fmpy_validation():
    for ident in ("WindShear", "RateDamper"):
        problems = validate_fmu(str(DIST / f"{ident}.fmu"))
        assert problems == [], f"{ident}: {problems}"


@pytest.fixture(scope="module")
def shear_refs():
    return {}


# Tolerance (max |coupled - built-in| / range of the signal over the 10 s), per HeliElastic integrator.
# integrator 1 (Dormand-Prince over all states): what is left is the coupling error. The wind is
# held over each 0.01 s step at its value of altitude(t_k); the shear gradient at 600-650 m is
# W20/(h ln(6.096/z0)) = 7.2e-4 1/s, |vertical_speed| <= 8.6 m/s, so the held wind is off by at
# most 6e-5 m/s in a step, 2e-5 of the 3 m/s shear wind; measured 8e-6 (Gauss-Seidel), 2.5e-5
# (Jacobi, one step more delay: 3x). Bound 1e-4: 4x margin, and 10x below the next integrator's error.
# integrator 0 (default: Newmark blades staggered with Dormand-Prince): every change of an input
# restarts the staggered scheme (HeliElastic's set_inputs invalidates the Dormand-Prince step and
# re-initializes the Newmark accelerations), so the coupled run steps the blades differently at each
# communication point; measured 7.5e-4 (p), 5.4e-4 (r), 3.9e-4 (psi), <= 1.6e-4 for the others,
# the same with both masters and not smaller at tighter tolerances: a property of the integrator,
# not of the coupling. Bound 3e-3 (4x).
# integrator 2 (linearised Newmark + Bogacki-Shampine): an input change also drops the history of
# its predictor (the slow states' curvature, the load defect), so the coupled run, whose wind input
# changes every step, runs on the linear predictor throughout; measured 5.2e-4 (p, psi), the same
# for both masters. Bound 2e-3 (4x), within the scheme's own error against the reference (1.4e-3).
SHEAR_TOL = {1: 1e-4, 0: 3e-3, 2: 2e-3}


@pytest.mark.parametrize("scheme", coupling.SCHEMES)
@pytest.mark.parametrize("integrator", [1, 0, 2])
def test_wind_from_the_shear_fmu_matches_the_built_in_shear(make, shear_refs, integrator, scheme):
    if integrator not in shear_refs:
        shear_refs[integrator] = shear_run(make, integrator, coupled=False)
    ref = shear_refs[integrator]
    y = shear_run(make, integrator, scheme)
    assert np.ptp(ref[:, 0]) > 5.0, "the shear must do something: vertical_speed range > 5 m/s"
    err = relative_to_range(y, ref)
    worst = int(np.argmax(err))
    print(f"integrator {integrator}, {scheme}: " + ", ".join(f"{n} {e:.1e}" for n, e in zip(SIGNALS, err)))
    assert err[worst] <= SHEAR_TOL[integrator], f"{SIGNALS[worst]}: {err[worst]:.2e} of its range"
    assert np.array_equal(y[:51], ref[:51]), "identical before the shear starts at 0.5 s"


DAMPER_CONFIGS = {"rigid-coarse": dict(FAST, initial_airspeed=KT100), "elastic-default": dict(initial_airspeed=KT100),
                  "elastic-realtime": dict(initial_airspeed=KT100, integrator=2)}


def damper_run(make, start, closed, n=1000):
    """100 kt, +5 % collective at 1 s, 10 s; closed: RateDamper (default gains) on p, q, r,
    Gauss-Seidel (rates of t_k -> RateDamper -> sticks held over the step from t_k)."""
    heli = make("HeliElastic", start)
    slaves, conn = [heli], []
    if closed:
        damper = make("RateDamper", {})
        slaves.append(damper)
        conn = [(heli, x, damper, x) for x in RATES] + [(damper, u, heli, u) for u in STICKS]
    step = lambda t: [(heli, "collective_delta", 5.0 if t >= 1.0 - 1e-9 else 0.0)]  # noqa: E731
    return coupling.run(slaves, conn, coupling.grid(H, n), [(heli, SIGNALS + STICKS)], inputs=step)[id(heli)]


@pytest.mark.parametrize("config", list(DAMPER_CONFIGS))
def test_rate_damper_damps_the_collective_step_response(make, config):
    """Measured open/closed with the default gains k_p, k_q, k_r = 15, 100, 100 %/(rad/s), peak
    rate (deg/s) and attitude excursion (deg) open -> closed:
    rigid-coarse: |q| 0.89 -> 0.31, theta 3.6 -> 0.78; |p| 0.57 -> 0.49, phi 1.8 -> 1.5,
    |r| 0.49 -> 0.22, psi 1.4 -> 0.63;
    elastic-default: |q| 13.9 -> 0.67, theta 24.8 -> 1.0; |p| 2.7 -> 2.4, phi 10 -> 4.2,
    |r| 3.2 -> 0.68, psi 8.0 -> 2.2; elastic-realtime (integrator 2): the same to two digits.
    With GenHel's crossfeeds (collective -> lateral cyclic, pedal and longitudinal cyclic) the
    collective step excites pitch: there the damper must cut the excursion at least 3x and the
    peak rate 1.5x; roll and yaw, which the crossfeeds keep nearly still open-loop, it must not
    excite (ratio >= 1). (Elastic blades: k_p >= 30 destabilizes a roll oscillation of about
    6 Hz, also with 0.0025 s steps, so it is the model's roll mode under rate feedback, not the
    coupling delay.)"""
    y_open = damper_run(make, DAMPER_CONFIGS[config], False)
    y_closed = damper_run(make, DAMPER_CONFIGS[config], True)
    i = {n: k for k, n in enumerate(SIGNALS + STICKS)}
    ratios = {}
    for n in ("p", "q", "r"):
        ratios[n] = np.abs(y_open[:, i[n]]).max() / np.abs(y_closed[:, i[n]]).max()
    for n in ("theta", "phi", "psi"):
        ratios[n] = np.ptp(y_open[:, i[n]]) / np.ptp(y_closed[:, i[n]])
    print(f"{config} open/closed: " + ", ".join(f"{n} {r:.1f}" for n, r in ratios.items()))
    assert ratios["theta"] >= 3.0, f"theta: excursion open/closed = {ratios['theta']:.2f} < 3"
    assert ratios["q"] >= 1.5, f"q: peak open/closed = {ratios['q']:.2f} < 1.5"
    for n in ("phi", "psi", "p", "r"):
        assert ratios[n] >= 1.0, f"{n}: the damper excites it (open/closed = {ratios[n]:.2f})"
    # the controller acted (small stick, of the order of a SAS authority), the open loop did not
    assert np.all(y_open[:, [i[u] for u in STICKS]] == 0.0)
    assert 0.2 < np.abs(y_closed[:, i["longitudinal_delta"]]).max() < 10.0


# ------------------------------------------------------------------ libcosim

H_NS = 10_000_000  # 0.01 s in libcosim's nanoseconds
N_COSIM = 500  # 5 s


def libcosim_shear_run(fmu_path, md, companions):
    """The coupled WindShear case run by libcosim's fixed-step algorithm; the observer's values
    of HeliElastic after each step."""
    from libcosimpy import CosimConstants
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(H_NS)
    mds = {"heli": md, "shear": companions["WindShear"][0]}
    idx = {
        "heli": ex.add_local_slave(CosimLocalSlave(fmu_path=fmu_path, instance_name="heli")),
        "shear": ex.add_local_slave(CosimLocalSlave(fmu_path=str(DIST / "WindShear.fmu"), instance_name="shear")),
    }
    vr = {k: {v.name: v for v in m.modelVariables} for k, m in mds.items()}
    for who, start in (("heli", dict(HELI_SHEAR, wind_shear_W20=0.0)), ("shear", SHEAR)):
        for name, value in start.items():
            v = vr[who][name]
            set_initial = {"Real": ex.real_initial_value, "Integer": ex.integer_initial_value,
                           "Boolean": ex.boolean_initial_value}[v.type]
            assert set_initial(idx[who], v.valueReference, {"Real": float, "Integer": int, "Boolean": bool}[v.type](value)), name
    # connect_real_variables returns libcosimc's status (0 = success), not a bool
    links = [("heli", "altitude", "shear", "altitude")] + [("shear", w, "heli", w) for w in WINDS]
    for src, out, dst, inp in links:
        status = ex.connect_real_variables(idx[src], vr[src][out].valueReference, idx[dst], vr[dst][inp].valueReference)
        assert status == CosimConstants.success, f"connect {src}.{out} -> {dst}.{inp}"
    observer = CosimObserver.create_last_value()
    assert ex.add_observer(observer)
    vrs = [vr["heli"][n].valueReference for n in SIGNALS]
    rows = []
    for k in range(N_COSIM):
        assert ex.step(1), f"libcosim step {k} failed"
        rows.append(observer.last_real_values(idx["heli"], vrs))
    return np.array(rows)


def test_libcosim_runs_the_coupled_shear_case_like_the_python_jacobi_master(fmu_path, md, companions, make):
    """libcosim's fixed-step algorithm steps all slaves, then passes every output to the
    connected inputs (Jacobi: the feedthrough WindShear output reaches HeliElastic one step
    late). The Python master with scheme "jacobi" at libcosim's communication points
    (t_k = k*1e7 ns / 1e9) makes the same FMI calls with the same values: bit-equal."""
    y_cosim = libcosim_shear_run(fmu_path, md, companions)
    times = np.array([(k * H_NS) / 1e9 for k in range(N_COSIM + 1)])
    heli = make("HeliElastic", dict(HELI_SHEAR, wind_shear_W20=0.0))
    shear = make("WindShear", SHEAR)
    conn = [(heli, "altitude", shear, "altitude")] + [(shear, w, heli, w) for w in WINDS]
    y_jacobi = coupling.run([heli, shear], conn, times, [(heli, SIGNALS)], "jacobi")[id(heli)][1:]
    assert np.ptp(y_jacobi[:, 0]) > 1.0, "the shear acted within the 5 s"
    assert np.array_equal(y_cosim, y_jacobi)
    # and the Gauss-Seidel master differs from it only by the coupling delay
    heli2 = make("HeliElastic", dict(HELI_SHEAR, wind_shear_W20=0.0))
    shear2 = make("WindShear", SHEAR)
    conn2 = [(heli2, "altitude", shear2, "altitude")] + [(shear2, w, heli2, w) for w in WINDS]
    y_gs = coupling.run([heli2, shear2], conn2, times, [(heli2, SIGNALS)])[id(heli2)][1:]
    assert not np.array_equal(y_gs, y_jacobi)
    assert np.max(relative_to_range(y_gs, y_jacobi)) < SHEAR_TOL[0]
