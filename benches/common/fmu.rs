//! A minimal FMI 2.0 Co-Simulation master that drives HeliElastic through its exported C
//! functions (called through the rlib, exactly as a C importer would call them), shared by
//! `benches/kernels.rs`, `src/bin/heli-bench.rs` and `tests/alloc.rs` (included with `#[path]`).
//!
//! The logger callback allocates nothing: it counts the messages and, for status ≥ fmi2Error,
//! writes the message to stderr (a failure is a bug of the benchmark set-up anyway).

#![allow(dead_code)]

use helielastic::fmi::types::*;
use helielastic::fmu::exports::*;
use helielastic::vocabulary::variables;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Messages received by the logger, all instances.
pub static LOG_MESSAGES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "C" fn logger_plain(
    _env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    LOG_MESSAGES.fetch_add(1, Ordering::Relaxed);
    if status >= fmi2Error && !message.is_null() {
        // SAFETY: the FMU passes NUL-terminated strings (or a NULL category)
        let cat = if category.is_null() { c"?" } else { unsafe { CStr::from_ptr(category) } };
        eprintln!("[{}] {}", cat.to_string_lossy(), unsafe { CStr::from_ptr(message) }.to_string_lossy());
    }
}

/// The logger as the standard's variadic `fmi2CallbackLogger` (the named arguments of a variadic
/// call are passed as in a plain call on x86-64 System V and AArch64; HeliElastic passes none
/// of the variadic ones).
fn logger() -> fmi2CallbackLogger {
    type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
    type Variadic = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);
    let f: Plain = logger_plain;
    Some(unsafe { std::mem::transmute::<Plain, Variadic>(f) })
}

/// A parameter value to set in initialization mode.
#[derive(Debug, Clone, Copy)]
pub enum Val {
    Real(f64),
    Int(i32),
    Bool(bool),
}

pub fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap_or_else(|| panic!("no FMU variable `{name}`")).vr
}

/// Value references of all outputs, in table order.
pub fn output_vrs() -> Vec<u32> {
    variables::VARIABLES.iter().filter(|v| v.causality == variables::Causality::Output).map(|v| v.vr).collect()
}

/// `file://` URI of the crate's resources directory.
pub fn resources_uri() -> String {
    format!("file://{}/resources", env!("CARGO_MANIFEST_DIR"))
}

/// One FMU instance; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub t: f64,
}

/// The C strings of fmi2Instantiate's arguments, built before the call (so that a caller
/// counting heap allocations can leave them out).
pub struct InstantiateArgs {
    name: CString,
    guid: CString,
    resources: CString,
    callbacks: fmi2CallbackFunctions,
}

impl InstantiateArgs {
    pub fn new(name: &str) -> InstantiateArgs {
        InstantiateArgs {
            name: CString::new(name).unwrap(),
            guid: CString::new(helielastic::fmu::GUID).unwrap(),
            resources: CString::new(resources_uri()).unwrap(),
            callbacks: fmi2CallbackFunctions {
                logger: logger(),
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: std::ptr::null_mut(),
            },
        }
    }
}

impl Fmu {
    /// fmi2Instantiate only.
    pub fn instantiate(a: &InstantiateArgs) -> Fmu {
        let c = unsafe {
            fmi2Instantiate(
                a.name.as_ptr(),
                fmi2CoSimulation,
                a.guid.as_ptr(),
                a.resources.as_ptr(),
                &a.callbacks,
                fmi2False,
                fmi2False,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        Fmu { c, t: 0.0 }
    }

    /// setup (t = 0, default tolerance) → enter → parameters → exit (builds and trims).
    /// `params` holds (value reference, value) pairs.
    pub fn initialize(&mut self, params: &[(u32, Val)]) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
            for &(r, v) in params {
                let st = match v {
                    Val::Real(x) => fmi2SetReal(self.c, &r, 1, &x),
                    Val::Int(i) => fmi2SetInteger(self.c, &r, 1, &i),
                    Val::Bool(b) => {
                        let b = if b { fmi2True } else { fmi2False };
                        fmi2SetBoolean(self.c, &r, 1, &b)
                    }
                };
                assert_eq!(st, fmi2OK, "setting value reference {r}");
            }
            assert_eq!(fmi2ExitInitializationMode(self.c), fmi2OK, "fmi2ExitInitializationMode");
        }
        self.t = 0.0;
    }

    /// Instantiate and initialize with parameters given by name.
    pub fn new(name: &str, params: &[(&str, Val)]) -> Fmu {
        let args = InstantiateArgs::new(name);
        let mut f = Fmu::instantiate(&args);
        let p: Vec<(u32, Val)> = params.iter().map(|(n, v)| (vr(n), *v)).collect();
        f.initialize(&p);
        f
    }

    /// The standard case of the benchmarks: Nr, Nw, elastic blade, integrator.
    pub fn standard(nr: i32, nw: i32, integrator: i32) -> Fmu {
        Fmu::new(
            "bench",
            &[
                ("Nr", Val::Int(nr)),
                ("Nw", Val::Int(nw)),
                ("elastic_blade", Val::Bool(true)),
                ("integrator", Val::Int(integrator)),
            ],
        )
    }

    /// One fmi2DoStep of `h` from the instance's time (asserting fmi2OK).
    #[inline]
    pub fn step(&mut self, h: f64) {
        let st = unsafe { fmi2DoStep(self.c, self.t, h, fmi2True) };
        assert_eq!(st, fmi2OK, "fmi2DoStep at t = {}", self.t);
        self.t += h;
    }

    #[inline]
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) {
        assert_eq!(vrs.len(), out.len());
        let st = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(st, fmi2OK);
    }

    #[inline]
    pub fn set_real(&self, r: u32, x: f64) {
        assert_eq!(unsafe { fmi2SetReal(self.c, &r, 1, &x) }, fmi2OK);
    }

    /// fmi2GetFMUstate → fmi2SerializedFMUstateSize → fmi2FreeFMUstate: the serialized size.
    pub fn serialized_state_size(&self) -> usize {
        unsafe {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(self.c, &mut s), fmi2OK);
            let mut n = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(self.c, s, &mut n), fmi2OK);
            assert_eq!(fmi2FreeFMUstate(self.c, &mut s), fmi2OK);
            n
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}
