#!/usr/bin/env python3
"""All studies of HeliElastic (run through scripts/studies).

Writes CSV + PNG into results/<study>/, copies the key figures into docs/figures/, writes
docs/results.md from the numbers of this run, and prints a short summary.

Every number in docs/results.md comes from this run; the verdicts on the paper's findings are
computed from those numbers with the thresholds stated next to them. The "before" columns come
from the model as it was before issue 11 (git revision BASE_REV), built once into
results/baseline/ (a few minutes the first time, then reused).
"""
import glob
import json
import os
import shutil
import subprocess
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
KNOT = 1852.0 / 3600.0

# the model before issue 11 (rigging, inertial coupling, tail rotor, profile drag, rotor speed)
BASE_REV = "7deaa58fbec4315146c7fd751f00cc7b93e1c2ab"

# NASA TM-85890 (Hilbert 1984), Table 4, 1.0 kt column, GW 16400 lb, and the hover derivatives
# (0.5 kt) -- model values, not flight test. Copied from
# data/reference/uh60a_tm85890_hover_trim_derivatives.csv.
TM85890 = dict(mass_kg=16400 * 0.45359237, long_in=0.1266, lat_in=0.2321, coll_in=5.719, pedal_in=-1.279,
               pitch_deg=5.052, roll_deg=-2.34)
FT = 0.3048
TM_DERIV = dict(Xu=-0.015, Zw=-0.2748, Mu=0.0005 / FT, Lp=-3.3484, Nr=-0.2879, Yv=-0.0465, Nv=0.0081 / FT)
TM_MQ_20KT = -1.03
# TM-85890 Table 2 collective rigging (data/reference/uh60a_model_parameters.csv): C5 = 13.1 deg at
# zero stick, C6 = 1.60 deg/in, with a linear twist of -18 deg over the radius (Table 1)
TM_C5_DEG, TM_C6_DEG_PER_IN, TM_TWIST_DEG = 13.1, 1.60, -18.0
TRAVEL_IN = dict(coll=10.0, lat=10.0, long=10.0, pedal=5.38)   # GenHel stick travels
TM_ALT = 10.0   # m: TM-85890's Table 4 is taken as sea level; the CLI's lowest allowed altitude is 10 m

log = []


def say(msg):
    print(msg, flush=True)
    log.append(msg)


def fresh(name):
    d = os.path.join(RES, name)
    os.makedirs(d, exist_ok=True)
    for p in glob.glob(os.path.join(d, "**", "*"), recursive=True):
        if os.path.isfile(p):
            os.remove(p)
    return d


def copy_fig(src, name=None):
    os.makedirs(FIG, exist_ok=True)
    dst = os.path.join(FIG, name or os.path.basename(src))
    shutil.copyfile(src, dst)
    return "figures/" + os.path.basename(dst)


def at(d, col, speed):
    """Value of column col at speed (m/s) in trim data d, nan if missing."""
    if not d:
        return float("nan")
    k = np.nonzero(np.abs(d["speed_m_s"] - speed) < 1e-3)[0]
    return float(d[col][k[0]]) if len(k) else float("nan")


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


STICKS = [("collective_pct", "collective [%]"), ("lateral_pct", "lateral [%]  (100 = right)"),
          ("longitudinal_pct", "longitudinal [%]  (100 = fwd)"), ("pedal_pct", "pedal [%]  (100 = right)")]


# ============================================================================ baseline
def baseline():
    """The `heli` of BASE_REV (built into results/baseline/ once) and its data file with only the
    longitudinal cyclic rigging corrected; None if it cannot be built."""
    d = os.path.join(RES, "baseline")
    exe = os.path.join(d, "target", "release", "heli")
    stamp = os.path.join(d, "REVISION")
    if not (os.path.exists(exe) and os.path.exists(stamp) and open(stamp).read().strip() == BASE_REV):
        say(f"baseline: building heli at {BASE_REV[:10]} into {d} (once)")
        src = os.path.join(d, "src")
        shutil.rmtree(src, ignore_errors=True)
        os.makedirs(src)
        arch = subprocess.run(["git", "archive", BASE_REV], cwd=ROOT, capture_output=True)
        if arch.returncode != 0:
            say(f"baseline: git archive failed: {arch.stderr.decode()[:200]}")
            return None
        subprocess.run(["tar", "-x", "-C", src], input=arch.stdout, check=True)
        env = dict(os.environ, CARGO_TARGET_DIR=os.path.join(d, "target"))
        b = subprocess.run(["nice", "-n", "10", "cargo", "build", "--release", "--bin", "heli"], cwd=src, env=env,
                           capture_output=True, text=True)
        if b.returncode != 0:
            say(f"baseline: build failed: {b.stderr[-400:]}")
            return None
        with open(stamp, "w") as f:
            f.write(BASE_REV + "\n")
    # the old data file with the new longitudinal cyclic (B1c) block: the rigging fix alone
    old = json.loads(subprocess.run(["git", "show", f"{BASE_REV}:resources/uh60a.json"], cwd=ROOT,
                                    capture_output=True, text=True, check=True).stdout)
    new = json.load(open(os.path.join(ROOT, "resources", "uh60a.json")))
    old["rigging"]["b1c_deg"] = new["rigging"]["b1c_deg"]
    rig = os.path.join(d, "uh60a_rigging_fixed.json")
    with open(rig, "w") as f:
        json.dump(old, f)
    return dict(exe=exe, rigging_json=rig)


