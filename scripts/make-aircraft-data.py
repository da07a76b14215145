#!/usr/bin/env python3
"""Writes resources/uh60a.json, the UH-60A aircraft data file of HeliElastic.

Reads the reference CSVs in data/reference (each names its source in its first line) and the
constants of uh60a_model_parameters.csv (copied below by hand, each with its source), converts
everything to SI and writes one JSON file whose keys carry their units. Run it again only when the
reference data change; the JSON is committed and is what the library, the CLI and the FMU read.
"""
import csv, json, math, pathlib, sys

HERE = pathlib.Path(__file__).resolve().parent
DATA = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else HERE.parent / "data" / "reference"
OUT = HERE.parent / "resources" / "uh60a.json"
FT, IN, FT2, FT3, DEG = 0.3048, 0.0254, 0.3048**2, 0.3048**3, math.pi / 180
SLUGFT2 = 1.35581795  # kg m^2 per slug ft^2


def rows(name):
    with open(DATA / name) as f:
        first = f.readline().strip().strip('"')
        return first.lstrip("# "), list(csv.DictReader(f))


def station(fs, wl, bl=0.0):
    """Aircraft station (in) to a point relative to the body origin (m), docs/model.md §2."""
    return [(CG_FS - fs) * IN, -bl * IN, (CG_WL - wl) * IN]


# GenHel (J-GenHel H60_constants.jl): the aircraft CG at FS 358.0 / WL 248.2 includes the four
# main-rotor blades (WBLADE = 256.9 lb each, at the hub FS 341.25 / WL 315.0); GenHel's rigid body
# is the aircraft without them (WEIGHTNR = WEIGHT - NB*WBLADE, its CG FSCGB / WLCGB), and the
# blades' loads, inertial ones included, reach it through the hub. The body origin here is that
# rigid body's CG, so that the blades are counted once (docs/model.md §7).
GW_LB, WBLADE_LB, NB_MR, FS_MR, WL_MR = 16000.0, 256.9, 4, 341.25, 315.0
AIRCRAFT_CG_FS, AIRCRAFT_CG_WL = 358.0, 248.2
W_NR = GW_LB - NB_MR * WBLADE_LB
CG_FS = (GW_LB * AIRCRAFT_CG_FS - NB_MR * WBLADE_LB * FS_MR) / W_NR
CG_WL = (GW_LB * AIRCRAFT_CG_WL - NB_MR * WBLADE_LB * WL_MR) / W_NR
LB = 0.45359237
src_params = "uh60a_model_parameters.csv: terragord7/J-GenHel H60_constants.jl (Howlett NASA CR-166309), Hilbert NASA TM-85890"

# --- blade structure -------------------------------------------------------------------------
src_blade, brow = rows("uh60a_blade_structural_properties.csv")
def piecewise(prop):
    pts = [(float(r["r_mm"]) / 1000, float(r["value"])) for r in brow if r["property"] == prop]
    bounds, vals = [pts[0][0]], []
    for (r0, v0), (r1, v1) in zip(pts[0::2], pts[1::2]):
        assert abs(r0 - bounds[-1]) < 1e-9 and v0 == v1
        if r1 > r0:
            bounds.append(r1); vals.append(v0)
    return bounds, vals
mb, mv = piecewise("mass_per_length")
eb, ev = piecewise("EI_flap")
# merge the two piecewise-constant distributions on the union of their breakpoints
grid = sorted(set(round(x, 6) for x in mb + eb))
def at(bounds, vals, x):
    for i in range(len(vals)):
        if bounds[i] <= x < bounds[i + 1]:
            return vals[i]
    return vals[-1]
mid = [(a + b) / 2 for a, b in zip(grid[:-1], grid[1:])]
blade_structure = {
    "source": src_blade,
    "note": "piecewise constant between consecutive r_m; r from the rotor centre; the zero-mass first bay (hinge fitting) is kept as given",
    "r_m": grid,
    "mass_per_length_kg_per_m": [at(mb, mv, x) for x in mid],
    "ei_flap_n_m2": [at(eb, ev, x) for x in mid],
}

# --- airfoil ---------------------------------------------------------------------------------
src_af, arow = rows("uh60a_genhel_sc1095_airfoil_tables.csv")
def bounded(tab):
    machs = sorted({float(r["mach"]) for r in arow if r["table"] == tab})
    aoas = sorted({float(r["aoa_deg"]) for r in arow if r["table"] == tab})
    val = {(float(r["mach"]), float(r["aoa_deg"])): float(r["value"]) for r in arow if r["table"] == tab}
    return machs, aoas, [[val[(m, a)] for a in aoas] for m in machs]
