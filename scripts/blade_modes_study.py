#!/usr/bin/env python3
"""The blade-modes study (run through scripts/blade-modes-study): the fan plots that
`heli blade-modes` wrote into results/blade-modes/ against the Bowen-Davies UH-60A fan plot
(data/reference/uh60a_fanplot_bowen_davies.csv), a figure (results/blade-modes/fan-plot.png, copied
to docs/figures/blade-modes-fan-plot.png) and the section "Blade modes" of docs/results.md.

Every number of the section comes from this run's CSVs; the 3 % criterion is issue 12's."""
import csv
import json
import math
import os
import re
import shutil
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "results", "blade-modes")
DATA = os.path.join(ROOT, "data", "reference", "uh60a_fanplot_bowen_davies.csv")
DOC = os.path.join(ROOT, "docs", "results.md")
FIG = os.path.join(ROOT, "docs", "figures", "blade-modes-fan-plot.png")
OMEGA0 = 27.0        # rad/s, the data's nominal rotor speed
CRITERION = 0.03     # issue 12: modes 1-3 within 3 % at the operating speed
BEGIN = "<!-- generated: blade-modes; by: scripts/blade-modes-study -->"
END = "<!-- end generated: blade-modes -->"
COMMANDS = [
    "heli blade-modes --root hinged --rotor-speed 27 --modes 4 --fan-plot 0:1.2:0.05 --integrals",
    "heli blade-modes --root clamped --blade-frequency 0 --rotor-speed 27 --modes 4 --fan-plot 0:1.2:0.05",
    "heli blade-modes --root clamped --blade-frequency 46.39 --rotor-speed 26.83 --modes 4 --fan-plot 0:1.2:0.05",
]


def fan(name):
    """{(ratio, mode): row} of a `heli blade-modes --fan-plot` CSV."""
    with open(os.path.join(OUT, name)) as f:
        return {(round(float(r["rotor_speed_ratio"]), 4), int(r["mode"])): r for r in csv.DictReader(f)}


def summary(name):
    """(elements, EI scale) from the summary line `heli blade-modes` wrote on stderr."""
    text = open(os.path.join(OUT, name)).read()
    m = re.search(r"(\d+) elements, EI scale ([0-9.eE+-]+)", text)
    return int(m.group(1)), float(m.group(2))


def rigid_blade():
    """GenHel's rigid blade of the bundled aircraft file: (Iβ, Sβ, ω/Ω at Ω0)."""
    with open(os.path.join(ROOT, "resources", "uh60a.json")) as f:
        mr = json.load(f)["main_rotor"]
    rb = mr["rigid_blade"]
    i_b, s_b = rb["i_beta_kg_m2"], rb["s_beta_kg_m"]
    return i_b, s_b, math.sqrt(1.0 + mr["hinge_offset_m"] * s_b / i_b + rb["spring_n_m_per_rad"] / (i_b * OMEGA0**2))


def hz(row):
    return float(row["frequency_rad_s"]) / (2 * math.pi)


def bowen_davies():
    with open(DATA) as f:
        lines = f.read().splitlines()
    rows = list(csv.DictReader(lines[1:]))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def pct(a, b):
    return 100.0 * (a / b - 1.0)


