//! The companion FMUs through their C functions (called through the rlib): WindShear against
//! the MIL-F-8785C profile examples of data/reference/ (zero before start_time), RateDamper's
//! signs, the state machine, refusals through the logger (status, category and whole text), FMU
//! states and their serialization, a wrong GUID.

use heli_companions::exports::*;
use heli_companions::{table, GUIDS, MODEL_DESCRIPTIONS};
use helielastic::fmi::types::*;
use std::ffi::{CStr, CString};
use std::os::raw::c_void;
use std::sync::Mutex;

/// Every logged message: (instance, status, category, text).
static LOG: Mutex<Vec<(String, i32, String, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn record(_: *mut c_void, name: fmi2String, status: fmi2Status, cat: fmi2String, msg: fmi2String) {
    // SAFETY: the FMU passes NUL-terminated strings
    let s = |p: fmi2String| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    LOG.lock().unwrap().push((s(name), status, s(cat), s(msg)));
}

/// The recorder as the standard's variadic logger type: a Rust function cannot be variadic
/// (unstable); on x86-64 System V / AArch64 Linux the named arguments of a variadic call are
/// passed as in a plain call, and the FMUs pass no variadic arguments.
fn callbacks() -> fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String);
    let logger = unsafe {
        std::mem::transmute::<
            Plain,
            unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
        >(record)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// The messages logged for instance `name` so far.
fn messages(name: &str) -> Vec<String> {
    LOG.lock().unwrap().iter().filter(|e| e.0 == name).map(|e| e.3.clone()).collect()
}

/// The one message logged for instance `name` by `call`: (status returned and logged, category,
/// text).
fn refusal(name: &str, call: impl FnOnce() -> fmi2Status) -> (fmi2Status, String, String) {
    let before = messages(name).len();
    let status = call();
    let log = LOG.lock().unwrap();
    let new: Vec<_> = log.iter().filter(|e| e.0 == name).skip(before).collect();
    assert_eq!(new.len(), 1, "one message per refused call: {new:?}");
    assert_eq!(new[0].1, status, "the logged status is the returned one");
    (status, new[0].2.clone(), new[0].3.clone())
}

struct Fmu(fmi2Component);

impl Fmu {
    fn new(name: &'static str, guid: &str) -> Option<Fmu> {
        let (n, g) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        let cb = callbacks();
        let c = unsafe { fmi2Instantiate(n.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), &cb, 0, 0) };
        (!c.is_null()).then_some(Fmu(c))
    }
    fn vr(&self, model: &table::Companion, name: &str) -> u32 {
        model.variables.iter().find(|v| v.name == name).unwrap().vr
    }
    fn set(&self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        unsafe { fmi2SetReal(self.0, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    fn get(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        (unsafe { fmi2GetReal(self.0, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, out)
    }
    fn init(&self) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.0, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.0), fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(self.0), fmi2OK);
        }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.0, t, h, 1) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.0) }
    }
}

#[test]
fn descriptions_carry_their_guids() {
    for (i, m) in table::COMPANIONS.iter().enumerate() {
        let xml = MODEL_DESCRIPTIONS[i];
        assert!(xml.contains(&format!("guid=\"{}\"", GUIDS[i])));
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", m.id)));
        assert_eq!(xml.matches("<ScalarVariable").count(), m.variables.len());
    }
    assert_ne!(GUIDS[0], GUIDS[1]);
}

/// The MIL-F-8785C examples of data/reference/mil_f_8785c_wind_shear_examples.csv: (height m,
/// u_w/W20 for z0 = 0.15 ft, for z0 = 2 ft), each ratio as printed, with its number of decimals.
fn mil_f_8785c_examples() -> Vec<(f64, [(f64, usize); 2])> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/reference/mil_f_8785c_wind_shear_examples.csv");
    let text = std::fs::read_to_string(path).expect("reading the MIL-F-8785C examples");
    let ratio = |s: &str| (s.parse::<f64>().unwrap(), s.split_once('.').map_or(0, |(_, d)| d.len()));
    text.lines()
        .skip(2) // the source line and the header
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[0].parse().unwrap(), [ratio(c[2]), ratio(c[3])])
        })
        .collect()
}

