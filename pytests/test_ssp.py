"""The SSPs of dist/ (scripts/build-ssp.py) run by three masters, each against a Python master
that couples the same FMUs with FMPy's FMU2Slave and the parameter values of build-ssp.py's
SYSTEMS (not read from the SSP: a tool that missed the SSP's values would differ):

* FMPy's SSP reader (fmpy.ssp.simulation.simulate_ssp with the SSP's resources/parameters.ssv):
  every component steps with the inputs of the last transfer, starting from 0, then all
  connections transfer; the time accumulates h;
* OSP libcosim (libcosimpy, the .ssd's inline parameter values): its fixed-step Jacobi
  algorithm, the connections transferred once before the first step, at t_k = k*1e7 ns / 1e9;
* ecos (ecospy, the named parameter set `parameters`): the same Jacobi steps, the connections
  transferred right after each step (so a companion's feedthrough output is observed with its
  new input).

Each run makes the same FMI calls with the same values as its Python master: bit-equal.
"""
import importlib.util
import shutil
import tempfile
import zipfile

import numpy as np
import pytest
from conftest import ROOT, Heli

DIST = ROOT / "dist"
H = 0.01
N = 300  # 3 s: the shear starts at 0.5 s

spec = importlib.util.spec_from_file_location("build_ssp", ROOT / "scripts" / "build-ssp.py")
build_ssp = importlib.util.module_from_spec(spec)
spec.loader.exec_module(build_ssp)
SYSTEMS = build_ssp.SYSTEMS


def python_master(models, system, times, initial_transfer, observe_after_transfer=False):
    """The system coupled by a Jacobi master over the communication points `times`: before
    each step the inputs take the outputs after the previous one (before the first: the
    outputs after initialization when `initial_transfer`, else 0). Returns {"comp.var": array
    of the values after each step} for every connected variable, read before the transfer or,
    `observe_after_transfer`, after it (an output with feedthrough then shows its new input)."""
    components, connections, _ = SYSTEMS[system]
    slaves = {}
    for comp, fmu, params in components:
        md, d = models[fmu]
        slaves[comp] = Heli(md, d, name=f"py_{system}_{comp}_{initial_transfer}").initialize(params)
    try:
        def read():
            return {(src, out): slaves[src].get([out])[0] for src, out, _, _ in connections}
        values = read() if initial_transfer else {(src, out): 0.0 for src, out, _, _ in connections}
        rows = []
        for k in range(len(times) - 1):
            for src, out, dst, inp in connections:
                slaves[dst].set(inp, float(values[(src, out)]))
            for comp, _, _ in components:
                slaves[comp].step(times[k + 1] - times[k], times[k])
            values = read()
            if observe_after_transfer:
                for src, out, dst, inp in connections:
                    slaves[dst].set(inp, float(values[(src, out)]))
                rows.append(read())
            else:
                rows.append(dict(values))
        return {f"{s}.{o}": np.array([r[(s, o)] for r in rows]) for s, o, _, _ in connections}
    finally:
        for s in slaves.values():
            s.close()


