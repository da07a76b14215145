//! FMU states (FMI 2.0 §2.1.8, "Getting and Setting the Complete FMU State"): the copy that
//! fmi2GetFMUstate hands out as an opaque `fmi2FMUstate`, and its serialized form.
//!
//! Serialized format, version 2 (all integers little-endian):
//!
//! ```text
//! magic        16 bytes  Model::MAGIC (HeliElastic: "HELIELASTIC-FMU2")
//! version      u32       2
//! guid         str       the GUID of the modelDescription.xml that wrote it
//! machine      u8        FMI state-machine state (MachineState::code)
//! start_time   f64
//! tolerance    u8 flag + f64
//! stop_time    u8 flag + f64
//! time         f64       the communication point
//! n_values     u32       then, per parameter/input: name (str), type tag (u8 'R','I','B','S'), value
//! model        the bytes of Model::write_snapshot (HeliElastic: u8 flag + u64 length + the
//!              bytes of the simulation's Snapshot::to_bytes, itself versioned)
//! crc32        u32       CRC-32 (IEEE 802.3) of every byte before it
//! ```
//!
//! where `str` is a u32 byte length and UTF-8 bytes. Values are stored by name, so the format
//! describes itself. Reading first checks the length and the checksum over the whole byte string
//! (a flipped bit, a truncation or an appended byte is refused before anything is parsed), then
//! refuses another magic, another version, a different GUID, unknown or repeated names, type
//! mismatches, non-finite or inconsistent times (the communication point before the start time
//! or after the stop time) and trailing bytes, each with a message. What
//! the values must obey and whether they agree with the model's part is the model's to check
//! ([`Model::restore`], which also runs on fmi2SetFMUstate).

use super::codec::{Reader, Writer};
use super::machine::MachineState;
use super::model::{Experiment, Model};
use super::values::{Causality, Value};

pub const VERSION: u32 = 2;

/// The bytes of the trailing checksum.
const CHECKSUM_BYTES: usize = 4;

/// Everything needed to put an instance back where it was.
pub struct FmuState<M: Model> {
    /// `!M::TAG` while the state is alive (a best-effort check of pointers handed back).
    pub tag: u64,
    /// The index of the instance's model in `M::MODELS`.
    pub model: usize,
    pub machine: MachineState,
    pub experiment: Experiment,
    /// The communication point.
    pub time: f64,
    /// The parameters and inputs.
    pub values: Vec<(M::Id, Value)>,
    pub snapshot: M::Snapshot,
}

impl<M: Model> FmuState<M> {
    /// The serialized state; `table` is the model's variable table (for the names).
    pub fn to_bytes(&self, guid: &str, table: &[super::values::Variable<M::Id>]) -> Vec<u8> {
        let mut w = Writer(Vec::new());
        w.0.extend_from_slice(M::MAGIC);
        w.u32(VERSION);
        w.str(guid);
        w.u8(self.machine.code());
        w.f64(self.experiment.start_time);
        w.opt_f64(self.experiment.tolerance);
        w.opt_f64(self.experiment.stop_time);
        w.f64(self.time);
        w.u32(self.values.len() as u32);
        for (id, value) in &self.values {
            w.str(table.iter().find(|v| v.id == *id).map_or("?", |v| v.name));
            match value {
                Value::Real(x) => {
                    w.u8(b'R');
                    w.f64(*x)
                }
                Value::Integer(i) => {
                    w.u8(b'I');
                    w.u32(*i as u32)
                }
                Value::Boolean(b) => {
                    w.u8(b'B');
                    w.u8(*b as u8)
                }
                Value::String(s) => {
                    w.u8(b'S');
                    w.str(s)
                }
            }
        }
        M::write_snapshot(&self.snapshot, &mut w);
        let crc = crc32fast::hash(&w.0);
        w.u32(crc);
        w.0
    }