def main():
    hinged, own, paper = fan("hinged.csv"), fan("clamped-own.csv"), fan("clamped-46.39.csv")
    data = bowen_davies()
    ratios = sorted({x for x, _ in hinged})
    modes = sorted({m for _, m in hinged})
    at1 = next(d for d in data if d["Omega_over_Omega0"] == 1.0)

    # the figure
    fig, ax = plt.subplots(figsize=(8, 6))
    per_rev = [x * OMEGA0 / (2 * math.pi) for x in ratios]
    for n in range(1, 9):
        ax.plot(ratios, [n * p for p in per_rev], color="0.85", lw=0.8, zorder=0)
        ax.text(1.2, n * per_rev[-1], f"{n}/rev", fontsize=7, color="0.5", va="center")
    for m in modes:
        ax.plot(ratios, [hz(hinged[(x, m)]) for x in ratios], "C0-", lw=1.6, label="hinged (model)" if m == 1 else None)
        ax.plot(ratios, [hz(own[(x, m)]) for x in ratios], "C2--", lw=1.0,
                label="clamped, own EI (model)" if m == 1 else None)
    xs = [d["Omega_over_Omega0"] for d in data]
    marks = dict(flap1_Hz="o", flap2_Hz="s", flap3_Hz="^", flap4_Hz="v", flap5_Hz="D", lag1_Hz="x", torsion1_Hz="+")
    for key, mk in marks.items():
        flap = key.startswith("flap")
        ax.plot(xs, [d[key] for d in data], mk, ms=5, mfc="none", color="C3" if flap else "0.4",
                label=f"Bowen-Davies {key[:-3]}")
    ax.set_xlim(0, 1.25)
    ax.set_ylim(0, 40)
    ax.set_xlabel("rotor speed Ω/Ω0 (Ω0 = 27 rad/s)")
    ax.set_ylabel("frequency, Hz")
    ax.set_title("UH-60A blade flap modes: heli blade-modes vs Bowen-Davies")
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    png = os.path.join(OUT, "fan-plot.png")
    fig.savefig(png, dpi=90)
    os.makedirs(os.path.dirname(FIG), exist_ok=True)
    shutil.copyfile(png, FIG)

    # the comparison at the operating speed
    pairs = [(1, "flap1_Hz"), (2, "flap2_Hz"), (3, "flap3_Hz"), (4, "flap4_Hz"), (4, "flap5_Hz")]
    lines = [
        "| model mode (hinged) | model Hz | model per rev | Bowen-Davies | data Hz | difference | within 3 % |",
        "|---|---|---|---|---|---|---|",
    ]
    verdict = {}
    for m, key in pairs:
        f, d = hz(hinged[(1.0, m)]), at1[key]
        ok = abs(f / d - 1.0) <= CRITERION
        if m <= 3:
            verdict[m] = (f, d, ok)
        judged = ("yes" if ok else "no") if m <= 3 else "(not in the criterion)"
        lines.append(f"| {m} | {f:.3f} | {float(hinged[(1.0, m)]['per_rev']):.3f} | {key[:-3]} | {d:.3f} | "
                     f"{pct(f, d):+.1f} % | {judged} |")
    table = "\n".join(lines)

    # over the data's rotor speeds, modes 1-3
    rows = ["| Ω/Ω0 | mode 1 vs flap1 | mode 2 vs flap2 | mode 3 vs flap3 |", "|---|---|---|---|"]
    for d in data:
        x = round(d["Omega_over_Omega0"], 4)
        cells = []
        for m, key in [(1, "flap1_Hz"), (2, "flap2_Hz"), (3, "flap3_Hz")]:
            f = hz(hinged[(x, m)])
            cells.append(f"{f:.3f} / {d[key]:.3f} Hz" + (f" ({pct(f, d[key]):+.1f} %)" if f > 0 else ""))
        rows.append(f"| {x:.1f} | " + " | ".join(cells) + " |")
    sweep = "\n".join(rows)

    # non-rotating elastic modes: stiffness of the data set against the data
    nr = [(m, key) for m, key in [(2, "flap2_Hz"), (3, "flap3_Hz"), (4, "flap5_Hz")]]
    at0 = next(d for d in data if d["Omega_over_Omega0"] == 0.0)
    nonrot = ", ".join(f"mode {m} {hz(hinged[(0.0, m)]):.2f} Hz vs {key[:-3]} {at0[key]:.2f} Hz "
                       f"({pct(hz(hinged[(0.0, m)]), at0[key]):+.0f} %)" for m, key in nr)

    # Southwell-type split at the operating speed: omega^2 = omega_0^2 + rotation part
    def rot_part(f1, f0):
        return (f1 * f1 - f0 * f0) / (OMEGA0 / (2 * math.pi)) ** 2
    k_model = rot_part(hz(hinged[(1.0, 3)]), hz(hinged[(0.0, 3)]))
    k_data = rot_part(at1["flap3_Hz"], at0["flap3_Hz"])

    r1 = hinged[(1.0, 1)]
    integrals = (f"generalized mass ∫mφ² = {float(r1['generalized_mass_kg_m2']):.1f} kg m², "
                 f"∫mφ = {float(r1['s0_kg_m']):.2f} kg m, ∫mφr = {float(r1['s1_kg_m2']):.1f} kg m²")

    met = [m for m, (_, _, ok) in verdict.items() if ok]
    unmet = [m for m, (_, _, ok) in verdict.items() if not ok]
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip() or "unknown"
    paper1 = paper[(1.0, 1)]
    elements, _ = summary("hinged.log")
    _, paper_scale = summary("clamped-46.39.log")
    i_b, s_b, rigid_per_rev = rigid_blade()
    own1 = own[(1.0, 1)]
    body = f"""## Blade modes: the UH-60A fan plot against Bowen-Davies (issue 12)

Generated by `scripts/blade-modes-study` (code at commit {commit}); CSVs and the full-size figure in
`results/blade-modes/` (gitignored). The commands (Ω0 = 27 rad/s, the data's nominal speed):

```
{COMMANDS[0]}
{COMMANDS[1]}
{COMMANDS[2]}
```

The blade is the aircraft file's 22-bay structural distribution (Davis 1981, via SONATA), hinged
at the file's 0.381 m flap hinge without a hinge spring (the file's
`main_rotor.rigid_blade.spring_n_m_per_rad` = 0), its own EI (`--blade-frequency 0`, the hinged
default), {elements} elements (docs/model.md §3). The data are Bowen-Davies' coupled flap-lag-torsion fan
plot as digitised by SONATA (`data/reference/uh60a_fanplot_bowen_davies.csv`, curves flap1-flap5,
lag1, torsion1; about 1 % digitising accuracy).

![fan plot](figures/blade-modes-fan-plot.png)

At the operating speed (Ω/Ω0 = 1):

{table}

Issue 12's criterion (modes 1-3 within 3 % at the operating speed, compared with the data's flap1,
flap2, flap3): **met for mode{'s' if len(met) != 1 else ''} {', '.join(map(str, met)) or 'none'}**"""
    if unmet:
        f3, d3, _ = verdict[unmet[0]]
        body += f""", **not met for mode{'s' if len(unmet) > 1 else ''} {', '.join(map(str, unmet))}** ({pct(f3, d3):+.1f} %).

Why mode 3 misses (evidence from this run):
- At rest the model's elastic modes are all stiffer than the data: {nonrot}. The structural data
  set (a predesign distribution) is stiffer, relative to its mass, than Bowen-Davies' blade model;
  rotation hides it in modes 1-2, whose frequencies at Ω0 are mostly centrifugal.
- Mode 3's rotational part at Ω0, (ω² − ω0²)/Ω0², is {k_model:.1f} in the model and {k_data:.1f} in the
  data: the data's flap3 also stiffens less with rotation. Near Ω0 it approaches the data's next
  curve (flap4, {at1['flap4_Hz']:.2f} Hz, which barely stiffens with rotation from
  {at0['flap4_Hz']:.2f} Hz at rest and is more likely a lag or coupled mode) and torsion1
  ({at1['torsion1_Hz']:.2f} Hz): coupling a flap-only beam cannot have.
- The model's mode 4 lies near the data's flap5, not flap4 (table above)."""
    else:
        body += "."
    body += f"""

Over the data's rotor speeds (model / data):

{sweep}

Below Ω/Ω0 ≈ 0.3 the data's flap1 keeps a non-rotating frequency ({at0['flap1_Hz']:.2f} Hz at rest), a root
restraint the pinned model without a hinge spring does not have.

Hinged mode 1 is the rigid flap: {float(r1['per_rev']):.4f}/rev at Ω0, with {integrals} (the
GenHel rigid blade of the aircraft file: Iβ = {i_b:.1f} kg m², Sβ = {s_b:.2f} kg m, {rigid_per_rev:.4f}/rev). For comparison, the
clamped blade with its own EI has its first mode at {float(own1['per_rev']):.3f}/rev (a hingeless rotor's
range), and the paper's clamped blade (`--blade-frequency 46.39` at 26.83 rad/s, EI × {paper_scale:.2f}) at
{float(paper1['per_rev']):.3f}/rev with its second mode at {float(paper[(1.0, 2)]['per_rev']):.2f}/rev."""
    write_section(body)
    print(f"blade-modes-study: {FIG}, section 'Blade modes' of {DOC}; criterion met for modes {met}, not for {unmet}")


def write_section(body):
    """Replaces the section between BEGIN and END in docs/results.md, or appends it."""
    text = open(DOC).read() if os.path.exists(DOC) else ""
    block = f"{BEGIN}\n{body.rstrip()}\n{END}"
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: block, text)
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    with open(DOC, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
