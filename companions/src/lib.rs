//! Two small FMI 2.0 Co-Simulation FMUs in one binary, to couple with HeliElastic:
//!
//! * **WindShear**: the MIL-F-8785C shear wind at the input `altitude`
//!   (`helielastic::physics::atmosphere::WindShear::wind_ned`, the very function of HeliElastic's
//!   built-in shear), blowing from `heading` once the communication point t ≥ `start_time`.
//! * **RateDamper**: `lateral_delta = -k_p p`, `longitudinal_delta = +k_q q`,
//!   `pedal_delta = -k_r r` (%), each opposing its rate with HeliElastic's stick conventions.
//!
//! A companion is its variable table (`table.rs`) and its [`compute`]; everything FMI is
//! HeliElastic's kit (`helielastic::fmi`), which [`Companions`] serves and whose
//! `fmi2_exports!` emits the C functions in [`exports`]. `scripts/build-fmu` packages this
//! cdylib twice (`dist/WindShear.fmu` with `binaries/linux64/WindShear.so`,
//! `dist/RateDamper.fmu` with `RateDamper.so`), each with its generated modelDescription.xml;
//! fmi2Instantiate selects the model by the GUID.
//!
//! Both models are memoryless: the outputs are a function of the parameters, the inputs and
//! (WindShear) the communication point, recomputed after every change of either. A value must
//! be a finite number inside the range of its row, checked when it is set. An FMU state is the
//! kit's (state machine, time, the parameters and inputs): there is nothing else.

#![deny(unsafe_code)]

pub mod scalar_variable;
pub mod table;

use helielastic::fmi::codec::{Reader, Writer};
use helielastic::fmi::{Context, Failure, Model};
use helielastic::physics::atmosphere::WindShear;
use helielastic::vocabulary::scalar_variable::{Causality, Value, Variable};
use helielastic::vocabulary::ModelError;
use std::path::PathBuf;
use table::COMPANIONS;

/// The GUIDs of the generated modelDescription.xml files (build.rs), in [`table::COMPANIONS`]
/// order.
pub const GUIDS: [&str; 2] = [env!("GUID_WindShear"), env!("GUID_RateDamper")];
/// The generated modelDescription.xml files, in [`table::COMPANIONS`] order.
pub const MODEL_DESCRIPTIONS: [&str; 2] = [
    include_str!(concat!(env!("OUT_DIR"), "/WindShear.xml")),
    include_str!(concat!(env!("OUT_DIR"), "/RateDamper.xml")),
];

/// The outputs of companion `index` of [`table::COMPANIONS`] from its parameters and inputs
/// at time `t` (`v`: every variable's value, by value reference).
pub fn compute(index: usize, v: &mut [f64], t: f64) {
    if index == 0 {
        let shear = WindShear { w20: v[0], z0: v[1], start_time: v[2], from_heading: v[3] };
        let w = shear.wind_ned(t >= shear.start_time, v[4]);
        v[5..8].copy_from_slice(w.as_slice());
    } else {
        let (k_p, k_q, k_r, p, q, r) = (v[0], v[1], v[2], v[3], v[4], v[5]);
        v[6..9].copy_from_slice(&[-k_p * p, k_q * q, -k_r * r]);
    }
}

/// One instance of a companion: which one and the values of its variables (by value reference).
pub struct Companions {
    index: usize,
    values: Vec<f64>,
}

impl Companions {
    fn table(&self) -> &'static [Variable<u32>] {
        COMPANIONS[self.index].variables
    }

    /// The start values and the outputs they give at `t`.
    fn start(&mut self, t: f64) {
        self.values = self.table().iter().map(|v| v.start.real()).collect();
        compute(self.index, &mut self.values, t);
    }
}

impl Model for Companions {
    type Id = u32;
    type Snapshot = ();

    const NAME: &'static str = "heli-companions";
    const MODELS: &'static [(&'static str, &'static str)] =
        &[(table::WIND_SHEAR.id, GUIDS[0]), (table::RATE_DAMPER.id, GUIDS[1])];
    const TAG: u64 = 0x4845_4c49_434f_4d50; // "HELICOMP"
    const MAGIC: &'static [u8; 16] = b"HELI-COMPANIONS1";
    const TEST_PANIC_ENV: &'static str = "HELI_COMPANIONS_TEST_PANIC";

    fn instantiate(index: usize, _resources: Result<PathBuf, String>) -> Self {
        let mut c = Companions { index, values: Vec::new() };
        c.start(0.0);
        c
    }

    fn variables(&self) -> &'static [Variable<u32>] {
        self.table()
    }

    fn get(&mut self, id: u32, _cx: &Context) -> Result<Value, Failure> {
        Ok(Value::Real(self.values[id as usize]))
    }

    /// Each value must be a finite number inside the range of its row; all or none are stored.
    fn set(&mut self, items: Vec<(u32, Value)>, cx: &Context) -> Result<(), Failure> {
        let mut checked = Vec::with_capacity(items.len());
        for (id, value) in items {
            let v = &self.table()[id as usize];
            let x =
                value.number().ok_or(ModelError::WrongType { name: v.name, ty: "a Real", given: value.ty().name() })?;
            ModelError::check(v, x)?;
            checked.push((id as usize, x));
        }
        for (i, x) in checked {
            self.values[i] = x;
        }
        compute(self.index, &mut self.values, cx.time);
        Ok(())
    }

    fn initialize(&mut self, cx: &Context) -> Result<(), Failure> {
        compute(self.index, &mut self.values, cx.time);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _cx: &Context) -> Result<(), Failure> {
        compute(self.index, &mut self.values, t + h);
        Ok(())
    }

    fn reset(&mut self, cx: &Context) {
        self.start(cx.time);
    }

    fn snapshot(&self) -> Result<(), Failure> {
        Ok(())
    }

    fn restore(&mut self, items: Vec<(u32, Value)>, _: &(), cx: &Context) -> Result<(), Failure> {
        let mut values: Vec<f64> = self.table().iter().map(|v| v.start.real()).collect();
        for (id, value) in items {
            let v = &self.table()[id as usize];
            match (v.causality, value) {
                (Causality::Parameter | Causality::Input, Value::Real(x)) => {
                    // a deserialized state may have been forged: its values obey their rules
                    ModelError::check(v, x)?;
                    values[id as usize] = x
                }
                (_, value) => {
                    return Err(ModelError::WrongType { name: v.name, ty: "a Real", given: value.ty().name() }.into())
                }
            }
        }
        compute(self.index, &mut values, cx.time);
        self.values = values;
        Ok(())
    }

    fn write_snapshot(_: &(), _: &mut Writer) {}

    fn read_snapshot(_: &mut Reader) -> Result<(), String> {
        Ok(())
    }
}

/// The FMU's C functions.
#[allow(unsafe_code)]
pub mod exports {
    helielastic::fmi2_exports!(super::Companions);
}