def unbounded(tab):
    pts = sorted((float(r["aoa_deg"]), float(r["value"])) for r in arow if r["table"] == tab)
    return [p[0] for p in pts], [p[1] for p in pts]
machs, aoas, cl = bounded("CLR0BT")
_, _, cd = bounded("CDR0BT")
ua, ucl = unbounded("CLR0UT")
_, ucd = unbounded("CDR0UT")
airfoil = {
    "source": src_af + " Only the SC1095 (R0) tables are used, as in J-GenHel, with its drag increment DCDMR.",
    "name": "SC1095",
    "mach": machs, "aoa_deg": aoas, "cl": cl, "cd": cd,
    "full_range_aoa_deg": ua, "full_range_cl": ucl, "full_range_cd": ucd,
    "cd_increment": 0.002,
}

# --- fuselage --------------------------------------------------------------------------------
src_fa, farow = rows("uh60a_genhel_fuselage_vs_alpha.csv")
src_fb, fbrow = rows("uh60a_genhel_fuselage_vs_beta.csv")
fuselage = {
    "source": src_fa + " | " + src_fb,
    "reference_point_m": station(345.5, 234.0),
    "alpha_deg": [float(r["alpha_deg"]) for r in farow],
    "drag_over_q_m2": [float(r["D_over_q_ft2"]) * FT2 for r in farow],
    "lift_over_q_m2": [float(r["L_over_q_ft2"]) * FT2 for r in farow],
    "pitch_over_q_m3": [float(r["M_over_q_ft3"]) * FT3 for r in farow],
    "beta_deg": [float(r["beta_deg"]) for r in fbrow],
    "side_over_q_m2": [float(r["Y_over_q_ft2"]) * FT2 for r in fbrow],
    "roll_over_q_m3": [float(r["Roll_over_q_ft3"]) * FT3 for r in fbrow],
    "yaw_over_q_m3": [float(r["Yaw_over_q_ft3"]) * FT3 for r in fbrow],
    "lift_increment_over_q_m2": [float(r["dL_over_q_ft2"]) * FT2 for r in fbrow],
    "abs_beta_deg": [float(r["abs_beta_deg"]) for r in fbrow if r["abs_beta_deg"]],
    "drag_increment_over_q_m2": [float(r["dD_over_q_ft2"]) * FT2 for r in fbrow if r["abs_beta_deg"]],
    "pitch_increment_over_q_m3": [float(r["dM_over_q_ft3"]) * FT3 for r in fbrow if r["abs_beta_deg"]],
}

# --- tail surfaces and interference ----------------------------------------------------------
src_ts, tsrow = rows("uh60a_genhel_tail_surfaces.csv")
src_ei, eirow = rows("uh60a_genhel_empennage_interference.csv")
src_rw, rwrow = rows("uh60a_genhel_rotorwash_interaction.csv")
def eitab(name):
    pts = [(float(r["x_deg"]), float(r["value"])) for r in eirow if r["table"] == name]
    return {"x_deg": [p[0] for p in pts], "value": [p[1] for p in pts]}
chis = [float(k[4:]) for k in rwrow[0].keys() if k.startswith("chi_")]
def rwtab(name):
    rs = [r for r in rwrow if r["table"] == name]
    return {"a1f_deg": [float(r["a1f_deg"]) for r in rs], "chi_deg": chis,
            "value": [[float(r["chi_%d" % c]) for c in chis] for r in rs]}
angles = [float(r["angle_deg"]) for r in tsrow]
stabilator = {
    "source": src_ts + " | schedule: uh60a_genhel_stabilator_schedule_computed.csv header (terragord7/J-GenHel stabSched.jl)",
    "area_m2": 45.0 * FT2, "position_m": station(700.0, 244.0),
    "angle_deg": angles, "cl": [float(r["CL_stab"]) for r in tsrow], "cd": [float(r["CD_stab"]) for r in tsrow],
    "schedule": {"base_deg": 42.0, "min_deg": -8.0, "max_deg": 39.0, "q_gain_deg_per_deg_s": 0.16,
                  "v_break_kt": 80.0, "v_gain_deg_per_kt": -0.1119, "v_span_kt": 67.0,
                  "coll_v_start_kt": 30.0, "coll_v_span_kt": 50.0, "coll_gain": 0.003286, "coll_offset": 0.67,
                  "ay_gain": -0.0433},
}
fin = {"source": src_ts, "area_m2": 32.3 * FT2, "position_m": station(695.0, 273.0),
       "angle_deg": angles, "cl": [float(r["CL_fin"]) for r in tsrow], "cd": [float(r["CD_fin"]) for r in tsrow]}