def with_heli(exe, fn):
    """Run fn() with studies_lib's heli set to exe."""
    saved = L.HELI
    L.HELI = exe
    try:
        return fn()
    finally:
        L.HELI = saved


def step_response(path):
    """Δθ 2 s after the step (t = 3 s), max |Δθ|, |Δφ|, |Δψ| over 10 s, deg."""
    dd = L.read_csv(path)
    t = dd["time"]
    i1, i3 = np.searchsorted(t, 1.0 - 1e-9), np.searchsorted(t, 3.0 - 1e-9)
    th, ph, ps = dd["theta"] * L.DEG, dd["phi"] * L.DEG, dd["psi"] * L.DEG
    return dict(dtheta2=th[i3] - th[i1], theta=np.max(np.abs(th - th[0])), phi=np.max(np.abs(ph - ph[0])),
                psi=np.max(np.abs(ps - ps[0])))


# ============================================================================ (1) before/after
def study_fixes():
    d = fresh("fixes")
    base = baseline()
    variants = []
    if base:
        variants += [("before", base["exe"], []), ("rigging fixed only", base["exe"], ["--aircraft", base["rigging_json"]])]
    variants += [("after, Ω 26.83", L.HELI, ["--rotor-speed", "26.83"]), ("after", L.HELI, [])]
    out = []
    for label, exe, extra in variants:
        res = dict(label=label)
        for blade, opt in (("rigid", ["--rigid"]), ("elastic", [])):
            args = ["trim", "--speed", "0:70:5", "--mass", MASS, "--altitude", ALT] + opt + extra
            rc, so, se, _ = with_heli(exe, lambda: L.run_heli(args, timeout=300))
            t = L.parse_csv_text(so) if rc == 0 else {}
            if rc != 0:
                say(f"(1) {label} {blade} trim failed: {se[-200:]}")
            res[blade] = t
        sim = os.path.join(d, label.replace(" ", "_").replace(",", "").replace("Ω", "omega"))
        os.makedirs(sim, exist_ok=True)
        rc, so, se, _ = with_heli(exe, lambda: L.run_heli(["simulate", "collective-step", "--dir", sim, "--no-plots"] + extra,
                                                          timeout=300))
        if rc == 0:
            res["step"] = {c: step_response(os.path.join(sim, c + ".csv")) for c in ("rigid", "elastic")}
        else:
            say(f"(1) {label} collective step failed: {se[-200:]}")
        out.append(res)
    rows = []
    for r in out:
        for blade in ("rigid", "elastic"):
            t = r[blade]
            rows.append([r["label"], blade] + [at(t, k, v) for v in (0.0, 70.0) for k, _ in STICKS]
                        + [at(t, "pitch_deg", 0.0), at(t, "power_kw", 0.0)]
                        + ([r["step"][blade][k] for k in ("dtheta2", "theta", "phi", "psi")] if "step" in r else [float("nan")] * 4))
    header = ["variant", "blade"] + [f"{k}_{v:g}" for v in (0, 70) for k, _ in STICKS] + \
             ["pitch_deg_0", "power_kw_0", "dtheta_2s_deg", "max_dtheta_deg", "max_dphi_deg", "max_dpsi_deg"]
    L.write_csv(os.path.join(d, "fixes.csv"), header, rows)
    say(f"(1) before/after: {len(out)} variants")
    return dict(rows=rows, header=header, have_base=bool(base))


