//! A snapshot of a run: everything that changes, enough to continue it exactly.

use super::quantize_time;
use crate::physics::controls::Sticks;
use crate::physics::helicopter::{Layout, N_SLOW};
use crate::vocabulary::{Inputs, ModelError, Parameters};
use serde::{Deserialize, Serialize};

/// Everything that changes during a run: enough to continue it exactly (fmi2Get/SetFMUstate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub time: f64,
    /// The time as the master asked for it (`time` is on the internal grid).
    pub requested_time: f64,
    pub state: Vec<f64>,
    pub blade_acceleration: Vec<f64>,
    pub inputs: Inputs,
    pub trim_sticks: Sticks,
    /// The adaptive Runge-Kutta pair's proposal for its next step (0: none).
    pub proposed_step: f64,
    pub start_time: f64,
    pub initial_state: Vec<f64>,
    pub parameters: Parameters,
    /// The staggered schemes' slow-state derivative at the start of the last step and that
    /// step's start time (the curvature of their predictor), if any.
    #[serde(default)]
    pub previous_first_stage: Option<(f64, Vec<f64>)>,
    /// Integrator 2's linearised-load defect at the end of the last step and that step's length.
    #[serde(default)]
    pub previous_defect: Option<(f64, Vec<f64>)>,
}

impl Snapshot {
    /// Whether the snapshot can be continued from: the parameters and inputs obey their rules,
    /// every number is finite, the vectors have the lengths of the model's state, the times are
    /// in order (start ≤ time, `time` the grid point of `requested_time`), the trimmed sticks
    /// inside their travel [0, 100] %, the step proposal non-negative. The error names the
    /// first field that is not.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |m: String| Err(ModelError::State(m));
        self.parameters.validate()?;
        self.inputs.check()?;
        // the layout of the parameters' blade (modes beyond the first add states, docs/model.md §3)
        let modes = if self.parameters.elastic_blade { self.parameters.blade_modes.max(1) as usize } else { 1 };
        let lay = Layout { modes };
        let lengths = [
            ("state", self.state.len(), lay.n_states()),
            ("blade_acceleration", self.blade_acceleration.len(), lay.n_blade()),
            ("initial_state", self.initial_state.len(), lay.n_states()),
        ];
        for (name, len, want) in lengths {
            if len != want {
                return bad(format!("`{name}` has {len} values, not {want}"));
            }
        }
        let vectors = [
            ("state", &self.state),
            ("blade_acceleration", &self.blade_acceleration),
            ("initial_state", &self.initial_state),
        ];
        for (name, v) in vectors {
            if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return bad(format!("`{name}[{i}]` = {x} is not finite"));
            }
        }
        let scalars = [
            ("time", self.time),
            ("requested_time", self.requested_time),
            ("start_time", self.start_time),
            ("proposed_step", self.proposed_step),
        ];
        for (name, x) in scalars {
            if !x.is_finite() {
                return bad(format!("`{name}` = {x} is not finite"));
            }
        }
        if self.proposed_step < 0.0 {
            return bad(format!("`proposed_step` = {} is negative", self.proposed_step));
        }
        if self.time != quantize_time(self.requested_time) || self.requested_time < self.start_time {
            return bad(format!(
                "times out of order: start {} s, time {} s, requested time {} s",
                self.start_time, self.time, self.requested_time
            ));
        }
        for (name, x) in [
            ("collective", self.trim_sticks.collective),
            ("lateral", self.trim_sticks.lateral),
            ("longitudinal", self.trim_sticks.longitudinal),
            ("pedal", self.trim_sticks.pedal),
        ] {
            if !(0.0..=100.0).contains(&x) {
                return bad(format!("trimmed {name} stick {x} % is outside its travel [0, 100] %"));
            }
        }
        let history = [
            ("previous_first_stage", &self.previous_first_stage, N_SLOW),
            ("previous_defect", &self.previous_defect, lay.n_blade()),
        ];
        for (name, h, want) in history {
            if let Some((t, k)) = h {
                if !t.is_finite() || k.len() != want || !k.iter().all(|x| x.is_finite()) {
                    return bad(format!("`{name}` is not {want} finite values at a finite time"));
                }
            }
        }
        Ok(())
    }
}

const SNAPSHOT_MAGIC: &[u8] = b"HeliElastic state\n";
const SNAPSHOT_VERSION: u32 = 1;

impl Snapshot {
    /// Versioned, self-describing bytes: a magic line, the format version (u32 little endian),
    /// then the snapshot as JSON (field names and values; floats round-trip exactly).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = SNAPSHOT_MAGIC.to_vec();
        out.extend_from_slice(&SNAPSHOT_VERSION.to_le_bytes());
        out.extend_from_slice(serde_json::to_string(self).expect("snapshot serializes").as_bytes());
        out
    }

    pub fn from_bytes(b: &[u8]) -> Result<Snapshot, ModelError> {
        let n = SNAPSHOT_MAGIC.len();
        if b.len() < n + 4 || &b[..n] != SNAPSHOT_MAGIC {
            return Err(ModelError::State("not a HeliElastic state (magic line missing)".into()));
        }
        let version = u32::from_le_bytes([b[n], b[n + 1], b[n + 2], b[n + 3]]);
        if version != SNAPSHOT_VERSION {
            return Err(ModelError::State(format!(
                "state format version {version}, this build reads {SNAPSHOT_VERSION}"
            )));
        }
        serde_json::from_slice(&b[n + 4..]).map_err(|e| ModelError::State(format!("state content: {e}")))
    }
}
