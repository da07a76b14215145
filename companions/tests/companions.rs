//! The companion FMUs through their C functions (called through the rlib): WindShear's switch-on
//! and direction (its profile: pytests/test_coupling.py against MIL-F-8785C), RateDamper's signs, the state machine, refusals
//! through the logger, FMU states and their serialization, a wrong GUID.

use heli_companions::exports::*;
use heli_companions::{table, GUIDS, MODEL_DESCRIPTIONS};
use helielastic::fmi::types::*;
use std::ffi::{CStr, CString};
use std::os::raw::c_void;
use std::sync::Mutex;

static LOG: Mutex<Vec<(String, i32, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn record(_: *mut c_void, name: fmi2String, status: fmi2Status, _: fmi2String, msg: fmi2String) {
    let s = |p: fmi2String| CStr::from_ptr(p).to_string_lossy().into_owned();
    LOG.lock().unwrap().push((s(name), status, s(msg)));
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
    LOG.lock().unwrap().iter().filter(|e| e.0 == name).map(|e| e.2.clone()).collect()
}

struct Fmu(fmi2Component);

impl Fmu {
    fn new(name: &'static str, guid: &str) -> Option<Fmu> {
        let (n, g) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        let cb = callbacks();
        let c = unsafe { fmi2Instantiate(n.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), &cb, 0, 0) };
        (!c.is_null()).then_some(Fmu(c))
    }
    fn vr(&self, model: &table::Model, name: &str) -> u32 {
        model.vars.iter().position(|v| v.name == name).unwrap() as u32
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
    for (i, m) in table::MODELS.iter().enumerate() {
        let xml = MODEL_DESCRIPTIONS[i];
        assert!(xml.contains(&format!("guid=\"{}\"", GUIDS[i])));
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", m.id)));
        assert_eq!(xml.matches("<ScalarVariable").count(), m.vars.len());
    }
    assert_ne!(GUIDS[0], GUIDS[1]);
}

/// The profile itself is checked against the MIL-F-8785C examples through the packaged FMU
/// (pytests/test_coupling.py); here: nothing before start_time, W20 at 20 ft (the standard's
/// definition), the wind blowing from `heading` (the air moving towards heading + π), horizontal.
#[test]
fn wind_shear_blows_from_its_heading_after_its_start_time() {
    let m = &table::WIND_SHEAR;
    let f = Fmu::new("shear", GUIDS[0]).expect("instantiate");
    let par = ["W20", "z0", "start_time", "heading"].map(|n| f.vr(m, n));
    let (alt, wind) = (f.vr(m, "altitude"), ["wind_north", "wind_east", "wind_down"].map(|n| f.vr(m, n)));
    let heading = 0.7_f64;
    assert_eq!(f.set(&par, &[2.5, 0.61, 0.5, heading]), fmi2OK);
    f.init();
    assert_eq!(f.set(&[alt], &[600.0]), fmi2OK);
    assert_eq!(f.get(&wind).1, vec![0.0; 3], "zero before start_time");
    let mut t = 0.0;
    for h_alt in [0.3, 0.61, 6.096, 100.0, 600.0, 1600.2] {
        assert_eq!(f.step(t, 0.25), fmi2OK);
        t += 0.25;
        f.set(&[alt], &[h_alt]);
        let w = f.get(&wind).1;
        let speed = w[0].hypot(w[1]);
        assert_eq!(w[2], 0.0, "horizontal");
        if t < 0.5 {
            assert_eq!(speed, 0.0, "zero before start_time (t = {t})");
        } else if h_alt <= 0.61 {
            assert_eq!(speed, 0.0, "no wind at or below the roughness length");
        } else {
            assert!((w[0] / speed + heading.cos()).abs() < 1e-12 && (w[1] / speed + heading.sin()).abs() < 1e-12);
        }
        if h_alt == 6.096 {
            assert!((speed - 2.5).abs() < 1e-12, "W20 is the wind 20 ft above ground");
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
    assert_eq!(f.set(&[vr("k_q")], &[1.0]), fmi2Error);
    assert!(messages("damper").iter().any(|m| m.contains("fixed parameter")));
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
        "not allowed in the state Instantiated",
        "outside",
        "is an output",
        "unknown value reference",
        "`vr` is NULL",
        "not the instance's time",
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
    let k_q = m.vars[f.vr(m, "k_q") as usize].start;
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
    assert!(messages("bad").iter().any(|m| m.contains("is not the GUID")));
    let (n, g) = (CString::new("me").unwrap(), CString::new(GUIDS[0]).unwrap());
    let cb = callbacks();
    let c = unsafe { fmi2Instantiate(n.as_ptr(), fmi2ModelExchange, g.as_ptr(), std::ptr::null(), &cb, 0, 0) };
    assert!(c.is_null());
    let c =
        unsafe { fmi2Instantiate(n.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0) };
    assert!(c.is_null());
}