# ============================================================================ (2) hover vs TM-85890
def study_hover():
    d = fresh("hover-tm85890")
    runs, lins = [], {}
    tm_mass = round(TM85890["mass_kg"], 1)
    for label, opts in [("elastic 46.39", dict(blade_frequency=OMEGA_PAPER)), ("rigid articulated", dict(rigid=True))]:
        t, rc, err, _ = L.trim("0", mass=tm_mass, altitude=TM_ALT, **opts)
        if rc != 0:
            say(f"(2) hover {label}: FAILED: {err}")
        runs.append((label, t))
        out = os.path.join(d, "linearize-" + label.split()[0])
        args = ["linearize", "--speed", "0", "--mass", tm_mass, "--altitude", TM_ALT, "--no-plots", "--out", out]
        args += ["--rigid"] if opts.get("rigid") else ["--blade-frequency", OMEGA_PAPER]
        rc, so, se, _ = L.run_heli(args, timeout=120)
        lins[label] = L.read_csv(os.path.join(out, "derivatives.csv")) if rc == 0 else {}
        if rc != 0:
            say(f"(2) linearize {label}: FAILED: {se[-200:]}")
    # TM-85890's sticks: collective inches from full down; cyclics and pedal from centre, positive
    # aft, right and right pedal (the directions under which TM-85890's crossfeeds SK4, SKM2, SK8,
    # SK11 agree with GenHel's mixing: tests/rigging.rs), so longitudinal % (ours, 100 = forward)
    # = 50 - 100 in/10
    tm_pct = dict(collective_pct=100 * TM85890["coll_in"] / TRAVEL_IN["coll"],
                  lateral_pct=50 + 100 * TM85890["lat_in"] / TRAVEL_IN["lat"],
                  longitudinal_pct=50 - 100 * TM85890["long_in"] / TRAVEL_IN["long"],
                  pedal_pct=50 + 100 * TM85890["pedal_in"] / TRAVEL_IN["pedal"],
                  pitch_deg=TM85890["pitch_deg"], roll_deg=TM85890["roll_deg"])
    aircraft = json.load(open(os.path.join(ROOT, "resources", "uh60a.json")))
    tw = np.interp(0.75, aircraft["main_rotor"]["twist_r_over_r"], aircraft["main_rotor"]["twist_deg"])
    tm_theta0 = TM_C5_DEG + TM_C6_DEG_PER_IN * TM85890["coll_in"]
    qty = ["collective_pct", "lateral_pct", "longitudinal_pct", "pedal_pct", "pitch_deg", "roll_deg", "theta0_main_deg",
           "theta075_deg", "power_kw"]
    for _, t in runs:
        if t:
            t["theta075_deg"] = t["theta0_main_deg"] + tw
    tm_pct["theta0_main_deg"] = tm_theta0
    tm_pct["theta075_deg"] = tm_theta0 + 0.75 * TM_TWIST_DEG
    tm_pct["power_kw"] = float("nan")
    header = ["quantity", "TM85890"] + [lab for lab, _ in runs]
    rows = [[q, tm_pct[q]] + [(t[q][0] if t else float("nan")) for _, t in runs] for q in qty]
    L.write_csv(os.path.join(d, "hover-tm85890.csv"), header, rows)
    # the blade-element-momentum estimate of θ(0.75 R) (Johnson, Helicopter Theory §2.4):
    # θ.75 = 6 CT/(σ a) + 3/2 λ with λ = √(CT/2), for TM-85890's a = 5.73/rad and the SC1095
    # table's slope at the 0.75 R Mach number (±4° there)
    rho = 1.225 * (1 - 2.25577e-5 * TM_ALT) ** 4.2559
    r_m = aircraft["main_rotor"]["radius_m"]
    omr = 27.0 * r_m
    area = np.pi * r_m ** 2
    sigma = aircraft["main_rotor"]["blades"] * aircraft["main_rotor"]["chord_m"] / (np.pi * r_m)
    ct = TM85890["mass_kg"] * 9.80665 / (rho * area * omr ** 2)
    af = aircraft["airfoil"]
    mach = 0.75 * omr / 340.26
    m_idx = np.searchsorted(af["mach"], mach)
    w_m = (mach - af["mach"][m_idx - 1]) / (af["mach"][m_idx] - af["mach"][m_idx - 1])
    cl = lambda a: (1 - w_m) * np.interp(a, af["aoa_deg"], af["cl"][m_idx - 1]) + w_m * np.interp(a, af["aoa_deg"], af["cl"][m_idx])  # noqa: E731
    a_sc = (cl(4.0) - cl(-4.0)) / np.radians(8.0)
    bem = {a: np.degrees(6 * ct / (sigma * a) + 1.5 * np.sqrt(ct / 2)) for a in (5.73, a_sc)}
    say("(2) hover vs TM-85890 written")
    return dict(runs=runs, tm=tm_pct, qty=qty, rows=rows, header=header, lins=lins, tw=tw, a_sc=a_sc, mach=mach,
                bem=bem, ct=ct, tm_theta0=tm_theta0)