interference = {
    "source": src_ei + " | " + src_rw,
    "qratio_stab_vs_alpha": eitab("qloss_HT_vs_alpha"),
    "qratio_fin_vs_beta": eitab("qloss_VT_vs_psi"),
    "downwash_stab_deg_vs_alpha": eitab("downwash_eps_deg_vs_alpha"),
    "sidewash_fin_deg_vs_beta": eitab("sidewash_sigma_deg_vs_psi"),
    "fuselage_inplane_wash": rwtab("FKXWFT"), "fuselage_normal_wash": rwtab("FKZWFT"),
    "stab_inplane_wash": rwtab("FKXH1T"), "stab_normal_wash": rwtab("FKZH1T"),
}

# --- twist -----------------------------------------------------------------------------------
src_tw, twrow = rows("uh60a_genhel_mr_twist.csv")

# --- controls --------------------------------------------------------------------------------
src_mix, mixrow = rows("uh60_genhel_control_mixing_samples.csv")
def sample(axis, pct, col):
    return next(float(r[col]) for r in mixrow if r["axis"] == axis and float(r["stick_percent"]) == pct)
def slope(axis, col):
    return (sample(axis, 100, col) - sample(axis, 0, col)) / 100.0
# GenHel's mixing (J-GenHel control_mixing.jl) as the samples give it: out1 is the lateral cyclic
# A1c (the cos(psi + dpsi) term) with the lateral stick 0 % = full left; out2 is the longitudinal
# cyclic B1c (the sin(psi + dpsi) term) itself, with the longitudinal stick measured from FULL
# FORWARD (0 % = full forward: B1c = -16.9 deg, forward disc tilt; 100 % = full aft: +12.7 deg),
# and collective up adds forward cyclic (out2 +0.13, -2.13, -4.39 deg at 0/50/100 % collective).
# Our longitudinal stick L (100 % = full forward) is the samples' 100 - L: B1c(L) = out2(100 - L),
# which keeps the 50 % bias and both crossfeeds as GenHel has them (docs/model.md §9).
rigging = {
    "source": src_mix + " Linear fits through the 0/50/100 % samples (the mixing is linear).",
    "convention": "stick percent: collective 0 = full down; lateral 100 = full right; longitudinal 100 = full forward; pedal 100 = full right. Blade angles in deg: theta = theta0 + twist + A1c cos(psi+dpsi) + B1c sin(psi+dpsi), psi from the tail in the direction of rotation. A1c = out1 of the samples (their lateral stick runs left to right as ours); B1c = out2 with the samples' longitudinal stick = 100 - ours (the samples measure it from full forward); collective and pedal run as ours. Main-rotor theta0 at the root of the twist table; tail-rotor theta0 is GenHel's collective before its pitch bias (tail_rotor.pitch_bias_deg).",
    "stick_travel_in": {"collective": 10.0, "lateral": 10.0, "longitudinal": 10.0, "pedal": 5.38},
    "theta0_main_deg": {"at_50": sample("col", 50, "theta0_MR_deg"), "per_pct_collective": slope("col", "theta0_MR_deg")},
    "a1c_deg": {"at_50": sample("lat", 50, "out1_cyclic_deg"), "per_pct_lateral": slope("lat", "out1_cyclic_deg"),
                 "per_pct_collective": slope("col", "out1_cyclic_deg")},
    "b1c_deg": {"at_50": sample("lon", 50, "out2_cyclic_deg"), "per_pct_longitudinal": -slope("lon", "out2_cyclic_deg"),
                 "per_pct_collective": slope("col", "out2_cyclic_deg"), "per_pct_pedal": slope("ped", "out2_cyclic_deg")},
    "theta0_tail_deg": {"at_50": sample("ped", 50, "theta0_TR_deg"), "per_pct_pedal": slope("ped", "theta0_TR_deg"),
                         "per_pct_collective": slope("col", "theta0_TR_deg")},
}

