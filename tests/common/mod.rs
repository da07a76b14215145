//! Helpers of tests/fmi_abi.rs: an FMU instance driven through the exported C functions (called
//! through the rlib), with a Rust logger callback that records every message of its instance.

#![allow(dead_code)]

use helielastic::fmi::types::*;
use helielastic::fmu::exports::*;
use helielastic::vocabulary::variables;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::sync::Mutex;

/// One recorded logger call.
#[derive(Debug, Clone)]
pub struct Entry {
    pub instance: String,
    pub status: c_int,
    pub category: String,
    pub message: String,
}

/// The messages of one instance (its `componentEnvironment`).
#[derive(Default)]
pub struct Log {
    pub entries: Mutex<Vec<Entry>>,
}

unsafe extern "C" fn record(
    env: *mut c_void,
    name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            String::from("<NULL>")
        } else {
            // SAFETY: the FMU passes NUL-terminated strings
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: `env` is the `Log` of the instance (componentEnvironment), alive while it is
    let log = unsafe { &*(env as *const Log) };
    log.entries.lock().unwrap().push(Entry { instance: s(name), status, category: s(category), message: s(message) });
}

/// The logger as the standard's variadic `fmi2CallbackLogger`. A Rust function cannot be
/// variadic (unstable), so a non-variadic one is used: on the x86-64 System V and AArch64 Linux
/// calling conventions the named arguments of a variadic call are passed exactly as in a normal
/// call, and HeliElastic never passes variadic arguments.
pub fn logger() -> fmi2CallbackLogger {
    type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
    type Variadic = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);
    let f: Plain = record;
    Some(unsafe { std::mem::transmute::<Plain, Variadic>(f) })
}

pub fn guid() -> CString {
    CString::new(helielastic::fmu::GUID).unwrap()
}

/// `file://` URI of the crate's resources directory.
pub fn resources_uri() -> String {
    format!("file://{}/resources", env!("CARGO_MANIFEST_DIR"))
}

pub fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

/// Value references of all outputs, in table order.
pub fn output_vrs() -> Vec<u32> {
    variables::VARIABLES.iter().filter(|v| v.causality == variables::Causality::Output).map(|v| v.vr).collect()
}

/// An instance and its log. Freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
}

// The instance is used by one thread at a time (moved, not shared).
unsafe impl Send for Fmu {}

/// The result of fmi2Instantiate with the given arguments, and the log.
pub fn instantiate_raw(
    name: Option<&str>,
    fmu_type: fmi2Type,
    guid: Option<&str>,
    resources: Option<&str>,
    with_logger: bool,
) -> (fmi2Component, Box<Log>) {
    let log = Box::<Log>::default();
    let callbacks = fmi2CallbackFunctions {
        logger: if with_logger { logger() } else { None },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*log as *const Log as *mut c_void,
    };
    let name = name.map(|s| CString::new(s).unwrap());
    let guid = guid.map(|s| CString::new(s).unwrap());
    let res = resources.map(|s| CString::new(s).unwrap());
    let p = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
    let c = unsafe { fmi2Instantiate(p(&name), fmu_type, p(&guid), p(&res), &callbacks, fmi2False, fmi2False) };
    (c, log)
}

impl Fmu {
    pub fn new(name: &str) -> Fmu {
        Self::with_resources(name, &resources_uri())
    }

    pub fn with_resources(name: &str, uri: &str) -> Fmu {
        let (c, log) = instantiate_raw(Some(name), fmi2CoSimulation, Some(helielastic::fmu::GUID), Some(uri), true);
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", log.entries.lock().unwrap());
        Fmu { c, log }
    }

    pub fn messages(&self) -> Vec<Entry> {
        self.log.entries.lock().unwrap().clone()
    }

    pub fn clear_log(&self) {
        self.log.entries.lock().unwrap().clear();
    }

    /// The text of all messages, one a line.
    pub fn log_text(&self) -> String {
        self.messages().iter().map(|e| format!("[{}] {}\n", e.category, e.message)).collect()
    }

    /// Asserts that the last message logged is exactly `(status, category, text)`: the whole
    /// text, not a part of it.
    #[track_caller]
    pub fn assert_logged(&self, status: c_int, category: &str, text: &str) {
        let m = self.messages();
        let last = m.last().unwrap_or_else(|| panic!("nothing logged, expected `{text}`"));
        assert_eq!(
            (last.status, last.category.as_str(), last.message.as_str()),
            (status, category, text),
            "log:\n{}",
            self.log_text()
        );
    }