# ============================================================================ (3) modes over speed
MODE_SPEEDS_KT = "0:140:10"


def study_modes():
    d = fresh("modes")
    res = {}
    for label, opt in (("elastic", ["--blade-frequency", OMEGA_PAPER]), ("rigid", ["--rigid"])):
        out = os.path.join(d, label)
        rc, so, se, wall = L.run_heli(["linearize", "--speed", MODE_SPEEDS_KT, "--knots", "--mass", MASS, "--altitude", ALT,
                                       "--out", out] + opt, timeout=600)
        if rc != 0:
            say(f"(3) linearize {label}: FAILED: {se[-300:]}")
            res[label] = None
            continue
        png = os.path.join(out, "modes.png")
        if not os.path.exists(png):
            os.system(f"{sys.executable} {os.path.join(ROOT, 'scripts', 'plot_modes.py')} {out}")
        import csv
        with open(os.path.join(out, "modes.csv")) as f:
            modes = list(csv.DictReader(f))
        with open(os.path.join(out, "step_study.csv")) as f:
            study = list(csv.DictReader(f))
        res[label] = dict(modes=modes, deriv=L.read_csv(os.path.join(out, "derivatives.csv")), study=study,
                          png=copy_fig(png, f"modes-{label}.png") if os.path.exists(png) else None, wall=wall)
    say("(3) modes: " + ", ".join(f"{k} {'ok' if v else 'failed'}" for k, v in res.items()))
    return res


# ============================================================================ (4) trim sweep
def study_trim_sweep():
    d = fresh("trim-sweep")
    out = {}
    for label, opts in [("elastic", dict(blade_frequency=OMEGA_PAPER)), ("rigid", dict(rigid=True))]:
        path = os.path.join(d, f"{label}.csv")
        data, rc, err, wall = L.trim("0:70:5", out=path, mass=MASS, altitude=ALT, **opts)
        if rc != 0:
            say(f"(4) trim sweep {label}: FAILED: {err}")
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
    fig.suptitle(f"UH-60A trim, {MASS} kg, {ALT} m, Ω = 27.0 rad/s (paper Fig. 3; no flight-test data here)")
    fig.tight_layout()
    png = os.path.join(d, "trim-sweep.png")
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    say(f"(4) trim sweep: {len(out['elastic'].get('speed_m_s', []))} elastic, {len(out['rigid'].get('speed_m_s', []))} rigid points")
    return dict(e=out["elastic"], r=out["rigid"], png=copy_fig(png), keys=keys)


# ============================================================================ (5) blade frequency
BF_TRIM = [("theta0_main_deg", "main-rotor collective θ0 [deg]"), ("theta0_tail_deg", "tail-rotor collective [deg]"),
           ("a1c_deg", "lateral cyclic A1c [deg]"), ("b1c_deg", "longitudinal cyclic B1c [deg]"),
           ("pitch_deg", "pitch attitude [deg]"), ("roll_deg", "roll attitude [deg]")]
BF_LOADS = [("rotor_x_n", "X_MR [N]"), ("rotor_y_n", "Y_MR [N]"), ("rotor_z_n", "Z_MR [N]"),
            ("rotor_l_nm", "L_MR [N m]"), ("rotor_m_nm", "M_MR [N m]"), ("rotor_n_nm", "N_MR [N m]")]


