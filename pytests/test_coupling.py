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


def mil_f_8785c_examples():
    """data/reference/mil_f_8785c_wind_shear_examples.csv: rows (h_m, u_w/W20 at z0 = 0.15 ft,
    u_w/W20 at z0 = 2 ft), computed from MIL-F-8785C's log profile for W20 = 1 m/s."""
    rows = []
    with open(ROOT / "data" / "reference" / "mil_f_8785c_wind_shear_examples.csv") as f:
        for line in f:
            if line[:1].isdigit():
                h_m, _, r_c, r_other = (float(x) for x in line.split(","))
                rows.append((h_m, r_c, r_other))
    assert len(rows) == 10
    return rows


@pytest.mark.parametrize("z0_ft,column", [(0.15, 1), (2.0, 2)])
def test_wind_shear_fmu_reproduces_the_mil_f_8785c_examples(make, z0_ft, column):
    """The packaged WindShear.fmu against the standard's profile (external data, not the formula the
    FMU calls): the wind speed at each example height, W20 = 2.5 m/s, blowing from `heading` (the
    air moves towards heading + 180 deg, horizontally), nothing before start_time."""
    w20, heading = 2.5, 0.3
    shear = make("WindShear", dict(W20=w20, z0=z0_ft * 0.3048, start_time=0.02, heading=heading))
    shear.set("altitude", 100.0)
    assert np.all(shear.get(WINDS) == 0.0), "no wind before start_time"
    shear.step(0.01)
    assert np.all(shear.get(WINDS) == 0.0), "no wind before start_time"
    shear.step(0.01)
    for row in mil_f_8785c_examples():
        shear.set("altitude", row[0])
        north, east, down = shear.get(WINDS)
        speed = np.hypot(north, east)
        # the file prints u_w/W20 to 4 decimals (trailing zeros dropped): half a unit of the last one
        assert abs(speed / w20 - row[column]) <= 0.5e-4 + 1e-12, f"h = {row[0]} m: {speed / w20} vs {row[column]}"
        assert down == 0.0
        # towards heading + pi: the unit vector of (north, east) is -(cos, sin) of the heading
        assert np.allclose([north / speed, east / speed], [-np.cos(heading), -np.sin(heading)], rtol=0, atol=1e-12)
        shear.step(0.01)


def test_companions_pass_fmpy_validation():
    for ident in ("WindShear", "RateDamper"):
        problems = validate_fmu(str(DIST / f"{ident}.fmu"))
        assert problems == [], f"{ident}: {problems}"


@pytest.fixture(scope="module")
def shear_refs():
    return {}


# Tolerance (max |coupled - built-in| / range of the signal over the 10 s), per HeliElastic integrator.
# integrator 1 (Dormand-Prince over all states, rel_tol 1e-6): what is left is the coupling error.
# The wind is held over each 0.01 s step at its value of altitude(t_k); the shear gradient at
# 600-650 m is W20/(h ln(6.096/z0)) = 7.2e-4 1/s, |vertical_speed| <= 8.6 m/s, so the held wind is
# off by at most 6e-5 m/s in a step (Gauss-Seidel), twice that with Jacobi's extra step of delay:
# 4e-5 of the 3 m/s shear wind, of which the linearised response takes the same fraction. Bound
# 1e-4: that worst case plus the integrator's own error at rel_tol 1e-6.
# integrators 0 and 2 (Newmark blades staggered with a Runge-Kutta pair): every change of an input
# restarts the staggered scheme (Newmark accelerations re-initialised, integrator 2's predictor
# history dropped), and the coupled run's wind input changes at every communication point, so it
# steps differently from the built-in run: a property of the integrator, not of the coupling. The
# requirement is the accuracy the product states for its schemes (docs/performance.md, "Accuracy
# of the schemes": worst output within 2e-3 of its range against a tight reference): the coupled run meets it against the
# Dormand-Prince run (integrator 1) of the same built-in case, and differs from its own built-in
# run by no more than that.
DP_SHEAR_TOL = 1e-4
ACCURACY_TARGET = 2e-3


@pytest.mark.parametrize("scheme", coupling.SCHEMES)
@pytest.mark.parametrize("integrator", [1, 0, 2])
def test_wind_from_the_shear_fmu_matches_the_built_in_shear(make, shear_refs, integrator, scheme):
    for i in {1, integrator}:
        if i not in shear_refs:
            shear_refs[i] = shear_run(make, i, coupled=False)
    ref = shear_refs[integrator]
    y = shear_run(make, integrator, scheme)
    assert np.ptp(ref[:, 0]) > 5.0, "the shear must do something: vertical_speed range > 5 m/s"
    err = relative_to_range(y, ref)
    worst = int(np.argmax(err))
    own = np.max(relative_to_range(ref, shear_refs[1])) if integrator != 1 else 0.0
    coupled_vs_dp = np.max(relative_to_range(y, shear_refs[1]))
    tol = DP_SHEAR_TOL if integrator == 1 else ACCURACY_TARGET
    print(f"integrator {integrator}, {scheme}: " + ", ".join(f"{n} {e:.1e}" for n, e in zip(SIGNALS, err))
          + f"; own error against Dormand-Prince {own:.1e}, coupled against Dormand-Prince {coupled_vs_dp:.1e}")
    assert err[worst] <= tol, f"{SIGNALS[worst]}: {err[worst]:.2e} of its range > {tol:.2e}"
    assert coupled_vs_dp <= (DP_SHEAR_TOL if integrator == 1 else ACCURACY_TARGET), f"coupled vs DP {coupled_vs_dp:.2e}"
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
    collective step excites pitch most; roll and yaw the crossfeeds keep nearly still open-loop.
    Asserted is what negative rate feedback must do on every axis, whatever the gains: a smaller
    peak rate and attitude excursion closed-loop (ratio > 1; a wrong gain sign gives < 1). (Elastic blades: k_p >= 30 destabilizes a roll oscillation of about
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
    # negative rate feedback adds damping to every axis it acts on: each peak rate and each attitude
    # excursion is smaller in the closed loop (by how much depends on the gains and the modes: the
    # docstring's figures, not asserted); a wrong sign of any gain makes its ratio < 1
    for n in ("theta", "phi", "psi"):
        assert ratios[n] > 1.0, f"{n}: excursion open/closed = {ratios[n]:.2f}"
    for n in ("p", "q", "r"):
        assert ratios[n] > 1.0, f"{n}: peak open/closed = {ratios[n]:.2f}"
    # the controller acted (small stick, of the order of a SAS authority), the open loop did not
    assert np.all(y_open[:, [i[u] for u in STICKS]] == 0.0)
    # (10 % of travel: the authority of the UH-60A's stability augmentation; 0.2 %: it acted)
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
    # and the Gauss-Seidel master differs from it only by the coupling delay (one step less: the
    # worst-case estimate of DP_SHEAR_TOL; both runs restart the staggered scheme at every step)
    heli2 = make("HeliElastic", dict(HELI_SHEAR, wind_shear_W20=0.0))
    shear2 = make("WindShear", SHEAR)
    conn2 = [(heli2, "altitude", shear2, "altitude")] + [(shear2, w, heli2, w) for w in WINDS]
    y_gs = coupling.run([heli2, shear2], conn2, times, [(heli2, SIGNALS)])[id(heli2)][1:]
    assert not np.array_equal(y_gs, y_jacobi)
    assert np.max(relative_to_range(y_gs, y_jacobi)) < DP_SHEAR_TOL