#[test]
fn wind_shear_follows_the_mil_f_8785c_examples() {
    let m = &table::WIND_SHEAR;
    const FT: f64 = 0.3048;
    let examples = mil_f_8785c_examples();
    assert_eq!(examples.len(), 10);
    let heading = 0.7_f64;
    for (k, z0_ft) in [0.15, 2.0].into_iter().enumerate() {
        let f = Fmu::new("shear", GUIDS[0]).expect("instantiate");
        let par = ["W20", "z0", "start_time", "heading"].map(|n| f.vr(m, n));
        let (alt, wind) = (f.vr(m, "altitude"), ["wind_north", "wind_east", "wind_down"].map(|n| f.vr(m, n)));
        let w20 = 2.5;
        assert_eq!(f.set(&par, &[w20, z0_ft * FT, 0.5, heading]), fmi2OK);
        f.init();
        assert_eq!(f.set(&[alt], &[600.0]), fmi2OK);
        assert_eq!(f.get(&wind).1, vec![0.0; 3], "zero before start_time");
        assert_eq!(f.step(0.0, 0.25), fmi2OK);
        assert_eq!(f.get(&wind).1, vec![0.0; 3], "zero before start_time, t = 0.25");
        assert_eq!(f.step(0.25, 0.25), fmi2OK);
        for (h, ratios) in &examples {
            assert_eq!(f.set(&[alt], &[*h]), fmi2OK);
            let (st, w) = f.get(&wind);
            assert_eq!(st, fmi2OK);
            // the wind blows from `heading` (towards heading + 180 degrees), horizontally
            let speed = w[0].hypot(w[1]);
            assert!((w[0] + heading.cos() * speed).abs() < 1e-12 && (w[1] + heading.sin() * speed).abs() < 1e-12);
            assert_eq!(w[2], 0.0);
            // the table prints each ratio rounded to its last decimal: half a unit of it
            let (want, decimals) = ratios[k];
            let tol = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-12;
            assert!(
                (speed / w20 - want).abs() <= tol,
                "z0 = {z0_ft} ft, h = {h} m: u_w/W20 = {} against {want} (within {tol})",
                speed / w20
            );
        }
    }
}

#[test]
fn rate_damper_opposes_the_rates() {
    let m = &table::RATE_DAMPER;
    let f = Fmu::new("damper", GUIDS[1]).expect("instantiate");
    let vr = |n| f.vr(m, n);
    assert_eq!(f.set(&[vr("k_p"), vr("k_q"), vr("k_r")], &[10.0, 20.0, 30.0]), fmi2OK);
    f.init();
    assert_eq!(f.set(&[vr("p"), vr("q"), vr("r")], &[0.1, 0.2, 0.3]), fmi2OK);
    let (st, y) = f.get(&[vr("lateral_delta"), vr("longitudinal_delta"), vr("pedal_delta")]);
    assert_eq!(st, fmi2OK);
    // p > 0 (right roll) -> left stick; q > 0 (nose up) -> forward stick; r > 0 (nose right) -> left pedal
    assert_eq!(y, vec![-1.0, 4.0, -9.0]);
    // a fixed parameter cannot change after initialization
    assert_eq!(
        refusal("damper", || f.set(&[vr("k_q")], &[1.0])),
        (
            fmi2Error,
            "logStatusError".to_string(),
            "fmi2SetReal: `k_q` is a fixed parameter; it can only be set before fmi2ExitInitializationMode \
             (FMI 2.0 section 2.2.7)"
                .to_string()
        )
    );
}

#[test]
fn state_machine_and_refusals() {
    let m = &table::WIND_SHEAR;
    let f = Fmu::new("sm", GUIDS[0]).unwrap();
    let alt = f.vr(m, "altitude");
    assert_eq!(f.get(&[alt]).0, fmi2Error, "no fmi2GetReal in the instantiated state");
    assert_eq!(f.step(0.0, 0.01), fmi2Error, "no step before initialization");
    unsafe { assert_eq!(fmi2ExitInitializationMode(f.0), fmi2Error) };
    assert_eq!(f.set(&[f.vr(m, "z0")], &[0.0]), fmi2Error, "z0 below its minimum");
    assert_eq!(f.set(&[alt], &[f64::NAN]), fmi2Error);
    assert_eq!(f.set(&[f.vr(m, "wind_north")], &[1.0]), fmi2Error, "outputs cannot be set");
    f.init();
    assert_eq!(f.get(&[99]).0, fmi2Error, "unknown value reference");
    unsafe {
        assert_eq!(fmi2GetReal(f.0, std::ptr::null(), 1, [0.0].as_mut_ptr()), fmi2Error, "NULL vr");
        assert_eq!(fmi2SetInteger(f.0, std::ptr::null(), 0, std::ptr::null()), fmi2OK, "nothing to set");
        assert_eq!(fmi2SetInteger(f.0, [0].as_ptr(), 1, [1].as_ptr()), fmi2Error);
        assert_eq!(fmi2CancelStep(f.0), fmi2Error);
        assert_eq!(
            fmi2GetDirectionalDerivative(
                f.0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            fmi2Error
        );
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.01, 1), fmi2Error, "NULL component");
    }
    assert_eq!(f.step(0.5, 0.01), fmi2Error, "wrong communication point");
    assert_eq!(f.step(0.0, -0.01), fmi2Error, "negative step");
    assert_eq!(f.step(0.0, 0.01), fmi2OK);
    let mut t_last = 0.0;
    unsafe {
        assert_eq!(fmi2GetRealStatus(f.0, fmi2LastSuccessfulTime, &mut t_last), fmi2OK);
        assert_eq!(fmi2Terminate(f.0), fmi2OK);
        assert_eq!(fmi2Terminate(f.0), fmi2Error);
        assert_eq!(fmi2Reset(f.0), fmi2OK);
    }
    assert_eq!(t_last, 0.01);
    f.init();
    let log = messages("sm");
    for what in [
        "fmi2GetReal: not allowed in the state `instantiated`",
        "fmi2SetReal: parameter `z0` = 0 is out of range: allowed [0.001, 5]",
        "fmi2SetReal: variable `altitude` = NaN is not a finite number",
        "fmi2SetReal: `wind_north` is an output",
        "fmi2GetReal: unknown value reference 99",
        "fmi2GetReal: the argument `vr` is NULL",
        "fmi2DoStep: currentCommunicationPoint = 0.5 is not the time of the FMU, 0",
    ] {
        assert!(log.iter().any(|m| m.contains(what)), "no message with {what:?} in {log:?}");
    }
}

