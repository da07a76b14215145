//! The aircraft data file: every number the model needs, SI units, with sources.
//!
//! The bundled file `resources/uh60a.json` is written by `scripts/make-aircraft-data.py` from the
//! reference data (`data/reference`, each block keeps its `source`). A user supplies another helicopter
//! by writing a file of the same form and passing its path (FMU parameter `aircraft_file`, CLI
//! `--aircraft`). Keys carry their units; stations are relative to the reference CG (docs/model.md §2).

use serde::{Deserialize, Serialize};
use std::path::Path;

/// The UH-60A data bundled with the library (same file as the FMU's `resources/uh60a.json`).
pub const UH60A_JSON: &str = include_str!("../../resources/uh60a.json");

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Aircraft {
    pub name: String,
    pub mass: MassData,
    pub main_rotor: MainRotorData,
    pub blade_structure: BladeStructureData,
    pub tail_rotor: TailRotorData,
    pub airfoil: AirfoilData,
    pub fuselage: FuselageData,
    pub stabilator: StabilatorData,
    pub fin: SurfaceData,
    pub interference: InterferenceData,
    pub rigging: RiggingData,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Inertia {
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    pub ixz: f64,
}

/// Mass data. The body origin is the CG of the rigid airframe, i.e. the aircraft without the
/// blades that a rotor carries (`blade_mass_in_airframe = false`); `inertia_kg_m2` is that rigid
/// airframe's about its CG (docs/model.md §7).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MassData {
    /// Gross mass, blades included (the FMU parameter `mass` overrides it).
    pub mass_kg: f64,
    pub inertia_kg_m2: Inertia,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RigidBladeData {
    /// Mass of one blade, kg.
    pub mass_kg: f64,
    pub s_beta_kg_m: f64,
    pub i_beta_kg_m2: f64,
    pub spring_n_m_per_rad: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MainRotorData {
    pub position_m: [f64; 3],
    pub shaft_forward_tilt_rad: f64,
    /// "ccw_from_above" or "cw_from_above".
    pub rotation: String,
    pub blades: usize,
    pub radius_m: f64,
    pub chord_m: f64,
    pub hinge_offset_m: f64,
    pub root_cutout_m: f64,
    pub tip_loss_b: f64,
    pub twist_r_over_r: Vec<f64>,
    pub twist_deg: Vec<f64>,
    pub swashplate_phase_deg: f64,
    pub delta3_deg: f64,
    pub rigid_blade: RigidBladeData,
    /// The blades' mass and inertia are in the airframe's data (as point masses at the hub);
    /// false: the rotor carries them (GenHel's main rotor).
    pub blade_mass_in_airframe: bool,
    pub structural_damping_ratio: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BladeStructureData {
    pub r_m: Vec<f64>,
    pub mass_per_length_kg_per_m: Vec<f64>,
    pub ei_flap_n_m2: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TailRotorData {
    pub position_m: [f64; 3],
    pub cant_deg: f64,
    pub blades: usize,
    pub radius_m: f64,
    pub chord_m: f64,
    pub rotor_speed_rad_s: f64,
    pub hinge_offset_m: f64,
    pub root_cutout_m: f64,
    pub tip_loss_b: f64,
    pub twist_deg_per_span: f64,
    pub delta3_deg: f64,
    pub rigid_blade: RigidBladeData,
    /// As for the main rotor: true for the UH-60A (GenHel's rigid body holds the tail rotor).
    pub blade_mass_in_airframe: bool,
    /// Added to the rigging's tail-rotor collective, which references the blade pitch at the
    /// root of its linear twist (GenHel's BIASTR), deg.
    pub pitch_bias_deg: f64,
    pub lift_slope_per_rad: f64,
    pub drag_d0: f64,
    pub drag_d1: f64,
    pub drag_d2: f64,
    pub cl_max: f64,
    pub fin_blockage: FinBlockageData,
}

/// The fin's blockage of the tail-rotor thrust (GenHel BVTTR, BVTTR1, VBVTTR): `hover` in hover,
/// blended quadratically in airspeed to `forward_flight` at `blend_speed_kt`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FinBlockageData {
    pub hover: f64,
    pub forward_flight: f64,
    pub blend_speed_kt: f64,
}

/// Blade-section tables in angle of attack (deg) and Mach; `full_range_*` beyond the bounded range.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AirfoilData {
    pub name: String,
    pub mach: Vec<f64>,
    pub aoa_deg: Vec<f64>,
    pub cl: Vec<Vec<f64>>,
    pub cd: Vec<Vec<f64>>,
    pub full_range_aoa_deg: Vec<f64>,
    pub full_range_cl: Vec<f64>,
    pub full_range_cd: Vec<f64>,
    pub cd_increment: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FuselageData {
    pub reference_point_m: [f64; 3],
    pub alpha_deg: Vec<f64>,
    pub drag_over_q_m2: Vec<f64>,
    pub lift_over_q_m2: Vec<f64>,
    pub pitch_over_q_m3: Vec<f64>,
    pub beta_deg: Vec<f64>,
    pub side_over_q_m2: Vec<f64>,
    pub roll_over_q_m3: Vec<f64>,
    pub yaw_over_q_m3: Vec<f64>,
    pub lift_increment_over_q_m2: Vec<f64>,
    pub abs_beta_deg: Vec<f64>,
    pub drag_increment_over_q_m2: Vec<f64>,
    pub pitch_increment_over_q_m3: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SurfaceData {
    pub area_m2: f64,
    pub position_m: [f64; 3],
    pub angle_deg: Vec<f64>,
    pub cl: Vec<f64>,
    pub cd: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StabSchedule {
    pub base_deg: f64,
    pub min_deg: f64,
    pub max_deg: f64,
    pub q_gain_deg_per_deg_s: f64,
    pub v_break_kt: f64,
    pub v_gain_deg_per_kt: f64,
    pub v_span_kt: f64,
    pub coll_v_start_kt: f64,
    pub coll_v_span_kt: f64,
    pub coll_gain: f64,
    pub coll_offset: f64,
    pub ay_gain: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StabilatorData {
    pub area_m2: f64,
    pub position_m: [f64; 3],
    pub angle_deg: Vec<f64>,
    pub cl: Vec<f64>,
    pub cd: Vec<f64>,
    pub schedule: StabSchedule,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Curve {
    pub x_deg: Vec<f64>,
    pub value: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WashTable {
    pub a1f_deg: Vec<f64>,
    pub chi_deg: Vec<f64>,
    pub value: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct InterferenceData {
    pub qratio_stab_vs_alpha: Curve,
    pub qratio_fin_vs_beta: Curve,
    pub downwash_stab_deg_vs_alpha: Curve,
    pub sidewash_fin_deg_vs_beta: Curve,
    pub fuselage_normal_wash: WashTable,
    pub stab_normal_wash: WashTable,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Linear1 {
    pub at_50: f64,
    #[serde(default)]
    pub per_pct_collective: f64,
    #[serde(default)]
    pub per_pct_lateral: f64,
    #[serde(default)]
    pub per_pct_longitudinal: f64,
    #[serde(default)]
    pub per_pct_pedal: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StickTravel {
    pub collective: f64,
    pub lateral: f64,
    pub longitudinal: f64,
    pub pedal: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RiggingData {
    pub stick_travel_in: StickTravel,
    pub theta0_main_deg: Linear1,
    pub a1c_deg: Linear1,
    pub b1c_deg: Linear1,
    pub theta0_tail_deg: Linear1,
}

impl Aircraft {
    /// The bundled UH-60A.
    pub fn uh60a() -> Aircraft {
        Self::from_json(UH60A_JSON).expect("bundled aircraft data are valid")
    }

    /// Parse an aircraft data file's text.
    pub fn from_json(text: &str) -> Result<Aircraft, String> {
        let a: Aircraft = serde_json::from_str(text).map_err(|e| e.to_string())?;
        a.check()?;
        Ok(a)
    }

    /// Read an aircraft data file from any path.
    pub fn from_file(path: &Path) -> Result<Aircraft, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Consistency checks a typo in a user's file would break.
    fn check(&self) -> Result<(), String> {
        let b = &self.blade_structure;
        if b.r_m.len() != b.mass_per_length_kg_per_m.len() + 1 || b.r_m.len() != b.ei_flap_n_m2.len() + 1 {
            return Err("blade_structure: r_m must have one more entry than the property lists".into());
        }
        let mr = &self.main_rotor;
        if !(mr.radius_m > 0.0 && mr.root_cutout_m < mr.tip_loss_b * mr.radius_m && mr.blades >= 2) {
            return Err("main_rotor: radius, root cut-out, tip loss or blade count inconsistent".into());
        }
        if self.mass.mass_kg <= 0.0 {
            return Err("mass.mass_kg must be positive".into());
        }
        for (name, b) in [("main_rotor", &mr.rigid_blade), ("tail_rotor", &self.tail_rotor.rigid_blade)] {
            if !(b.mass_kg > 0.0 && b.s_beta_kg_m > 0.0 && b.i_beta_kg_m2 > 0.0) {
                return Err(format!("{name}.rigid_blade: mass_kg, s_beta_kg_m and i_beta_kg_m2 must be positive"));
            }
        }
        let fb = &self.tail_rotor.fin_blockage;
        if !(fb.hover > 0.0 && fb.forward_flight > 0.0 && fb.blend_speed_kt > 0.0) {
            return Err("tail_rotor.fin_blockage: hover, forward_flight and blend_speed_kt must be positive".into());
        }
        Ok(())
    }
}
