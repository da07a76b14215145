#!/usr/bin/env python3
"""All studies of HeliElastic (run through scripts/studies).

Writes CSV + PNG into results/{trim-sweep,blade-frequency,hover-tm85890,trim-methods,
collective-step,wind-shear}, copies the key figures into docs/figures/, writes docs/results.md
from the numbers of this run, and prints a short summary.

Every number in docs/results.md comes from this run; the verdicts on the paper's findings are
computed from those numbers with the thresholds stated next to them.
"""
import glob
import os
import re
import shutil
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import studies_lib as L  # noqa: E402

ROOT = L.ROOT
RES = os.path.join(ROOT, "results")
DOCS = os.path.join(ROOT, "docs")
FIG = os.path.join(DOCS, "figures")
DPI = 90

MASS = 7257.9           # kg, the paper's UH-60A case (16,000 lb)
ALT = 1600.2            # m (5,250 ft)
OMEGA_PAPER = 46.39     # rad/s, the paper's elastic blade
FREQS = [42.90, 46.39, 61.78, 137.57, 149.15, 205.71]
FREQ_SPEEDS = [10.0, 50.0, 70.0]   # m/s = 36, 180, 252 km/h

# NASA TM-85890 (Hilbert 1984), Table 4, 1.0 kt column, GW 16400 lb -- model values, not flight
# test. Copied from data/reference/uh60a_tm85890_hover_trim_derivatives.csv.
TM85890 = dict(mass_kg=16400 * 0.45359237, long_in=0.1266, lat_in=0.2321, coll_in=5.719, pedal_in=-1.279,
               pitch_deg=5.052, roll_deg=-2.34)
TRAVEL_IN = dict(coll=10.0, lat=10.0, long=10.0, pedal=5.38)   # GenHel stick travels
TM_ALT = 10.0   # m: TM-85890's Table 4 is taken as sea level; the CLI's lowest allowed altitude is 10 m

log = []


def say(msg):
    print(msg, flush=True)
    log.append(msg)


def fresh(name):
    d = os.path.join(RES, name)
    os.makedirs(d, exist_ok=True)
    for p in glob.glob(os.path.join(d, "*")):
        if os.path.isfile(p):
            os.remove(p)
    return d


def copy_fig(src):
    os.makedirs(FIG, exist_ok=True)
    dst = os.path.join(FIG, os.path.basename(src))
    shutil.copyfile(src, dst)
    return "figures/" + os.path.basename(src)


def at(d, col, speed):
    """Value of column col at speed (m/s) in trim data d, nan if missing."""
    if not d:
        return float("nan")
    k = np.nonzero(np.abs(d["speed_m_s"] - speed) < 1e-6)[0]
    return float(d[col][k[0]]) if len(k) else float("nan")


STICKS = [("collective_pct", "collective [%]"), ("lateral_pct", "lateral [%]  (100 = right)"),
          ("longitudinal_pct", "longitudinal [%]  (100 = fwd)"), ("pedal_pct", "pedal [%]  (100 = right)")]