    /// As `assert_logged` for a message that ends in a run-dependent number: the text starts
    /// with `prefix` and `rest(what follows)` holds.
    #[track_caller]
    pub fn assert_logged_prefix(&self, status: c_int, category: &str, prefix: &str, rest: impl Fn(&str) -> bool) {
        let m = self.messages();
        let last = m.last().unwrap_or_else(|| panic!("nothing logged, expected `{prefix}...`"));
        assert_eq!((last.status, last.category.as_str()), (status, category), "log:\n{}", self.log_text());
        let tail = last
            .message
            .strip_prefix(prefix)
            .unwrap_or_else(|| panic!("`{}` does not start with `{prefix}`", last.message));
        assert!(rest(tail), "`{}`: `{tail}` is not the expected number", last.message);
    }

    /// As `assert_logged` for a message with several run-dependent numbers (the C-API sequence
    /// and work-budget tests): status and category exact, and the text holds each of `parts`.
    #[track_caller]
    pub fn assert_logged_parts(&self, status: c_int, category: &str, parts: &[&str]) {
        let m = self.messages();
        let last = m.last().unwrap_or_else(|| panic!("nothing logged, expected {parts:?}"));
        assert_eq!((last.status, last.category.as_str()), (status, category), "log:\n{}", self.log_text());
        for part in parts {
            assert!(last.message.contains(part), "`{}` lacks `{part}`", last.message);
        }
    }

    pub fn setup(&self, start: f64) -> fmi2Status {
        unsafe { fmi2SetupExperiment(self.c, fmi2False, 0.0, start, fmi2False, 0.0) }
    }
    pub fn enter(&self) -> fmi2Status {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    /// setup(0) + enter + exit, all OK.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0), fmi2OK, "{}", self.log_text());
        assert_eq!(self.enter(), fmi2OK, "{}", self.log_text());
        assert_eq!(self.exit(), fmi2OK, "{}", self.log_text());
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }
    /// `n` steps of `h` from `t0`, all OK; the outputs after each step.
    pub fn run(&self, t0: f64, h: f64, n: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| {
                let t = t0 + k as f64 * h;
                assert_eq!(self.step(t, h), fmi2OK, "step at {t}: {}", self.log_text());
                self.outputs()
            })
            .collect()
    }
    pub fn set_real(&self, vr: u32, x: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }
    pub fn set_integer(&self, vr: u32, x: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &x) }
    }
    pub fn set_boolean(&self, vr: u32, x: bool) -> fmi2Status {
        let b = if x { fmi2True } else { fmi2False };
        unsafe { fmi2SetBoolean(self.c, &vr, 1, &b) }
    }
    pub fn set_string(&self, vr: u32, s: &str) -> fmi2Status {
        let s = CString::new(s).unwrap();
        let p = s.as_ptr();
        unsafe { fmi2SetString(self.c, &vr, 1, &p) }
    }
    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let st = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (st, v)
    }
    pub fn get_real(&self, name: &str) -> f64 {
        let (st, v) = self.get_reals(&[vr(name)]);
        assert_eq!(st, fmi2OK, "fmi2GetReal({name}): {}", self.log_text());
        v[0]
    }
    pub fn get_integer(&self, name: &str) -> i32 {
        let r = vr(name);
        let mut v = -1;
        assert_eq!(unsafe { fmi2GetInteger(self.c, &r, 1, &mut v) }, fmi2OK, "{}", self.log_text());
        v
    }
    pub fn get_string(&self, name: &str) -> String {
        let r = vr(name);
        let mut p: fmi2String = std::ptr::null();
        assert_eq!(unsafe { fmi2GetString(self.c, &r, 1, &mut p) }, fmi2OK, "{}", self.log_text());
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
    /// All outputs (asserting OK and finite).
    pub fn outputs(&self) -> Vec<f64> {
        let (st, v) = self.get_reals(&output_vrs());
        assert_eq!(st, fmi2OK, "fmi2GetReal(outputs): {}", self.log_text());
        assert!(v.iter().all(|x| x.is_finite()), "non-finite output {v:?}");
        v
    }
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, fmi2OK, "{}", self.log_text());
        assert!(!s.is_null());
        s
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2SetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, fmi2OK);
        assert!(s.is_null());
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut n) }, fmi2OK, "{}", self.log_text());
        let mut buf = vec![0u8; n];
        assert_eq!(
            unsafe { fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr() as *mut fmi2Byte, n) },
            fmi2OK,
            "{}",
            self.log_text()
        );
        buf
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s) };
        (st, s)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// Bitwise equality of two output histories.
pub fn same_bits(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()))
}
