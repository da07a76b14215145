#!/usr/bin/env python3
"""Root locus over airspeed from `heli linearize`'s DIR/modes.csv: writes DIR/modes.png.

Left: every eigenvalue (the flap modes reach tens of rad/s); right: the flight-mechanics modes
(|lambda| < 3 rad/s), labelled with the name of the mode at the highest speed. Colour: airspeed.
Needs numpy and matplotlib (scripts/setup-venv).

    scripts/plot_modes.py DIR
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(d):
    d = pathlib.Path(d)
    with open(d / "modes.csv") as f:
        rows = list(csv.DictReader(f))
    v = np.array([float(r["speed_m_s"]) for r in rows])
    re = np.array([float(r["real"]) for r in rows])
    im = np.array([float(r["imag"]) for r in rows])
    names = [r["mode"] for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(14, 6))
    kt = v / (1852.0 / 3600.0)
    for ax, lim in zip(axes, (None, 3.0)):
        sel = np.ones(len(v), bool) if lim is None else np.hypot(re, im) < lim
        for sign in (1, -1):
            sc = ax.scatter(re[sel], sign * im[sel], c=kt[sel], cmap="viridis", s=14, vmin=kt.min(), vmax=kt.max())
        ax.axvline(0.0, color="k", lw=0.8)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("real part, 1/s")
        ax.set_ylabel("imaginary part, rad/s")
        ax.grid(alpha=0.3)
        if lim is None:
            ax.set_title("all modes (flap, inflow, body)")
        else:
            ax.set_title(f"flight-mechanics modes, |λ| < {lim:g} rad/s")
            top = v.max()
            for i in np.flatnonzero(sel & (v == top)):
                ax.annotate(names[i], (re[i], im[i]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    fig.colorbar(sc, ax=axes, label="airspeed, kt")
    fig.suptitle(f"Root locus over airspeed ({kt.min():.0f}-{kt.max():.0f} kt), from {d / 'modes.csv'}")
    fig.savefig(d / "modes.png", dpi=110)
    print(d / "modes.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