aircraft = {
    "name": "UH-60A Black Hawk",
    "format": "HeliElastic aircraft data, version 1. SI units; each key names its unit; stations converted from FS/WL/BL (in) relative to the reference CG by docs/model.md section 2 (x forward, y right, z down).",
    "mass": {"source": src_params + " (J-GenHel gross weight 16000 lb; paper: 7257.9 kg)",
             "note": "mass_kg is the gross mass, blades included. The inertia is GenHel's rigid body: the aircraft without the main-rotor blades, about its CG (the body origin, airframe_cg_station_in); the main-rotor blades' mass and inertia enter through the rotor (main_rotor.blade_mass_in_airframe = false). The tail-rotor blades are part of GenHel's rigid body (point masses at the tail-rotor hub; tail_rotor.blade_mass_in_airframe = true).",
             "mass_kg": 7257.9,
             "inertia_kg_m2": {"ixx": 4659 * SLUGFT2, "iyy": 38512 * SLUGFT2, "izz": 36796 * SLUGFT2, "ixz": 1882 * SLUGFT2},
             "cg_station_in": {"fs": AIRCRAFT_CG_FS, "wl": AIRCRAFT_CG_WL},
             "airframe_cg_station_in": {"fs": CG_FS, "wl": CG_WL}},
    "main_rotor": {
        "source": src_params,
        "position_m": station(341.25, 315.0),
        "shaft_forward_tilt_rad": 3.0 * DEG,
        "rotation": "ccw_from_above",
        "blades": 4, "radius_m": 26.83 * FT, "chord_m": 1.73 * FT,
        "hinge_offset_m": 1.25 * FT, "root_cutout_m": (1.25 + 2.25) * FT, "tip_loss_b": 0.97,
        "tip_loss_note": "tip loss removes lift beyond B R, not drag: the profile drag is integrated to the tip",
        "twist_r_over_r": [float(r["r_over_R"]) for r in twrow], "twist_deg": [float(r["twist_deg"]) for r in twrow],
        "twist_source": src_tw,
        "swashplate_phase_deg": -9.7, "delta3_deg": 0.0,
        "rigid_blade": {"mass_kg": WBLADE_LB * LB, "s_beta_kg_m": 86.7 * 14.5939029 * FT, "i_beta_kg_m2": 1512.6 * SLUGFT2, "spring_n_m_per_rad": 0.0},
        "blade_mass_in_airframe": False,
        "structural_damping_ratio": 0.0,
        "airfoil": "sc1095",
    },
    "blade_structure": blade_structure,
    "tail_rotor": {
        "source": src_params + ". Root cut-out not in the sources: 0.15 R assumed. S_beta and the blade mass from I_beta assuming a uniform blade from the hub (S = 1.5 I / R, m = 3 I / R^2). Collective: GenHel's (Bailey) form references the blade pitch at the root with its linear twist, plus the bias BIASTR = 5 deg (J-GenHel GenHel.jl: THETTR = THETTRC + BIASTR). Fin blockage: GenHel's BVTTR 0.9 in hover, blended as 0.9 + 0.1 (V/30 kt)^2 to BVTTR1 = 1.0 at VBVTTR = 30 kt (V from the body u, w).",
        "position_m": station(732.0, 324.7, -14.0),
        "cant_deg": 20.0, "thrust_direction": "starboard",
        "blades": 4, "radius_m": 5.5 * FT, "chord_m": 0.81 * FT, "rotor_speed_rad_s": 124.62,
        "hinge_offset_m": 0.0, "root_cutout_m": 0.15 * 5.5 * FT, "tip_loss_b": 0.92,
        "twist_deg_per_span": -17.2, "delta3_deg": 35.0,
        "rigid_blade": {"mass_kg": 3.0 * 3.1 * SLUGFT2 / (5.5 * FT) ** 2, "s_beta_kg_m": 1.5 * 3.1 * SLUGFT2 / (5.5 * FT), "i_beta_kg_m2": 3.1 * SLUGFT2, "spring_n_m_per_rad": 0.0},
        "blade_mass_in_airframe": True,
        "pitch_bias_deg": 5.0,
        "lift_slope_per_rad": 5.73, "drag_d0": 0.0087, "drag_d1": -0.0216, "drag_d2": 0.4, "cl_max": 1.2,
        "fin_blockage": {"hover": 0.9, "forward_flight": 1.0, "blend_speed_kt": 30.0},
    },
    "airfoil": airfoil,
    "fuselage": fuselage,
    "stabilator": stabilator,
    "fin": fin,
    "interference": interference,
    "rigging": rigging,
}
OUT.write_text(json.dumps(aircraft, indent=1) + "\n")
print("wrote", OUT)
