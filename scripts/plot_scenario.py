#!/usr/bin/env python3
"""Plots of a `heli simulate` scenario: python scripts/plot_scenario.py SCENARIO DIR.

Reads every DIR/*.csv written by `heli simulate`, writes DIR/SCENARIO.png (the paper's figure)
and DIR/summary.csv (oscillation amplitudes, dominant frequencies and settling times; the
definitions are in scripts/studies_lib.py and docs/results.md).
"""
import glob
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import studies_lib as L  # noqa: E402

# case order and disturbance onset of each scenario (src/bin/heli/simulate.rs)
SCENARIOS = {
    "collective-step": dict(order=["elastic", "rigid"], t0=1.0,
                            keys=["collective_pct", "vertical_speed", "phi", "p", "theta", "q", "psi", "r"],
                            title="Collective step +0.5 in (+5 %) at 1 s, 100 kt, 1600 m (paper Figs. 7-8)"),
    "wind-shear": dict(order=["elastic_46.39", "elastic_149.15", "rigid"], t0=0.5,
                       keys=["vertical_speed", "theta", "psi", "phi", "q", "r", "p"],
                       title="Wind shear W20 = 1 m/s, z0 = 0.61 m from 0.5 s, 252 km/h, 600 m (paper Fig. 9)"),
}


def load(folder, order):
    found = {os.path.splitext(os.path.basename(p))[0]: p for p in glob.glob(os.path.join(folder, "*.csv"))
             if os.path.basename(p) != "summary.csv"}
    labels = [c for c in order if c in found] + sorted(c for c in found if c not in order)
    return [(c, L.read_csv(found[c])) for c in labels]


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    name, folder = argv[1], argv[2]
    spec = SCENARIOS.get(name, dict(order=[], t0=0.0, keys=["vertical_speed", "phi", "theta", "psi", "p", "q", "r"],
                                    title=name))
    cases = [(c, d) for c, d in load(folder, spec["order"]) if d]
    if not cases:
        print(f"plot_scenario: no CSVs in {folder}", file=sys.stderr)
        return 1
    png = os.path.join(folder, f"{name}.png")
    L.plot_cases(cases, spec["keys"], spec["title"], png, t0=spec["t0"])
    # angles and rates of the wind shear also as separate, smaller figures
    if name == "wind-shear":
        L.plot_cases(cases, ["vertical_speed", "psi"], "Wind shear: vertical speed and yaw angle",
                     os.path.join(folder, "wind-shear-vz-psi.png"), t0=spec["t0"])
    rows = L.scenario_summary(cases, spec["t0"])
    L.write_csv(os.path.join(folder, "summary.csv"), L.SUMMARY_HEADER, rows)
    print(f"plot_scenario: {png} and {os.path.join(folder, 'summary.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