#[test]
fn fmu_states_and_serialization() {
    let m = &table::RATE_DAMPER;
    let f = Fmu::new("st", GUIDS[1]).unwrap();
    let (q, lon) = (f.vr(m, "q"), f.vr(m, "longitudinal_delta"));
    f.init();
    f.set(&[q], &[0.5]);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(f.0, &mut s), fmi2OK) };
    let mut size = 0usize;
    unsafe { assert_eq!(fmi2SerializedFMUstateSize(f.0, s, &mut size), fmi2OK) };
    let mut bytes = vec![0 as fmi2Byte; size];
    unsafe { assert_eq!(fmi2SerializeFMUstate(f.0, s, bytes.as_mut_ptr(), size), fmi2OK) };
    assert_eq!(f.step(0.0, 0.01), fmi2OK);
    f.set(&[q], &[-1.0]);
    // a second instance restores the serialized state: same time, same values
    let g = Fmu::new("st2", GUIDS[1]).unwrap();
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    unsafe {
        assert_eq!(fmi2DeSerializeFMUstate(g.0, bytes.as_ptr(), size, &mut s2), fmi2OK);
        assert_eq!(fmi2SetFMUstate(g.0, s2), fmi2OK);
    }
    let k_q = m.variables[f.vr(m, "k_q") as usize].start.real();
    assert_eq!(g.get(&[q, lon]).1, vec![0.5, 0.5 * k_q]);
    assert_eq!(g.step(0.0, 0.01), fmi2OK, "restored at t = 0 in step complete");
    unsafe {
        assert_eq!(fmi2SetFMUstate(f.0, s), fmi2OK);
        assert_eq!(f.get(&[q]).1, vec![0.5]);
        // a WindShear instance refuses a RateDamper state
        let w = Fmu::new("st3", GUIDS[0]).unwrap();
        assert_eq!(fmi2DeSerializeFMUstate(w.0, bytes.as_ptr(), size, &mut std::ptr::null_mut()), fmi2Error);
        assert_eq!(fmi2FreeFMUstate(f.0, &mut s), fmi2OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(g.0, &mut s2), fmi2OK);
    }
}

#[test]
fn instantiate_refuses_a_wrong_guid_and_model_exchange() {
    assert!(Fmu::new("bad", "{00000000-0000-0000-0000-000000000000}").is_none());
    let text = messages("bad").pop().unwrap();
    assert_eq!(
        text,
        format!(
            "fmi2Instantiate: fmuGUID `{{00000000-0000-0000-0000-000000000000}}` is not the GUID of WindShear, \
             `{}`, or of RateDamper, `{}` (modelDescription.xml and binary differ)",
            GUIDS[0], GUIDS[1]
        )
    );
    let (n, g) = (CString::new("me").unwrap(), CString::new(GUIDS[0]).unwrap());
    let cb = callbacks();
    let c = unsafe { fmi2Instantiate(n.as_ptr(), fmi2ModelExchange, g.as_ptr(), std::ptr::null(), &cb, 0, 0) };
    assert!(c.is_null());
    let c =
        unsafe { fmi2Instantiate(n.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0) };
    assert!(c.is_null());
}

#[test]
fn refusals_log_status_category_and_the_whole_text() {
    let m = &table::RATE_DAMPER;
    let f = Fmu::new("whole", GUIDS[1]).unwrap();
    let error = |text: &str| (fmi2Error, "logStatusError".to_string(), text.to_string());
    assert_eq!(
        refusal("whole", || f.step(0.0, 0.01)),
        error("fmi2DoStep: not allowed in the state `instantiated` (allowed in: step complete; FMI 2.0 section 4.2.4)")
    );
    assert_eq!(
        refusal("whole", || f.set(&[f.vr(m, "k_p")], &[-1.0])),
        error("fmi2SetReal: parameter `k_p` = -1 is out of range: allowed [0, 1000]")
    );
    assert_eq!(
        refusal("whole", || unsafe { fmi2SetBoolean(f.0, [3].as_ptr(), 1, [1].as_ptr()) }),
        error("fmi2SetBoolean: value reference 3 is `p`, a Real variable, not Boolean")
    );
    f.init();
    assert_eq!(refusal("whole", || f.get(&[9]).0), error("fmi2GetReal: unknown value reference 9"));
    // a refused batch changes nothing
    let (p, q) = (f.vr(m, "p"), f.vr(m, "q"));
    assert_eq!(refusal("whole", || f.set(&[p, q], &[1.0, f64::INFINITY])).0, fmi2Error);
    assert_eq!(f.get(&[p, q]).1, vec![0.0, 0.0]);
}
