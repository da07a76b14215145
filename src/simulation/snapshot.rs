//! A snapshot of a run: everything that changes, enough to continue it exactly.

use crate::physics::controls::Sticks;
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