def signals(system):
    _, connections, _ = SYSTEMS[system]
    return [f"{s}.{o}" for s, o, _, _ in connections]


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_ssp_structure_as_fmpy_reads_it(system):
    from fmpy.ssp.ssd import read_ssd
    ssp = DIST / f"{system}.ssp"
    assert ssp.is_file(), "run scripts/build-fmu"
    ssd = read_ssd(str(ssp))  # validates against the SSP 1.0 schema
    components, connections, stop = SYSTEMS[system]
    assert sorted(c.name for c in ssd.system.elements) == sorted(c for c, _, _ in components)
    assert len(ssd.system.connections) == len(connections)
    # the component-level values (libcosim's, ecos's) and the system-level .ssv (FMPy's) agree
    bound = {}
    for c in ssd.system.elements:
        for b in c.parameterBindings:
            for ps in b.parameterValues:
                assert ps.name == build_ssp.PARAMETER_SET
                bound.update({f"{c.name}.{p.name}": p.value for p in ps.parameters})
    want = {f"{c}.{p}": v for c, _, params in components for p, v in params.items()}
    assert {k: float(v) for k, v in bound.items()} == want
    ssv = ssd.system.parameterBindings[0].parameterValues[0]
    assert {p.name: float(p.value) for p in ssv.parameters} == want


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_fmpy_runs_the_ssp_like_the_python_master(models, system):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv
    ssp = str(DIST / f"{system}.ssp")
    params = read_ssv(ssp, resource="resources/parameters.ssv")
    r = simulate_ssp(ssp, stop_time=N * H - H / 2, step_size=H, parameter_set=params)
    assert len(r) == N
    times = [0.0]
    for _ in range(N):
        times.append(times[-1] + H)  # FMPy's time += step_size
    ref = python_master(models, system, times, initial_transfer=False)
    for name in signals(system):
        assert np.array_equal(r[name], ref[name]), name
    assert np.ptp(ref["shear.wind_north"]) > 1.0, "the shear blew"


def libcosim_run(system, names):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.WARNING)
    d = tempfile.mkdtemp(prefix="ssp_libcosim_")
    try:
        zipfile.ZipFile(DIST / f"{system}.ssp").extractall(d)
        ex = CosimExecution.from_ssp_file(d, step_size=10_000_000)  # 0.01 s in ns
        observer = CosimObserver.create_last_value()
        assert ex.add_observer(observer)
        where = {}
        for name in names:
            comp, var = name.split(".")
            idx = ex.slave_index_from_instance_name(comp)
            ref = next(v.reference for v in ex.slave_variables(idx) if v.name.decode() == var)
            where[name] = (idx, ref)
        rows = []
        for k in range(N):
            assert ex.step(1), f"libcosim step {k}"
            rows.append([observer.last_real_values(i, [r])[0] for i, r in where.values()])
        return {n: np.array(col) for n, col in zip(names, np.array(rows).T)}
    finally:
        shutil.rmtree(d, ignore_errors=True)


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_libcosim_runs_the_ssp_like_the_python_master(models, system):
    names = signals(system) + ["heli.initial_airspeed"]
    y = libcosim_run(system, names)
    # the SSP's parameter values reached the FMU
    assert np.all(y["heli.initial_airspeed"] == SYSTEMS[system][0][0][2]["initial_airspeed"])
    times = [(k * 10_000_000) / 1e9 for k in range(N + 1)]
    ref = python_master(models, system, times, initial_transfer=True)
    for name in signals(system):
        assert np.array_equal(y[name], ref[name]), name


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_ecos_runs_the_ssp_with_its_named_parameter_set(models, system):
    ecospy = pytest.importorskip("ecospy", reason="ecospy (requirements.txt) needs the system's libtbb12")
    names = signals(system)
    sim = ecospy.EcosSimulation(step_size=H, ssp_path=str(DIST / f"{system}.ssp"))
    try:
        assert sim.init(parameter_set=build_ssp.PARAMETER_SET)
        assert sim.get_real("heli::initial_altitude") == SYSTEMS[system][0][0][2]["initial_altitude"]
        rows = []
        for _ in range(N):
            sim.step(1)
            rows.append([sim.get_real(n.replace(".", "::")) for n in names])
        times = [sim.get_time()]
    finally:
        sim.terminate()
        sim.free()
    y = {n: np.array(col) for n, col in zip(names, np.array(rows).T)}
    assert times[0] == pytest.approx(N * H, rel=1e-12)
    grid = [0.0]
    for _ in range(N):
        grid.append(grid[-1] + H)
    # ecos transfers the connections right after each step, before it is observed
    ref = python_master(models, system, grid, initial_transfer=True, observe_after_transfer=True)
    for name in names:
        assert np.array_equal(y[name], ref[name]), name