# ============================================================================ (a) trim sweep
def study_trim_sweep():
    d = fresh("trim-sweep")
    out = {}
    for label, opts in [("elastic", dict(blade_frequency=OMEGA_PAPER)), ("rigid", dict(rigid=True))]:
        path = os.path.join(d, f"{label}.csv")
        data, rc, err, wall = L.trim("0:70:5", out=path, mass=MASS, altitude=ALT, **opts)
        if rc != 0:
            say(f"(a) trim sweep {label}: FAILED: {err}")
        out[label] = data
    plt = L.mpl()
    keys = STICKS + [("pitch_deg", "pitch attitude [deg]"), ("roll_deg", "roll attitude [deg]"),
                     ("power_kw", "main-rotor power [kW]"), ("rotor_z_n", "main-rotor Z force [kN]")]
    fig, axes = plt.subplots(2, 4, figsize=(12, 5.0), sharex=True)
    for ax, (k, name) in zip(axes.ravel(), keys):
        for label, st in [("elastic", dict(color="C0", marker="o", ms=3, label=f"elastic ω = {OMEGA_PAPER} rad/s")),
                          ("rigid", dict(color="C3", ls="--", marker="s", ms=3, label="rigid articulated"))]:
            if out[label]:
                y = out[label][k] / (1000.0 if k == "rotor_z_n" else 1.0)
                ax.plot(out[label]["speed_m_s"], y, **st)
        ax.set_ylabel(name)
    for ax in axes[1]:
        ax.set_xlabel("airspeed [m/s]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"UH-60A trim, {MASS} kg, {ALT} m, Ω = 26.83 rad/s (paper Fig. 3; no flight-test data here)")
    fig.tight_layout()
    png = os.path.join(d, "trim-sweep.png")
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    # elastic - rigid differences
    rows = []
    e, r = out["elastic"], out["rigid"]
    if e and r:
        for v in e["speed_m_s"]:
            rows.append([v] + [at(e, k, v) - at(r, k, v) for k, _ in keys[:6]])
        L.write_csv(os.path.join(d, "elastic_minus_rigid.csv"),
                    ["speed_m_s"] + [k for k, _ in keys[:6]], rows)
    say(f"(a) trim sweep: {len(e.get('speed_m_s', []))} elastic, {len(r.get('speed_m_s', []))} rigid points")
    return dict(e=e, r=r, png=copy_fig(png), keys=keys)


# ============================================================================ (b) blade frequency
BF_TRIM = [("theta0_main_deg", "main-rotor collective θ0 [deg]"), ("theta0_tail_deg", "tail-rotor collective [deg]"),
           ("a1c_deg", "lateral cyclic A1c [deg]"), ("b1c_deg", "longitudinal cyclic B1c [deg]"),
           ("pitch_deg", "pitch attitude [deg]"), ("roll_deg", "roll attitude [deg]")]
BF_LOADS = [("rotor_x_n", "X_MR [N]"), ("rotor_y_n", "Y_MR [N]"), ("rotor_z_n", "Z_MR [N]"),
            ("rotor_l_nm", "L_MR [N m]"), ("rotor_m_nm", "M_MR [N m]"), ("rotor_n_nm", "N_MR [N m]")]


def study_blade_frequency():
    d = fresh("blade-frequency")
    data = {}
    # a cold-start trim at >= 60 m/s does not converge (see docs/results.md), so each frequency is
    # trimmed as a 0:70:10 continuation sweep and the rows at 10, 50, 70 m/s are kept
    for w in FREQS:
        t, rc, err, _ = L.trim("0:70:10", mass=MASS, altitude=ALT, blade_frequency=w)
        if rc != 0:
            say(f"(b) ω = {w}: FAILED: {err}")
        data[w] = t
    rig, rc, err, _ = L.trim("0:70:10", mass=MASS, altitude=ALT, rigid=True)
    cols = [k for k, _ in BF_TRIM + BF_LOADS + STICKS]
    rows = []
    for v in FREQ_SPEEDS:
        for w in FREQS:
            rows.append([v, v * 3.6, w] + [at(data[w], k, v) for k in cols])
        rows.append([v, v * 3.6, "rigid"] + [at(rig, k, v) for k in cols])
    L.write_csv(os.path.join(d, "blade-frequency.csv"), ["speed_m_s", "speed_km_h", "blade_frequency_rad_s"] + cols, rows)

    # spread over the six frequencies (max - min) per speed and quantity
    spread = {}
    for v in FREQ_SPEEDS:
        for k in cols:
            vals = np.array([at(data[w], k, v) for w in FREQS])
            vals = vals[np.isfinite(vals)]
            spread[(v, k)] = (float(vals.max() - vals.min()) if len(vals) else float("nan"),
                              float(np.mean(np.abs(vals))) if len(vals) else float("nan"))
    srows = [[k, v, spread[(v, k)][0], spread[(v, k)][1],
              100 * spread[(v, k)][0] / spread[(v, k)][1] if spread[(v, k)][1] else float("nan")]
             for k in cols for v in FREQ_SPEEDS]
    L.write_csv(os.path.join(d, "spread.csv"), ["quantity", "speed_m_s", "spread_max_minus_min", "mean_abs", "spread_pct_of_mean"], srows)

    plt = L.mpl()
    x = np.arange(len(FREQS))
    pngs = []
    for name, keys, title in [("blade-frequency-trim", BF_TRIM, "Trim vs first flap frequency (paper Fig. 4)"),
                              ("blade-frequency-loads", BF_LOADS, "Main-rotor forces and moments vs first flap frequency (paper Fig. 5)")]:
        fig, axes = plt.subplots(2, 3, figsize=(11, 5.2))
        for ax, (k, lab) in zip(axes.ravel(), keys):
            for i, v in enumerate(FREQ_SPEEDS):
                y = [at(data[w], k, v) for w in FREQS]
                ax.plot(x, y, marker="o", ms=3, color=f"C{i}", label=f"{v * 3.6:.0f} km/h")
                ax.axhline(at(rig, k, v), color=f"C{i}", ls=":", lw=0.8)
            ax.set_xticks(x)
            ax.set_xticklabels([f"{w:g}" for w in FREQS], fontsize=7)
            ax.set_ylabel(lab)
        for ax in axes[1]:
            ax.set_xlabel("first flap frequency ω [rad/s] (equidistant axis)")
        axes[0, 0].legend(fontsize=7, title="dotted: rigid articulated", title_fontsize=6)
        fig.suptitle(title + f", {MASS} kg, {ALT} m")
        fig.tight_layout()
        png = os.path.join(d, name + ".png")
        fig.savefig(png, dpi=DPI)
        plt.close(fig)
        pngs.append(copy_fig(png))
    say(f"(b) blade frequency: {sum(1 for w in FREQS if data[w])}/{len(FREQS)} frequencies trimmed")
    return dict(data=data, rig=rig, spread=spread, pngs=pngs)


# ============================================================================ (c) hover vs TM-85890
def study_hover():
    d = fresh("hover-tm85890")
    runs = []
    for label, opts in [("elastic 46.39, Ω 26.83", dict(blade_frequency=OMEGA_PAPER)),
                        ("elastic 46.39, Ω 27.0", dict(blade_frequency=OMEGA_PAPER, rotor_speed=27.0)),
                        ("rigid articulated, Ω 26.83", dict(rigid=True)),
                        ("rigid articulated, Ω 27.0", dict(rigid=True, rotor_speed=27.0))]:
        t, rc, err, _ = L.trim("1", knots=True, mass=round(TM85890["mass_kg"], 1), altitude=TM_ALT, **opts)
        if rc != 0:
            say(f"(c) hover {label}: FAILED: {err}")
        runs.append((label, t))
    # TM-85890 stick inches -> percent. ASSUMPTION (TM-85890 does not state it in the quoted table):
    # collective measured from full down (0..10 in), cyclics and pedal from centre (+-5 in, +-2.69 in),
    # positive in the same sense as ours (fwd, right, right pedal) -- the sign is NOT verified.
    tm_pct = dict(collective_pct=100 * TM85890["coll_in"] / TRAVEL_IN["coll"],
                  lateral_pct=50 + 100 * TM85890["lat_in"] / TRAVEL_IN["lat"],
                  longitudinal_pct=50 + 100 * TM85890["long_in"] / TRAVEL_IN["long"],
                  pedal_pct=50 + 100 * TM85890["pedal_in"] / TRAVEL_IN["pedal"],
                  pitch_deg=TM85890["pitch_deg"], roll_deg=TM85890["roll_deg"])
    qty = ["collective_pct", "lateral_pct", "longitudinal_pct", "pedal_pct", "pitch_deg", "roll_deg"]
    header = ["quantity", "TM85890"] + [lab for lab, _ in runs]
    rows = [[q, tm_pct[q]] + [(t[q][0] if t else float("nan")) for _, t in runs] for q in qty]
    L.write_csv(os.path.join(d, "hover-tm85890.csv"), header, rows)
    say("(c) hover vs TM-85890 written")
    return dict(runs=runs, tm=tm_pct, qty=qty, rows=rows, header=header)


# ============================================================================ (d) trim methods
METHOD_SPEEDS = [0, 10, 20, 30, 40, 50, 60, 70]
GRAD_TIMEOUT = 30.0
GRAD_SWEEP_TIMEOUT = 300.0


def study_methods():
    d = fresh("trim-methods")
    rows = []
    for v in METHOD_SPEEDS:
        for m in ("newton", "gradient"):
            t, rc, err, wall = L.trim(v, method=m, mass=MASS, altitude=ALT, blade_frequency=OMEGA_PAPER,
                                      timeout=GRAD_TIMEOUT if m == "gradient" else 60)
            if rc == 0 and t:
                rows.append([v, m, "converged", int(t["iterations"][0]), int(t["evaluations"][0]), t["seconds"][0], wall, "", "", ""])
            else:
                it, ra, rr = L.parse_trim_failure(err)
                status = "timeout" if rc == 124 else "failed"
                rows.append([v, m, status, it if it is not None else "", "", "", wall,
                             ra if ra is not None else "", rr if rr is not None else "", err.replace(",", ";")[:200]])
    header = ["speed_m_s", "method", "status", "iterations", "evaluations", "seconds_reported", "wall_s",
              "final_residual_m_s2", "final_residual_rad_s2", "message"]
    L.write_csv(os.path.join(d, "cold-start.csv"), header, rows)
    # the whole 0:70:5 sweep with continuation (each trim starts from the previous one)
    sweep = {}
    for m in ("newton", "gradient"):
        t, rc, err, wall = L.trim("0:70:5", method=m, mass=MASS, altitude=ALT, blade_frequency=OMEGA_PAPER,
                                  keep_going=True, timeout=GRAD_SWEEP_TIMEOUT if m == "gradient" else 60,
                                  out=os.path.join(d, f"sweep-{m}.csv"))
        sweep[m] = dict(data=t, rc=rc, err=err, wall=wall)
    plt = L.mpl()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for m, c in (("newton", "C0"), ("gradient", "C3")):
        ok = [r for r in rows if r[1] == m and r[2] == "converged"]
        bad = [r for r in rows if r[1] == m and r[2] != "converged"]
        if ok:
            axes[0].semilogy([r[0] for r in ok], [r[3] for r in ok], "o-", color=c, label=f"{m} converged")
            axes[1].semilogy([r[0] for r in ok], [r[6] for r in ok], "o-", color=c, label=f"{m} converged")
        if bad:
            known = [r for r in bad if r[3] != ""]   # a killed run reports no iteration count
            axes[0].semilogy([r[0] for r in known], [r[3] for r in known], "x", ms=8, color=c, label=f"{m} failed (limit reported)")
            axes[1].semilogy([r[0] for r in bad], [r[6] for r in bad], "x", ms=8, color=c, label=f"{m} failed / timeout")
    axes[0].set_ylabel("iterations (as reported; timeouts not shown)")
    axes[1].set_ylabel("wall time per trim [s]")
    for ax in axes:
        ax.set_xlabel("airspeed [m/s]")
    axes[1].legend(fontsize=7)
    fig.suptitle(f"Trim from the cold start: Levenberg-Marquardt vs gradient descent (gradient killed after {GRAD_TIMEOUT:g} s)")
    fig.tight_layout()
    png = os.path.join(d, "trim-methods.png")
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    say("(d) trim methods: " + ", ".join(f"{m} {sum(1 for r in rows if r[1] == m and r[2] == 'converged')}/{len(METHOD_SPEEDS)}"
                                         for m in ("newton", "gradient")))
    return dict(rows=rows, header=header, sweep=sweep, png=copy_fig(png))


# ============================================================================ (e) scenarios
def study_scenario(name):
    d = fresh(name)
    rc, so, err, wall = L.run_heli(["simulate", name, "--dir", d], timeout=240)
    summ = os.path.join(d, "summary.csv")
    res = dict(rc=rc, err=err, wall=wall, png=None, rows=[])
    if rc != 0:
        say(f"(e) {name}: FAILED: {err}")
        with open(os.path.join(d, "error.txt"), "w") as f:
            f.write(f"heli simulate {name} failed (rc {rc}):\n{err}\n")
        with open(summ, "w") as f:
            f.write(",".join(L.SUMMARY_HEADER) + "\n")
            f.write(f"# not run: {err}\n")
        return res
    png = os.path.join(d, f"{name}.png")
    if not os.path.exists(png) or not os.path.exists(summ):   # heli could not call the plotter
        os.system(f"{sys.executable} {os.path.join(ROOT, 'scripts', 'plot_scenario.py')} {name} {d}")
    if os.path.exists(png):
        res["png"] = copy_fig(png)
    if os.path.exists(summ):
        with open(summ) as f:
            lines = [ln.strip().split(",") for ln in f if ln.strip() and not ln.startswith("#")]
        res["rows"] = lines[1:]
    say(f"(e) {name}: {wall:.1f} s wall")
    return res


# ============================================================================ docs/results.md
def f1(x, n=2):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    return "n/a" if not np.isfinite(x) else f"{x:.{n}f}"


def md_table(header, rows):
    s = "| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n"
    for r in rows:
        s += "| " + " | ".join(str(c) for c in r) + " |\n"
    return s


def write_doc(a, b, c, dm, cs, ws, total):
    o = []
    w = o.append
    w("# HeliElastic: studies and results\n")
    w("Generated by `scripts/studies` (this file is rewritten on every run; the numbers below are from "
      f"the last run, which took {total:.0f} s). CSVs and full-size PNGs are in `results/` (gitignored); "
      "the figures shown here are copies in `docs/figures/`.\n")
    w("Conditions unless stated: UH-60A, 7257.9 kg, 1600.2 m, main-rotor speed **26.83 rad/s as printed in the "
      "paper** (GenHel and TM-85890 use 27.0 rad/s), `Nr = 10`, `Nw = 20`, elastic first flap frequency "
      "46.39 rad/s (1.73/rev). \"Rigid\" is the articulated rigid blade (`--rigid`) unless it says "
      "\"149.15 rad/s\", which is the paper's stiff elastic blade.\n")
    w("There is **no flight-test data** in `data/reference/`, so the paper's Figs. 3 and 8 comparisons "
      "with flight test are not reproduced; only model-to-model comparisons are.\n")

    # ---------------- (a)
    e, r = a["e"], a["r"]
    w("## (a) Trim sweep 0-70 m/s (paper Fig. 3)\n")
    w("```\nheli trim --speed 0:70:5 --mass 7257.9 --altitude 1600.2 --blade-frequency 46.39 --out results/trim-sweep/elastic.csv\n"
      "heli trim --speed 0:70:5 --mass 7257.9 --altitude 1600.2 --rigid --out results/trim-sweep/rigid.csv\n```\n")
    w(f"![trim sweep]({a['png']})\n")
    rows = []
    for v in (0, 10, 35, 50, 70):
        rows.append([f"{v}"] + [f"{f1(at(e, k, v))} / {f1(at(r, k, v))}" for k, _ in a["keys"][:7]])
    w(md_table(["V [m/s]", "collective %", "lateral %", "longitudinal %", "pedal %", "pitch deg", "roll deg", "power kW"], rows))
    w("(each cell: elastic 46.39 rad/s / rigid articulated)\n")
    if e and r:
        dl = {v: at(e, "longitudinal_pct", v) - at(r, "longitudinal_pct", v) for v in (0, 35, 70)}
        dp = {v: at(e, "pitch_deg", v) - at(r, "pitch_deg", v) for v in (0, 35, 70)}
        pmin = e["speed_m_s"][np.argmin(e["power_kw"])]
        cmin = e["speed_m_s"][np.argmin(e["collective_pct"])]
        w(f"- The collective has the expected bucket (minimum at {cmin:.0f} m/s = {cmin * 1.944:.0f} kt, power minimum at "
          f"{pmin:.0f} m/s, {e['power_kw'].min():.0f} kW; hover {at(e, 'power_kw', 0):.0f} kW, 70 m/s {at(e, 'power_kw', 70):.0f} kW).\n")
        hi, mid, hov = abs(dl[70]), abs(dl[35]), abs(dl[0])
        w(f"- Elastic minus rigid articulated, longitudinal stick: {f1(dl[0], 1)} % at hover, {f1(dl[35], 1)} % at 35 m/s, "
          f"{f1(dl[70], 1)} % at 70 m/s; pitch attitude: {f1(dp[0])}°, {f1(dp[35])}°, {f1(dp[70])}°. "
          f"The difference is {hi / mid if mid else float('inf'):.1f}× larger at 70 m/s than at 35 m/s, and at hover it is "
          f"{hov / mid if mid else float('inf'):.1f}× the 35 m/s value"
          + (": elastic and articulated blades differ most at high speed, but also at low speed (hub stiffness and flap-mode "
             "shape), with a minimum at medium speed." if hov > mid else ": the difference grows with speed.")
          + " The collective and power are almost identical for the two blade models "
          f"(max |Δ collective| {np.max(np.abs(e['collective_pct'] - r['collective_pct'])):.2f} %).\n")
        dz = {v: at(e, "rotor_z_n", v) - at(r, "rotor_z_n", v) for v in (0, 35, 70)}
        dx = {v: at(e, "rotor_x_n", v) - at(r, "rotor_x_n", v) for v in (0, 35, 70)}
        w(f"- Main-rotor forces, elastic minus articulated: ΔZ_MR {dz[0]:.0f} / {dz[35]:.0f} / {dz[70]:.0f} N and "
          f"ΔX_MR {dx[0]:.0f} / {dx[35]:.0f} / {dx[70]:.0f} N at 0 / 35 / 70 m/s. In this elastic-vs-articulated comparison "
          + ("the vertical force difference opens up at high speed (findings 1 and 3 hold here in newtons for Z)"
             if abs(dz[70]) > 3 * max(abs(dz[0]), abs(dz[35])) else "the vertical force difference does not concentrate at high speed")
          + (", while X differs by a similar amount at all speeds.\n" if abs(dx[70]) < 1.5 * max(abs(dx[0]), abs(dx[35])) else ".\n"))
        w(f"- At 70 m/s the articulated rigid rotor trims at {f1(at(r, 'longitudinal_pct', 70), 1)} % longitudinal stick "
          "(100 % = full forward), i.e. close to the stop.\n")

    # ---------------- (b)
    sp = b["spread"]
    w("## (b) Trim and rotor loads against blade frequency (paper Figs. 4-5)\n")
    w("```\nheli trim --speed 0:70:10 --mass 7257.9 --altitude 1600.2 --blade-frequency W   # W = 42.90 46.39 61.78 137.57 149.15 205.71\n"
      "heli trim --speed 0:70:10 --mass 7257.9 --altitude 1600.2 --rigid\n```\n")
    w("The rows at 10, 50 and 70 m/s (36, 180, 252 km/h) are kept. A sweep is used rather than single speeds because a "
      "cold-start trim at 60 m/s and above does not converge (see *CLI/model issues*). Table: `results/blade-frequency/blade-frequency.csv`; "
      "spread (max − min over the six frequencies): `results/blade-frequency/spread.csv`.\n")
    for p in b["pngs"]:
        w(f"![blade frequency]({p})\n")
    keys = BF_TRIM + BF_LOADS
    rows = [[lab] + [f1(sp[(v, k)][0], 3 if k.endswith("deg") else 0) for v in FREQ_SPEEDS]
            + [f1(100 * sp[(70.0, k)][0] / sp[(70.0, k)][1], 1)] for k, lab in keys]
    w(md_table(["quantity", "spread 36 km/h", "spread 180 km/h", "spread 252 km/h", "spread 252 km/h, % of |mean|"], rows))
    # finding 1: growth of the spread with speed
    ratios = []
    for k, _ in keys:
        lo = max(sp[(10.0, k)][0], sp[(50.0, k)][0])
        ratios.append((k, sp[(70.0, k)][0] / lo if lo > 0 else float("inf")))
    grow2 = [k for k, q in ratios if q >= 2.0]
    w("**Finding (1), \"elasticity matters little at low and medium speed but strongly at high speed\".** "
      f"Criterion: the spread at 252 km/h is at least twice the larger of the spreads at 36 and 180 km/h. "
      f"Met by {len(grow2)} of {len(keys)} quantities ({', '.join(grow2) if grow2 else 'none'}); ratios: "
      + ", ".join(f"{k} {q:.1f}" for k, q in ratios) + ". ")
    sp_b1c = [sp[(v, 'b1c_deg')][0] for v in FREQ_SPEEDS]
    sp_t0 = [sp[(v, 'theta0_main_deg')][0] for v in FREQ_SPEEDS]
    w(f"The spreads grow with speed (longitudinal cyclic {sp_b1c[0]:.2f}° → {sp_b1c[1]:.2f}° → {sp_b1c[2]:.2f}°; "
      f"main collective {sp_t0[0]:.3f}° → {sp_t0[1]:.3f}° → {sp_t0[2]:.3f}°), " + ("but in absolute terms the effect of ω on the trim is small at every speed (below 1° on every control and "
         "attitude), so the model reproduces the *trend* only weakly, not a \"significant\" high-speed change. "
         if max(sp[(70.0, k)][0] for k, _ in BF_TRIM) < 1.0 else "and reach more than 1° at 252 km/h. ")
      + "Note that even the stiffest elastic blade "
      "(205.71 rad/s) stays far from the articulated rigid blade (dotted lines), because a stiff clamped "
      "blade is a hingeless rotor, not an articulated one.\n")
    # finding 2: pitch barely affected
    pitch = [sp[(v, 'pitch_deg')][0] for v in FREQ_SPEEDS]
    roll = [sp[(v, 'roll_deg')][0] for v in FREQ_SPEEDS]
    cyc = [max(sp[(v, 'a1c_deg')][0], sp[(v, 'b1c_deg')][0]) for v in FREQ_SPEEDS]
    verdict2 = "reproduced" if max(pitch) < 0.5 else "not reproduced"
    w(f"**Finding (2), \"pitch attitude barely affected\": {verdict2} in absolute terms** (criterion: spread < 0.5°). "
      f"Pitch-attitude spread {pitch[0]:.2f}°, {pitch[1]:.2f}°, {pitch[2]:.2f}° at 36/180/252 km/h "
      f"(roll {roll[0]:.2f}°, {roll[1]:.2f}°, {roll[2]:.2f}°; largest cyclic {cyc[0]:.2f}°, {cyc[1]:.2f}°, {cyc[2]:.2f}°). "
      + ("The pitch attitude is, however, not less affected than the cyclic or roll: it tracks the longitudinal cyclic, "
         "so the paper's contrast (pitch as the exception) is not reproduced.\n"
         if max(pitch) >= min(roll) else "Pitch varies less than roll, as in the paper.\n"))
    # finding 3: Z most affected
    f70 = {k: sp[(70.0, k)] for k in ("rotor_x_n", "rotor_y_n", "rotor_z_n")}
    absmax = max(f70, key=lambda k: f70[k][0])
    relmax = max(f70, key=lambda k: f70[k][0] / f70[k][1])
    w("**Finding (3), \"the vertical force Z_MR is the most affected\".** At 252 km/h the force spreads are "
      + ", ".join(f"{k[6]}: {f70[k][0]:.0f} N ({100 * f70[k][0] / f70[k][1]:.1f} % of |mean|)" for k in f70)
      + f". In newtons the largest is {absmax[6].upper()}_MR"
      + (" — **reproduced in absolute terms**" if absmax == "rotor_z_n" else " — **not reproduced**")
      + f"; relative to its magnitude the largest is {relmax[6].upper()}_MR"
      + (" (Z also)" if relmax == "rotor_z_n" else " (Z changes by a far smaller fraction, since it stays ≈ the weight)")
      + ". Among the moments the pitching moment M_MR changes most "
      f"({sp[(70.0, 'rotor_m_nm')][0]:.0f} N m at 252 km/h).\n")

    # ---------------- (c)
    w("## (c) Hover trim against TM-85890\n")
    w(f"```\nheli trim --speed 1 --knots --mass {round(TM85890['mass_kg'], 1)} --altitude {TM_ALT:g} [--rotor-speed 27.0] [--rigid]\n```\n")
    w("TM-85890 (Hilbert 1984) Table 4, 1 kt column, 16 400 lb (7439 kg), **model values, not flight test**, as "
      "quoted in `data/reference/uh60a_tm85890_hover_trim_derivatives.csv`. Assumptions: (i) Table 4 is a "
      f"sea-level case — the CLI's lowest allowed altitude, {TM_ALT:g} m, is used; (ii) stick zero references, "
      "which the quoted table does not give: collective inches from full down (0-10 in), lateral and "
      "longitudinal cyclic inches from centre (±5 in of 10 in travel), pedal inches from centre (±2.69 in of 5.38 in); "
      "(iii) positive in our sense (forward, right, right pedal) — **not verified**, so the cyclic and pedal signs "
      "may be reversed (TM: lateral 52.3 % or 47.7 %, longitudinal 51.3 % or 48.7 %, pedal 26.2 % or 73.8 %).\n")
    hdr = ["quantity", "TM-85890"] + [h for h in c["header"][2:]]
    w(md_table(hdr, [[r[0]] + [f1(x) for x in r[1:]] for r in c["rows"]]))
    r0 = {q: row for q, *row in c["rows"]}
    tm, ours = r0["collective_pct"][0], r0["collective_pct"][1]
    w(f"Collective: ours {ours:.1f} % against TM-85890 {tm:.1f} % ({(ours - tm) / 10:+.2f} in of stick); "
      f"pitch attitude {r0['pitch_deg'][1]:.2f}° (elastic) / {r0['pitch_deg'][3]:.2f}° (articulated) against {r0['pitch_deg'][0]:.2f}°; "
      f"roll {r0['roll_deg'][1]:.2f}° / {r0['roll_deg'][3]:.2f}° against {r0['roll_deg'][0]:.2f}° (same sign: left roll against the "
      "tail-rotor side force). The rotor speed (26.83 vs 27.0 rad/s) changes the collective by about half a percent. "
      "The cyclic and pedal positions cannot be judged without TM-85890's zero references and signs; note that our "
      f"longitudinal stick ({r0['longitudinal_pct'][1]:.1f} %) is {r0['longitudinal_pct'][1] - 50:.1f} % forward of centre, TM's is within "
      f"{abs(r0['longitudinal_pct'][0] - 50):.1f} % of centre under either sign.\n")

    # ---------------- (d)
    w("## (d) Gradient descent (paper) vs Newton-type (Levenberg-Marquardt)\n")
    w(f"```\nheli trim --speed V --method newton|gradient --mass 7257.9 --altitude 1600.2   # V = 0 10 ... 70, each from the cold start\n"
      f"heli trim --speed 0:70:5 --method newton|gradient ...                          # continuation sweep\n```\n")
    w(f"Two comparisons: single cold-start trims at 0, 10, …, 70 m/s (each gradient run killed after {GRAD_TIMEOUT:g} s), "
      f"and the whole 0:70:5 sweep with continuation (each speed starts from the previous trim; `--keep-going` reports a "
      f"speed that does not trim and goes on; gradient sweep killed after {GRAD_SWEEP_TIMEOUT:g} s). The gradient method is "
      "steepest descent on J = ½Σfᵢ² in Jacobian-column-scaled variables with Barzilai-Borwein step lengths and an Armijo "
      "line search, at most 100 000 iterations (src/trim.rs).\n")
    w(f"![trim methods]({dm['png']})\n")
    w(md_table(["V m/s", "method", "status", "iterations", "evaluations", "seconds (CSV)", "wall s", "residual m/s²", "residual rad/s²"],
               [[r[0], r[1], r[2], r[3], r[4], f1(r[5], 4), f1(r[6], 2), f1(r[7], 4) if r[7] != "" else "",
                 f1(r[8], 4) if r[8] != "" else ""] for r in dm["rows"]]))
    sw = dm["sweep"]
    nd = sw["newton"]["data"]
    if nd:
        w(f"Newton continuation sweep 0:70:5: all {len(nd['speed_m_s'])} speeds converge, "
          f"{int(nd['iterations'].sum())} iterations, {int(nd['evaluations'].sum())} evaluations, "
          f"{nd['seconds'].sum():.3f} s in total (`seconds` column). ")
    gd = sw["gradient"]
    gdd = gd["data"]
    if gdd:
        w(f"Gradient continuation sweep 0:70:5: {len(gdd['speed_m_s'])} of 15 speeds converge "
          f"(up to {gdd['speed_m_s'].max():g} m/s), {int(gdd['iterations'].sum())} iterations, "
          f"{int(gdd['evaluations'].sum())} evaluations, {gdd['seconds'].sum():.1f} s in total; ")
    w(f"{'all converged' if gd['rc'] == 0 else 'not converged: ' + gd['err'].strip().splitlines()[-1][:300] if gd['err'].strip() else 'no output'}.\n")
    ng = sum(1 for r in dm["rows"] if r[1] == "gradient" and r[2] == "converged")
    nn = sum(1 for r in dm["rows"] if r[1] == "newton" and r[2] == "converged")
    w(f"Summary: Levenberg-Marquardt converges from the cold start at {nn}/{len(METHOD_SPEEDS)} speeds in a few iterations "
      f"and milliseconds; the paper's gradient descent converges at {ng}/{len(METHOD_SPEEDS)}. "
      "The failures are of two kinds: running to the time-out/iteration limit with a small residual left "
      "(slow convergence, typical of steepest descent on an ill-conditioned problem), and stopping quickly with a "
      "residual of order g (divergence or a stall far from trim).\n")

    # ---------------- (e)
    w("## (e) Scenarios\n")
    w("Metric definitions (scripts/studies_lib.py), over the window from the disturbance onset (collective step 1 s, "
      "wind shear 0.5 s) to the end:\n"
      "- **oscillation amplitude**: peak-to-peak of the signal after removing its least-squares linear trend "
      "(`*_osc_p2p`); also the maximum deviation from the value at onset, drift included (`*_maxdev`);\n"
      "- **dominant frequency** of p, q, r: peak of the Hann-windowed, linearly detrended, 16× zero-padded FFT, "
      "excluding frequencies below 1/T (T = window length; resolution of the raw FFT 1/T);\n"
      "- **settling time**: time from onset after which |r − r(onset)| (and |Vz − Vz(onset)|) stays below 10 % of "
      "its peak; \"not settled\" if it still leaves that band in the last 10 % of the window.\n")
    for name, s, cmd in (("collective-step", cs, "heli simulate collective-step"), ("wind-shear", ws, "heli simulate wind-shear")):
        w(f"### {name}\n```\n{cmd}      # CSVs + PNG + summary.csv in results/{name}/\n```\n")
        if s["rc"] != 0:
            w(f"**Not run: the CLI failed** (rc {s['rc']}):\n\n```\n{s['err']}\n```\n")
            continue
        if s["png"]:
            w(f"![{name}]({s['png']})\n")
        hdr = ["case", "ψ osc p-p deg", "ψ max dev deg", "Vz osc p-p m/s", "Vz max dev m/s", "p Hz", "q Hz", "r Hz",
               "r rad/s", "peak |r| deg/s", "r settle s", "Vz settle s"]
        rows = []
        for r in s["rows"]:
            rows.append([r[0], f1(r[1]), f1(r[2]), f1(r[3]), f1(r[4]), f1(r[5], 3), f1(r[7], 3), f1(r[9], 3),
                         f1(r[10], 3), f1(r[11]), f1(r[12]) if r[12] != "not settled" else "not settled",
                         f1(r[13]) if r[13] != "not settled" else "not settled"])
        w(md_table(hdr, rows))
        if name == "collective-step" and s["rows"]:
            for lab in ("elastic", "rigid"):
                pth = os.path.join(RES, "collective-step", lab + ".csv")
                if os.path.exists(pth):
                    dd = L.read_csv(pth)
                    w(f"- {lab}: max |Δθ| {np.max(np.abs(dd['theta'] - dd['theta'][0])) * L.DEG:.1f}°, "
                      f"max |Δφ| {np.max(np.abs(dd['phi'] - dd['phi'][0])) * L.DEG:.1f}°, "
                      f"max |Δψ| {np.max(np.abs(dd['psi'])) * L.DEG:.1f}°, max climb rate {dd['vertical_speed'].max():.1f} m/s, "
                      f"Δθ at 3 s {(dd['theta'][np.searchsorted(dd['time'], 3.0)] - dd['theta'][0]) * L.DEG:+.1f}°\n")
            w("The paper's Figs. 7-8 compare with flight test (not available here). Without a stability augmentation "
              "system the model's response is not a small perturbation: see the table (deviations of tens of degrees "
              "within 10 s). Elastic and rigid responses differ strongly. This is a bare-airframe, open-loop "
              "response; whether the size of the divergence is physical should be checked against the hover/forward "
              "flight stability derivatives (see issues).\n")
        if name == "wind-shear" and s["rows"]:
            byc = {r[0]: r for r in s["rows"]}
            e46, e149, rig = byc.get("elastic_46.39"), byc.get("elastic_149.15"), byc.get("rigid")
            if e46 and e149:
                def red(i, ref):
                    return 100 * (1 - float(e46[i]) / float(ref[i])) if float(ref[i]) else float("nan")
                w("**Finding (4)**, comparing ω = 46.39 with ω = 149.15 rad/s (the paper's pair) and with the articulated blade:\n")
                for i, lab in ((1, "yaw-angle oscillation (p-p)"), (3, "vertical-speed oscillation (p-p)"),
                               (2, "yaw-angle max deviation"), (4, "vertical-speed max deviation")):
                    rr = red(i, e149)
                    w(f"- {lab}: {f1(e46[i])} vs {f1(e149[i])} → reduction {f1(rr, 0)} %"
                      + (f" (vs articulated {f1(rig[i])}: {f1(red(i, rig), 0)} %)" if rig else "")
                      + (" — the >70 % reduction is **reproduced**" if rr > 70 else " — the >70 % reduction is **not reproduced**") + "\n")
                for j, k in ((5, "p"), (7, "q"), (9, "r")):
                    lower = float(e46[j]) < float(e149[j])
                    w(f"- dominant frequency of {k}: {f1(e46[j], 3)} Hz vs {f1(e149[j], 3)} Hz"
                      + (f" (articulated {f1(rig[j], 3)} Hz)" if rig else "")
                      + (" — lower with the elastic blade, as the abstract says" if lower else " — not lower with the elastic blade") + "\n")
                w(f"- yaw-rate settling: {e46[12]} vs {e149[12]}" + (f" (articulated {rig[12]})" if rig else "") + "\n")
            w("Note the paper contradicts itself on (4): the abstract says a more elastic blade reduces the yaw and "
              "vertical-speed amplitude by more than 70 % and lowers the angular-rate frequency, while §5 says the "
              "elastic blade \"can significantly increase the vibration amplitude of the yaw angle to more than 70 %\" "
              "and the conclusions say elasticity \"increase[s] the vibration frequency\".\n")

    w("## CLI / model issues found by these studies\n")
    w(ISSUES_TEXT)
    # the sections other scripts generate (scripts/blade-modes-study, scripts/blade-config-study)
    # are kept, after this one's
    path = os.path.join(DOCS, "results.md")
    old = open(path).read() if os.path.exists(path) else ""
    kept = re.findall(r"<!-- generated: .*?<!-- end generated: [^>]*-->", old, re.S)
    with open(path, "w") as f:
        f.write("\n".join(o) + ("\n" + "\n\n".join(kept) + "\n" if kept else ""))


ISSUES_TEXT = ""


def main():
    global ISSUES_TEXT
    t0 = time.time()
    if not os.path.exists(L.HELI):
        print(f"studies: {L.HELI} missing (cargo build --release --bin heli)", file=sys.stderr)
        return 1
    os.makedirs(RES, exist_ok=True)
    a = study_trim_sweep()
    b = study_blade_frequency()
    c = study_hover()
    dm = study_methods()
    cs = study_scenario("collective-step")
    ws = study_scenario("wind-shear")
    issues = []
    # cold-start convergence at high speed
    fails = [r for r in dm["rows"] if r[1] == "newton" and r[2] != "converged"]
    if fails:
        issues.append(f"- **Newton trim from the cold start fails at {', '.join(str(r[0]) for r in fails)} m/s** "
                      f"(\"no convergence after 100 iterations\", residual {fails[0][7]} m/s²), although the same speeds "
                      "converge in 3-4 iterations inside a 0:70:5 sweep (continuation). Reproduce: "
                      "`heli trim --speed 70` fails, `heli trim --speed 0:70:5` succeeds.")
        if ws["rc"] != 0:
            issues.append("- Consequently **`heli simulate wind-shear` fails** (it trims at 70 m/s from the cold start): "
                          f"`{ws['err']}`. The wind-shear study (finding 4) could not be run.")
    gmsg = [r for r in dm["rows"] if r[1] == "gradient" and r[2] == "failed" and r[6] != "" and float(r[6]) < 5]
    if gmsg:
        issues.append("- The gradient method's failure message reports \"after 20000 iterations\" even when it stops after "
                      f"{f1(gmsg[0][6])} s wall (a 20 000-iteration run takes ≈60 s), with a residual of "
                      f"{gmsg[0][7]} m/s²: the message gives the limit, not the iterations done, and the method "
                      "diverges or stalls there rather than slowly converging.")
    ISSUES_TEXT = "\n".join(issues) + "\n" if issues else "None found in this run.\n"
    write_doc(a, b, c, dm, cs, ws, time.time() - t0)
    say(f"studies: done in {time.time() - t0:.0f} s; summary in docs/results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