    /// Reads a serialized state of model `model` (whose GUID is `guid` and table `table`).
    pub fn from_bytes(
        bytes: &[u8],
        model: usize,
        guid: &str,
        table: &[super::values::Variable<M::Id>],
    ) -> Result<FmuState<M>, String> {
        if bytes.len() < M::MAGIC.len() + 4 + CHECKSUM_BYTES {
            return Err(format!("serialized FMU state of {} bytes is too short to be one", bytes.len()));
        }
        if &bytes[..M::MAGIC.len()] != M::MAGIC {
            return Err(format!("not a serialized {} FMU state (bad magic number)", M::NAME));
        }
        let (body, tail) = bytes.split_at(bytes.len() - CHECKSUM_BYTES);
        let stored = u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]);
        let computed = crc32fast::hash(body);
        if stored != computed {
            return Err(format!(
                "serialized FMU state is corrupted: its CRC-32 is {computed:#010x}, the stored one {stored:#010x} \
                 (a changed, missing or added byte)"
            ));
        }
        let mut r = Reader::new(body);
        r.take(M::MAGIC.len(), "the magic number")?;
        let version = r.u32("the format version")?;
        if version != VERSION {
            return Err(format!("serialized FMU state has format version {version}; this FMU reads version {VERSION}"));
        }
        let their_guid = r.str("the GUID")?;
        if their_guid != guid {
            return Err(format!("serialized FMU state comes from the model with GUID {their_guid}, not {guid}"));
        }
        let code = r.u8("the state-machine state")?;
        let machine = MachineState::from_code(code)
            .ok_or_else(|| format!("serialized FMU state: unknown state-machine code {code}"))?;
        let experiment = Experiment {
            start_time: r.f64("the start time")?,
            tolerance: r.opt_f64("the tolerance")?,
            stop_time: r.opt_f64("the stop time")?,
        };
        let time = r.f64("the communication point")?;
        check_times(&experiment, time)?;
        let n = r.u32("the number of values")?;
        let mut values: Vec<(M::Id, Value)> = Vec::with_capacity((n as usize).min(table.len()));
        for _ in 0..n {
            let name = r.str("a variable name")?;
            let var = table
                .iter()
                .find(|v| v.name == name && v.causality != Causality::Output)
                .ok_or_else(|| format!("serialized FMU state holds the unknown variable `{name}`"))?;
            if values.iter().any(|(id, _)| *id == var.id) {
                return Err(format!("serialized FMU state holds `{name}` twice"));
            }
            let value = match r.u8("a type tag")? {
                b'R' => Value::Real(r.f64(&name)?),
                b'I' => Value::Integer(r.u32(&name)? as i32),
                b'B' => Value::Boolean(r.u8(&name)? != 0),
                b'S' => Value::String(r.str(&name)?),
                t => return Err(format!("serialized FMU state: unknown type tag {t} for `{name}`")),
            };
            if value.ty() != var.ty {
                return Err(format!("serialized FMU state: `{name}` has the wrong type"));
            }
            values.push((var.id, value));
        }
        let snapshot = M::read_snapshot(&mut r)?;
        if r.remaining() != 0 {
            return Err(format!("serialized FMU state has {} trailing bytes", r.remaining()));
        }
        Ok(FmuState { tag: !M::TAG, model, machine, experiment, time, values, snapshot })
    }
}

/// The times of an FMU state must be finite and in order: start time ≤ communication point ≤
/// stop time (when set), a positive tolerance (when set).
pub fn check_times(experiment: &Experiment, time: f64) -> Result<(), String> {
    let Experiment { start_time, tolerance, stop_time } = *experiment;
    let bad = |what: String| Err(format!("serialized FMU state: {what}"));
    if !start_time.is_finite() || !time.is_finite() {
        return bad(format!("start time {start_time} and communication point {time} must be finite"));
    }
    if time < start_time {
        return bad(format!("communication point {time} is before the start time {start_time}"));
    }
    if let Some(tol) = tolerance {
        if !(tol.is_finite() && tol > 0.0) {
            return bad(format!("tolerance {tol} is not a positive finite number"));
        }
    }
    if let Some(stop) = stop_time {
        if !stop.is_finite() || stop < start_time || time > stop + 1e-9 * stop.abs().max(1.0) {
            return bad(format!("stop time {stop} is not finite or not after the start time {start_time} and the communication point {time}"));
        }
    }
    Ok(())
}
