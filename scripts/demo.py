#!/usr/bin/env python3
"""HeliElastic demo: trim at 100 kt, +5 % collective step at 1 s, 10 s, elastic vs rigid blades,
and the same step with the RateDamper FMU closing the loop on p, q, r (co-simulation).

Loads dist/HeliElastic.fmu (and dist/RateDamper.fmu) with FMPy and writes into results/demo/:
  elastic.csv, rigid.csv            all outputs every 0.01 s
  attitudes.png rates.png vertical_speed.png rotor_forces.png
  rate_damper.csv                   HeliElastic + RateDamper (elastic blades), outputs and stick commands
  rate_damper.png                   open loop (elastic.csv) vs closed loop
usage: scripts/demo.py [--fmu FMU] [--damper FMU] [--out DIR] [--stop 10]
"""
import argparse
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.util import write_csv  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import coupling  # noqa: E402

STICKS = ["lateral_delta", "longitudinal_delta", "pedal_delta"]
KNOT = 1852 / 3600  # m/s, exact (the library's helielastic::units::KNOT)
AIRSPEED = 100 * KNOT  # 100 kt = 51.444 m/s, the paper's collective-step case (as `heli simulate collective-step`)


def run(fmu, elastic, stop, step_time, step_pct):
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    # every input gets a column (zeros but collective_delta), so FMPy does not warn about missing ones
    sig = np.zeros(4, dtype=[("time", np.float64)] + [(n, np.float64) for n in inputs])
    sig["time"] = [0.0, step_time, step_time, stop]
    sig["collective_delta"] = [0.0, 0.0, step_pct, step_pct]
    t0 = time.perf_counter()
    res = simulate_fmu(
        fmu,
        start_values={"initial_airspeed": AIRSPEED, "elastic_blade": elastic},
        input=sig,
        stop_time=stop,
        output_interval=0.01,
        output=outputs,
    )
    return res, time.perf_counter() - t0


def run_closed_loop(fmu, damper_fmu, stop, step_time, step_pct):
    """HeliElastic (elastic blades) + RateDamper (default gains), Gauss-Seidel coupling, 0.01 s:
    p, q, r -> RateDamper -> lateral/longitudinal/pedal_delta. A structured array like
    simulate_fmu's, with the damper's commands as extra columns."""
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    t0 = time.perf_counter()
    heli = coupling.Slave(fmu, "heli", {"initial_airspeed": AIRSPEED, "elastic_blade": True})
    damper = coupling.Slave(damper_fmu, "damper")
    conn = [(heli, x, damper, x) for x in ("p", "q", "r")] + [(damper, u, heli, u) for u in STICKS]
    step = lambda t: [(heli, "collective_delta", step_pct if t >= step_time - 1e-9 else 0.0)]  # noqa: E731
    times = coupling.grid(0.01, int(round(stop / 0.01)))
    rows = coupling.run([heli, damper], conn, times, [(heli, outputs), (damper, STICKS)], inputs=step)
    heli.close()
    damper.close()
    res = np.zeros(len(times), dtype=[("time", np.float64)] + [(n, np.float64) for n in outputs + STICKS])
    res["time"] = times
    for cols, y in ((outputs, rows[id(heli)]), (STICKS, rows[id(damper)])):
        for j, n in enumerate(cols):
            res[n] = y[:, j]
    return res, time.perf_counter() - t0


def plot(runs, panels, title, path):
    """panels: list of (output name, axis unit, scale factor from SI)."""
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8, 2.2 * len(panels)), squeeze=False)
    for ax, (name, unit, scale) in zip(axes[:, 0], panels):
        for label, res in runs.items():
            ax.plot(res["time"], res[name] * scale, label=label)
        ax.set_ylabel(f"{name} ({unit})")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    axes[0, 0].set_title(title, fontsize=10)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "dist" / "HeliElastic.fmu"))
    ap.add_argument("--damper", default=str(ROOT / "dist" / "RateDamper.fmu"))
    ap.add_argument("--out", default=str(ROOT / "results" / "demo"))
    ap.add_argument("--stop", type=float, default=10.0)
    ap.add_argument("--step-time", type=float, default=1.0)
    ap.add_argument("--step-pct", type=float, default=5.0, help="collective step, %% of travel (5 = 0.5 in)")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    runs = {}
    for label, elastic in (("elastic", True), ("rigid", False)):
        res, wall = run(a.fmu, elastic, a.stop, a.step_time, a.step_pct)
        runs[label] = res
        write_csv(str(out / f"{label}.csv"), res)
        print(f"demo: {label:7s} blades: {a.stop:g} s simulated in {wall:.2f} s wall "
              f"(real-time factor {a.stop / wall:.1f}); final vertical_speed "
              f"{res['vertical_speed'][-1]:+.3f} m/s", file=sys.stderr)

    title = f"UH-60A, 100 kt trim, +{a.step_pct:g} % collective at {a.step_time:g} s"
    deg = 180.0 / np.pi
    plot(runs, [(n, "deg", deg) for n in ("phi", "theta", "psi")], "Attitudes: " + title, out / "attitudes.png")
    plot(runs, [(n, "deg/s", deg) for n in ("p", "q", "r")], "Body rates: " + title, out / "rates.png")
    plot(runs, [("vertical_speed", "m/s", 1.0), ("altitude", "m", 1.0)], "Vertical motion: " + title,
         out / "vertical_speed.png")
    plot(runs, [(n, "kN", 1e-3) for n in ("thrust", "rotor_X", "rotor_Y", "rotor_Z")],
         "Main-rotor forces: " + title, out / "rotor_forces.png")

    closed, wall = run_closed_loop(a.fmu, a.damper, a.stop, a.step_time, a.step_pct)
    write_csv(str(out / "rate_damper.csv"), closed)
    excursion = {n: np.ptp(runs["elastic"][n]) / np.ptp(closed[n]) for n in ("phi", "theta", "psi")}
    print(f"demo: RateDamper closed loop: {a.stop:g} s in {wall:.2f} s wall; attitude excursions "
          f"open/closed: " + ", ".join(f"{n} {r:.1f}x" for n, r in excursion.items()), file=sys.stderr)
    loop = {"open loop": runs["elastic"], "RateDamper": closed}
    plot(loop, [(n, "deg", deg) for n in ("phi", "theta", "psi")] + [(n, "deg/s", deg) for n in ("p", "q", "r")]
         + [("vertical_speed", "m/s", 1.0)],
         "HeliElastic + RateDamper FMU (elastic blades): " + title, out / "rate_damper.png")
    print(out)


if __name__ == "__main__":
    main()
