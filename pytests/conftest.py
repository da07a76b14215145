"""Shared pieces of the HeliElastic FMU test harness.

Every test loads the packaged FMU, dist/HeliElastic.fmu (built by scripts/build-fmu), or the file
named by the environment variable HELI_FMU. A missing FMU is an error, never a skip.
"""
import os
import pathlib
import shutil
import tempfile

import numpy as np
import pytest

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy import calloc, free

ROOT = pathlib.Path(__file__).resolve().parent.parent
FMU_PATH = pathlib.Path(os.environ.get("HELI_FMU", ROOT / "dist" / "HeliElastic.fmu"))

# the outputs the FMU must have (fixed names of the interface)
OUTPUTS = (
    "u v w p q r phi theta psi north east altitude vertical_speed airspeed "
    "beta0 beta1c beta1s lambda0 lambda1c lambda1s thrust main_rotor_power "
    "rotor_X rotor_Y rotor_Z rotor_L rotor_M rotor_N theta0_main A1c B1c theta0_tail "
    "collective_pct lateral_pct longitudinal_pct pedal_pct"
).split()
INPUTS = (
    "collective_delta lateral_delta longitudinal_delta pedal_delta wind_north wind_east wind_down"
).split()

# Small rotor discretisation for the tests that do not need the defaults (speed on 2 cores).
# 100 kt in m/s (1 kt = 1852 m per hour), the FMU's default initial_airspeed
KNOT = 1852 / 3600  # m/s, as src/vocabulary/units.rs
KT100 = 100 * KNOT
FAST = {"Nr": 5, "Nw": 12, "elastic_blade": False}


def pytest_configure(config):
    if not FMU_PATH.is_file():
        raise pytest.UsageError(f"{FMU_PATH} does not exist: run scripts/build-fmu first")


@pytest.fixture(scope="session")
def fmu_path():
    return str(FMU_PATH)


@pytest.fixture(scope="session")
def md():
    return read_model_description(str(FMU_PATH))


@pytest.fixture(scope="session")
def unzipdir():
    d = extract(str(FMU_PATH), unzipdir=tempfile.mkdtemp(prefix="heli_fmu_"))
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def models():
    """{name: (md, unzipdir)} of dist/HeliElastic.fmu (or HELI_FMU), dist/WindShear.fmu and
    dist/RateDamper.fmu, each extracted once."""
    out, dirs = {}, []
    for ident in ("HeliElastic", "WindShear", "RateDamper"):
        path = FMU_PATH if ident == "HeliElastic" else ROOT / "dist" / f"{ident}.fmu"
        assert path.is_file(), f"{path} is missing: run scripts/build-fmu"
        d = extract(str(path), unzipdir=tempfile.mkdtemp(prefix=f"{ident}_"))
        dirs.append(d)
        out[ident] = (read_model_description(str(path)), d)
    yield out
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def variables(md):
    return {v.name: v for v in md.modelVariables}


# FMPy's native logger proxy (fmpy.logging.addLoggerProxy) formats the printf-style message and
# forwards it to ONE process-wide Python logger, the last one registered. So there is one logger for
# all instances here, which routes each message by the instance name to its Heli.
_ROUTES = {}
UNROUTED = []


def _route(env, instance, status, category, message):
    name = (instance or b"").decode("utf-8", "replace")
    entry = (status, (category or b"").decode("utf-8", "replace"), (message or b"").decode("utf-8", "replace"))
    heli = _ROUTES.get(name)
    (heli.messages if heli is not None else UNROUTED).append(entry)


_LOGGER = fmi2CallbackLoggerTYPE(_route)


class Heli:
    """One FMU2Slave instance with its log messages captured.

    messages: list of (status, category, message) the FMU sent to the logger callback.
    """

    _count = 0

    def __init__(self, md, unzipdir, name=None):
        Heli._count += 1
        name = name or f"heli{Heli._count}"
        assert name not in _ROUTES, f"instance name {name} in use"
        self.name = name
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.messages = []
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = _LOGGER
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        from ctypes import byref
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(self._callbacks))
        _ROUTES[name] = self
        self.fmu.instantiate(loggingOn=True, callbacks=self._callbacks)
        self.time = 0.0

    def log_text(self):
        return "\n".join(m for _, _, m in self.messages)

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "String":
            self.fmu.setString([v.valueReference], [str(value)])
        else:
            raise TypeError(v.type)

    def initialize(self, start_values=None, start_time=0.0):
        for k, val in (start_values or {}).items():
            self.set(k, val)
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start_time
        return self

    def get(self, names=OUTPUTS):
        vals = self.fmu.getReal([self.vr(n) for n in names])
        return np.array(vals, dtype=float)

    def step(self, h, t=None):
        t = self.time if t is None else t
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        self.time = t + h

    def close(self):
        try:
            self.fmu.terminate()
        except FMICallException:
            pass
        self.fmu.freeInstance()
        _ROUTES.pop(self.name, None)


@pytest.fixture
def make_heli(md, unzipdir):
    made = []

    def make(name=None):
        h = Heli(md, unzipdir, name)
        made.append(h)
        return h

    yield make
    for h in made:
        try:
            h.close()
        except Exception:
            pass


def run_fixed_steps(heli, h, n, inputs=None, names=OUTPUTS):
    """n doStep calls of size h at t_k = t0 + k*h; inputs(t) -> dict set before each step.
    Returns (times, outputs[n+1, len(names)]) including the initial point."""
    t0 = heli.time
    out = [heli.get(names)]
    times = [t0]
    for k in range(n):
        t = t0 + k * h
        if inputs:
            for name, val in inputs(t).items():
                heli.set(name, val)
        heli.step(h, t)
        out.append(heli.get(names))
        times.append(t0 + (k + 1) * h)
    return np.array(times), np.array(out)


def assert_close_rel(a, b, rtol, names=OUTPUTS, what=""):
    """Element-wise |a-b| <= rtol * max(|a|,|b|, scale) with a per-variable scale (max |value| of the
    trajectory, at least 1e-6) so that variables crossing zero are compared sensibly."""
    a = np.asarray(a)
    b = np.asarray(b)
    assert a.shape == b.shape
    scale = np.maximum(np.max(np.abs(a), axis=0), 1e-6)
    err = np.abs(a - b) / scale
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err[worst] <= rtol, (
        f"{what}: {names[worst[1]]} at row {worst[0]}: {a[worst]!r} vs {b[worst]!r} "
        f"(relative {err[worst]:.3e} > {rtol:g})"
    )