def study_blade_frequency():
    d = fresh("blade-frequency")
    data = {}
    for w in FREQS:
        t, rc, err, _ = L.trim("10:70:20", mass=MASS, altitude=ALT, blade_frequency=w)
        if rc != 0:
            say(f"(5) ω = {w}: FAILED: {err}")
        data[w] = t
    rig, rc, err, _ = L.trim("10:70:20", mass=MASS, altitude=ALT, rigid=True)
    cols = [k for k, _ in BF_TRIM + BF_LOADS + STICKS]
    rows = []
    for v in FREQ_SPEEDS:
        for w in FREQS:
            rows.append([v, v * 3.6, w] + [at(data[w], k, v) for k in cols])
        rows.append([v, v * 3.6, "rigid"] + [at(rig, k, v) for k in cols])
    L.write_csv(os.path.join(d, "blade-frequency.csv"), ["speed_m_s", "speed_km_h", "blade_frequency_rad_s"] + cols, rows)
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
    say(f"(5) blade frequency: {sum(1 for w in FREQS if data[w])}/{len(FREQS)} frequencies trimmed")
    return dict(data=data, rig=rig, spread=spread, pngs=pngs)


# ============================================================================ (6) trim methods
METHOD_SPEEDS = list(range(0, 75, 5))
GRAD_TIMEOUT = 60.0


def study_methods():
    d = fresh("trim-methods")
    rows = []
    for blade, opts in (("elastic", dict(blade_frequency=OMEGA_PAPER)), ("rigid", dict(rigid=True))):
        for v in METHOD_SPEEDS:
            for m in ("levenberg-marquardt", "gradient"):
                t, rc, err, wall = L.trim(v, method=m, mass=MASS, altitude=ALT, max_seconds=GRAD_TIMEOUT, timeout=GRAD_TIMEOUT + 30,
                                          **opts)
                if rc == 0 and t:
                    rows.append([blade, v, m, "converged", int(t["iterations"][0]), int(t["evaluations"][0]), t["seconds"][0],
                                 wall, t["collective_pct"][0]])
                else:
                    it, _, _ = L.parse_trim_failure(err)
                    rows.append([blade, v, m, "failed", it if it is not None else "", "", "", wall, float("nan")])
    header = ["blade", "speed_m_s", "method", "status", "iterations", "evaluations", "seconds_reported", "wall_s", "collective_pct"]
    L.write_csv(os.path.join(d, "cold-start.csv"), header, rows)
    plt = L.mpl()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for blade, ls in (("elastic", "-"), ("rigid", "--")):
        for m, c in (("levenberg-marquardt", "C0"), ("gradient", "C3")):
            ok = [r for r in rows if r[0] == blade and r[2] == m and r[3] == "converged"]
            if ok:
                axes[0].semilogy([r[1] for r in ok], [r[4] for r in ok], "o" + ls, color=c, ms=3, label=f"{m}, {blade}")
                axes[1].semilogy([r[1] for r in ok], [max(r[6], 1e-4) for r in ok], "o" + ls, color=c, ms=3, label=f"{m}, {blade}")
    axes[0].set_ylabel("iterations")
    axes[1].set_ylabel("time per trim [s] (as reported)")
    for ax in axes:
        ax.set_xlabel("airspeed [m/s]")
    axes[1].legend(fontsize=6)
    fig.suptitle("Trim from the cold start: Levenberg-Marquardt against the paper's gradient descent")
    fig.tight_layout()
    png = os.path.join(d, "trim-methods.png")
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    say("(6) trim methods: " + ", ".join(f"{m} {sum(1 for r in rows if r[2] == m and r[3] == 'converged')}/{2 * len(METHOD_SPEEDS)}"
                                         for m in ("levenberg-marquardt", "gradient")))
    return dict(rows=rows, header=header, png=copy_fig(png))


# ============================================================================ (7) scenarios
def study_scenario(name):
    d = fresh(name)
    rc, so, err, wall = L.run_heli(["simulate", name, "--dir", d], timeout=600)
    summ = os.path.join(d, "summary.csv")
    res = dict(rc=rc, err=err, wall=wall, png=None, rows=[])
    if rc != 0:
        say(f"(7) {name}: FAILED: {err}")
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
    say(f"(7) {name}: {wall:.1f} s wall")
    return res


def main():
    t0 = time.time()
    if not os.path.exists(L.HELI):
        print(f"studies: {L.HELI} missing (cargo build --release --bin heli)", file=sys.stderr)
        return 1
    os.makedirs(RES, exist_ok=True)
    parts = dict(fixes=study_fixes(), hover=study_hover(), modes=study_modes(), sweep=study_trim_sweep(),
                 freq=study_blade_frequency(), methods=study_methods(),
                 cs=study_scenario("collective-step"), ws=study_scenario("wind-shear"))
    import studies_doc  # the text of docs/results.md (it imports this module for its constants)
    studies_doc.write_doc(parts, time.time() - t0)
    say(f"studies: done in {time.time() - t0:.0f} s; summary in docs/results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
