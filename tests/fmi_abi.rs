//! Drives HeliElastic's FMI 2.0 C ABI directly (the exported `extern "C"` functions, called
//! through the rlib) with a Rust logger that records the messages: the state machine,
//! instantiation failures, resource URIs, bad values, parameter ranges, the panic hook, FMU
//! states and their serialization, fmi2Reset, and several instances in one process and threads.
//! Simulated times are short (0.1-0.3 s); run with `cargo test --release` if the trim is slow.

mod common;

use common::*;
use helielastic::fmi::types::*;
use helielastic::fmi::TEST_PANIC_VR;
use helielastic::fmu::exports::*;
use helielastic::fmu::{model_description_xml, GUID};

const H: f64 = 0.01;

// ------------------------------------------------------------------ instantiation

#[test]
fn instantiate_refuses_bad_arguments() {
    let res = resources_uri();
    // each refusal: exactly one message, fmi2Error in `logStatusError`, the whole text (the
    // function name once, the argument and the rule), sent to the logger under the given name
    let refused = |name: Option<&str>, kind, guid: Option<&str>, text: &str| {
        let (c, log) = instantiate_raw(name, kind, guid, Some(&res), true);
        assert!(c.is_null(), "{text}");
        let e = log.entries.lock().unwrap().clone();
        assert_eq!(e.len(), 1, "{e:?}");
        let want = (name.unwrap_or("HeliElastic"), fmi2Error, "logStatusError", text);
        assert_eq!((e[0].instance.as_str(), e[0].status, e[0].category.as_str(), e[0].message.as_str()), want);
    };
    let zero = "{00000000-0000-0000-0000-000000000000}";
    refused(
        Some("a"),
        fmi2CoSimulation,
        Some(zero),
        &format!(
            "fmi2Instantiate: fmuGUID `{zero}` is not the GUID of HeliElastic, `{GUID}` (modelDescription.xml and binary differ)"
        ),
    );
    refused(
        Some("a"),
        fmi2ModelExchange,
        Some(GUID),
        "fmi2Instantiate: fmuType = 0 is not supported: HeliElastic is a Co-Simulation FMU only (fmi2CoSimulation = 1)",
    );
    refused(Some("  "), fmi2CoSimulation, Some(GUID), "fmi2Instantiate: instanceName is blank");
    refused(None, fmi2CoSimulation, Some(GUID), "fmi2Instantiate: instanceName is NULL");
    refused(Some("a"), fmi2CoSimulation, None, "fmi2Instantiate: fmuGUID is NULL");
    // no logger
    let (c, _) = instantiate_raw(Some("a"), fmi2CoSimulation, Some(GUID), Some(&res), false);
    assert!(c.is_null());
    // NULL callback functions
    let name = std::ffi::CString::new("a").unwrap();
    let g = guid();
    let c = unsafe {
        fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0)
    };
    assert!(c.is_null());
    // and a good one, with the instance name passed to the logger
    let f = Fmu::new("good");
    assert_eq!(f.setup(0.0), fmi2OK);
    unsafe { fmi2FreeInstance(std::ptr::null_mut()) }; // NULL is ignored
}

#[test]
fn version_and_platform() {
    let s = |p: *const std::os::raw::c_char| unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap().to_owned();
    assert_eq!(s(fmi2GetVersion()), "2.0");
    assert_eq!(s(fmi2GetTypesPlatform()), "default");
    let xml = model_description_xml();
    assert!(xml.contains(&format!("guid=\"{GUID}\"")));
    assert!(xml.contains("modelIdentifier=\"HeliElastic\""));
}

// ------------------------------------------------------------------ state machine

#[test]
fn state_machine_refuses_wrong_order() {
    let f = Fmu::new("sm");
    let y = vr("u");
    // instantiated: no step, no exit, no terminate, no get
    assert_eq!(f.step(0.0, H), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2DoStep: not allowed in the state `instantiated` (allowed in: step complete; FMI 2.0 section 4.2.4)",
    );
    assert_eq!(f.exit(), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2ExitInitializationMode: not allowed in the state `instantiated` (allowed in: initialization mode; FMI 2.0 section 4.2.4)");
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2Error);
    assert_eq!(f.get_reals(&[y]).0, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2GetReal: not allowed in the state `instantiated` (allowed in: initialization mode, step complete, step failed, terminated, error; FMI 2.0 section 4.2.4)");
    // initialization mode: no setup, no second enter, no step
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.setup(0.0), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2SetupExperiment: not allowed in the state `initialization mode` (allowed in: instantiated; FMI 2.0 section 4.2.4)");
    assert_eq!(f.enter(), fmi2Error);
    assert_eq!(f.step(0.0, H), fmi2Error);
    // a provisional model answers outputs in initialization mode
    let u0 = f.get_real("u");
    assert!(u0 > 40.0, "trimmed forward speed {u0}");
    assert_eq!(f.exit(), fmi2OK, "{}", f.log_text());
    assert_eq!(f.get_real("u").to_bits(), u0.to_bits());
    // step mode
    assert_eq!(f.enter(), fmi2Error);
    assert_eq!(f.step(0.5, H), fmi2Error); // wrong communication point
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2DoStep: currentCommunicationPoint = 0.5 is not the time of the FMU, 0",
    );
    assert_eq!(f.step(0.0, 0.0), fmi2Error);
    assert_eq!(f.step(0.0, f64::NAN), fmi2Error);
    assert_eq!(f.step(0.0, H), fmi2OK);
    assert_eq!(f.step(H + 1e-12, H), fmi2OK); // within 1e-9·max(1,|t|)
    let mut t = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) }, fmi2OK);
    assert!((t - 2.0 * H).abs() < 1e-9, "{t}");
    let mut b = 7;
    assert_eq!(unsafe { fmi2GetBooleanStatus(f.c, fmi2Terminated, &mut b) }, fmi2OK);
    assert_eq!(b, fmi2False);
    let mut st = 0;
    assert_eq!(unsafe { fmi2GetStatus(f.c, fmi2DoStepStatus, &mut st) }, fmi2Error);
    assert_eq!(unsafe { fmi2CancelStep(f.c) }, fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2CancelStep: not supported (canRunAsynchronuously=\"false\": there is no step in progress to cancel)",
    );
    // unsupported functions
    let mut d = 0.0;
    let (k, u) = (vr("collective_delta"), vr("u"));
    let dv = 1.0;
    assert_eq!(unsafe { fmi2GetDirectionalDerivative(f.c, &u, 1, &k, 1, &dv, &mut d) }, fmi2Error);
    let order = 1;
    assert_eq!(unsafe { fmi2SetRealInputDerivatives(f.c, &k, 1, &order, &dv) }, fmi2Error);
    assert_eq!(unsafe { fmi2GetRealOutputDerivatives(f.c, &u, 1, &order, &mut d) }, fmi2Error);
    // terminated: outputs readable, no step
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2OK);
    assert_eq!(f.step(2.0 * H, H), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2DoStep: not allowed in the state `terminated` (allowed in: step complete; FMI 2.0 section 4.2.4)",
    );
    assert!(f.get_real("u").is_finite());
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.step(0.0, H), fmi2Error);
    // the logger's message is a printf format: '%' is escaped (this logger records the format)
    f.clear_log();
    assert_eq!(f.set_string(vr("aircraft_file"), "no%such.json"), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", &format!("fmi2ExitInitializationMode: aircraft_file `no%%such.json`: {}/resources/no%%such.json: No such file or directory (os error 2)", env!("CARGO_MANIFEST_DIR")));
    assert!(f.messages().iter().all(|e| !e.message.replace("%%", "").contains('%')), "{}", f.log_text());
}

#[test]
fn stop_time_is_enforced() {
    let f = Fmu::new("stop");
    assert_eq!(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2True, 0.02) }, fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK, "{}", f.log_text());
    assert_eq!(f.step(0.0, 0.02), fmi2OK, "{}", f.log_text());
    assert_eq!(f.step(0.02, 0.01), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2DoStep: the step to 0.03 goes beyond the stopTime 0.02 set by fmi2SetupExperiment",
    );
}

#[test]
fn null_pointers_are_refused() {
    let f = Fmu::new("null");
    f.init();
    let x = 0.0;
    let r = vr("u");
    assert_eq!(unsafe { fmi2GetReal(f.c, std::ptr::null(), 1, &mut 0.0) }, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2GetReal: the argument `vr` is NULL");
    assert_eq!(unsafe { fmi2GetReal(f.c, &r, 1, std::ptr::null_mut()) }, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2GetReal: the argument `value` is NULL");
    assert_eq!(unsafe { fmi2SetReal(f.c, std::ptr::null(), 1, &x) }, fmi2Error);
    assert_eq!(unsafe { fmi2GetReal(f.c, std::ptr::null(), 0, std::ptr::null_mut()) }, fmi2OK);
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, std::ptr::null_mut()) }, fmi2Error);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, std::ptr::null_mut()) }, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2SetFMUstate: the argument `FMUstate` is NULL");
    let p: fmi2String = std::ptr::null();
    let s = vr("aircraft_file");
    assert_eq!(unsafe { fmi2SetString(f.c, &s, 1, &p) }, fmi2Error);
    // NULL component: refused, no crash
    assert_eq!(unsafe { fmi2DoStep(std::ptr::null_mut(), 0.0, H, 0) }, fmi2Error);
    assert_eq!(unsafe { fmi2GetReal(std::ptr::null_mut(), &r, 1, &mut 0.0) }, fmi2Error);
    assert_eq!(unsafe { fmi2Reset(std::ptr::null_mut()) }, fmi2Error);
    // unknown value reference and wrong type
    assert_eq!(f.get_reals(&[9999]).0, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2GetReal: unknown value reference 9999");
    assert_eq!(f.get_reals(&[vr("Nr")]).0, fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2GetReal: value reference 3 is `Nr`, an Integer variable, not Real",
    );
    // the hidden test variable does not exist without HELIELASTIC_TEST_PANIC=1
    if std::env::var("HELIELASTIC_TEST_PANIC").is_err() {
        assert_eq!(f.set_integer(TEST_PANIC_VR, 1), fmi2Error);
    }
}

// ------------------------------------------------------------------ logging

#[test]
fn debug_logging_filters_categories() {
    let f = Fmu::new("log");
    // off by default (loggingOn = false): no logAll / logEvents, errors always
    assert_eq!(f.setup(0.0), fmi2OK);
    assert!(f.messages().is_empty(), "{}", f.log_text());
    assert_eq!(f.exit(), fmi2Error);
    assert_eq!(f.messages().len(), 1);
    let cat = std::ffi::CString::new("logEvents").unwrap();
    let cats = [cat.as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, cats.as_ptr()) }, fmi2OK);
    f.clear_log();
    assert_eq!(f.enter(), fmi2OK);
    let m = f.messages();
    assert!(m.iter().all(|e| e.category == "logEvents") && !m.is_empty(), "{}", f.log_text());
    assert!(m.iter().all(|e| e.instance == "log"));
    // all on
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 0, std::ptr::null()) }, fmi2OK);
    f.clear_log();
    let _ = f.get_reals(&[vr("mass")]);
    f.assert_logged(fmi2OK, "logAll", "fmi2GetReal");
    // unknown category
    let bad = std::ffi::CString::new("logNope").unwrap();
    let cats = [bad.as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, cats.as_ptr()) }, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2SetDebugLogging: unknown log category `logNope`; the categories are logEvents, logStatusWarning, logStatusDiscard, logStatusError, logStatusFatal, logAll");
    // all off: only errors
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2False, 0, std::ptr::null()) }, fmi2OK);
    f.clear_log();
    let _ = f.get_reals(&[vr("mass")]);
    assert!(f.messages().is_empty());
}

// ------------------------------------------------------------------ resources

fn init_untrimmed(f: &Fmu) -> fmi2Status {
    assert_eq!(f.set_boolean(vr("trim_on_init"), false), fmi2OK);
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    f.exit()
}

#[test]
fn resource_uri_forms() {
    let dir = format!("{}/resources", env!("CARGO_MANIFEST_DIR"));
    // a directory with a space, for the percent-encoding
    let spaced = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("res dir");
    std::fs::create_dir_all(&spaced).unwrap();
    std::fs::copy(format!("{dir}/uh60a.json"), spaced.join("uh60a.json")).unwrap();
    let spaced_uri = format!("file://{}", spaced.display().to_string().replace(' ', "%20"));
    for uri in [
        format!("file://{dir}"),
        format!("file:{dir}"),
        format!("file://localhost{dir}"),
        format!("file://{dir}/"),
        spaced_uri,
    ] {
        let f = Fmu::with_resources("uri", &uri);
        assert_eq!(init_untrimmed(&f), fmi2OK, "{uri}: {}", f.log_text());
    }
    // a URI that names no local directory: the relative aircraft file cannot be found
    let f = Fmu::with_resources("uri", "http://example.com/resources");
    assert_eq!(init_untrimmed(&f), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2ExitInitializationMode: aircraft_file `uh60a.json` is a relative path but the resources directory is unknown: fmuResourceLocation `http://example.com/resources` is not a file: URI");
    // ... but an absolute aircraft_file is used as is
    let f = Fmu::with_resources("uri", "http://example.com/resources");
    assert_eq!(f.set_string(vr("aircraft_file"), &format!("{dir}/uh60a.json")), fmi2OK);
    assert_eq!(init_untrimmed(&f), fmi2OK, "{}", f.log_text());
    // a missing file is named
    let f = Fmu::new("uri");
    assert_eq!(f.set_string(vr("aircraft_file"), "nope.json"), fmi2OK);
    assert_eq!(init_untrimmed(&f), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", &format!("fmi2ExitInitializationMode: aircraft_file `nope.json`: {}/resources/nope.json: No such file or directory (os error 2)", env!("CARGO_MANIFEST_DIR")));
}

#[test]
fn strings_get_and_set() {
    let f = Fmu::new("str");
    assert_eq!(f.set_string(vr("aircraft_file"), "other.json"), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.get_string("aircraft_file"), "other.json");
    // two strings at once stay valid together until the next call
    let r = [vr("aircraft_file"), vr("aircraft_file")];
    let mut p: [fmi2String; 2] = [std::ptr::null(); 2];
    assert_eq!(unsafe { fmi2GetString(f.c, r.as_ptr(), 2, p.as_mut_ptr()) }, fmi2OK);
    let _ = f.get_real("mass");
    for q in p {
        assert_eq!(unsafe { std::ffi::CStr::from_ptr(q) }.to_str().unwrap(), "other.json");
    }
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.get_string("aircraft_file"), "uh60a.json");
}

// ------------------------------------------------------------------ bad values

#[test]
fn non_finite_values_are_refused_naming_the_variable() {
    // a parameter is checked once, with the others, when the simulation is built
    let f = Fmu::new("nan");
    assert_eq!(f.set_real(vr("mass"), f64::INFINITY), fmi2OK);
    assert_eq!(f.get_integer_after_enter("Nr"), 10);
    assert_eq!(f.exit(), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2ExitInitializationMode: variable `mass` = inf is not a finite number",
    );
    // still in initialization mode: fix it and go on
    assert_eq!(f.set_real(vr("mass"), 7000.0), fmi2OK);
    f.init_from_enter();
    assert_eq!(f.set_real(vr("collective_delta"), f64::NAN), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2SetReal: variable `collective_delta` = NaN is not a finite number",
    );
    assert_eq!(f.get_real("collective_delta"), 0.0);
    // a refused batch changes nothing
    let vrs = [vr("lateral_delta"), vr("wind_north")];
    let xs = [1.0, f64::NEG_INFINITY];
    assert_eq!(unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, xs.as_ptr()) }, fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2SetReal: variable `wind_north` = -inf is not a finite number");
    assert_eq!(f.get_real("lateral_delta"), 0.0);
    // fixed parameters cannot be set after initialization, outputs never
    assert_eq!(f.set_real(vr("mass"), 8000.0), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2SetReal: `mass` is a fixed parameter; it can only be set before fmi2ExitInitializationMode (FMI 2.0 section 2.2.7)");
    assert_eq!(f.set_integer(vr("Nr"), 12), fmi2Error);
    assert_eq!(f.set_real(vr("u"), 1.0), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", "fmi2SetReal: `u` is an output and cannot be set");
    // the instance is still usable
    assert_eq!(f.set_real(vr("collective_delta"), 1.0), fmi2OK);
    f.run(0.0, H, 3);
}

impl Fmu {
    fn get_integer_after_enter(&self, name: &str) -> i32 {
        assert_eq!(self.setup(0.0), fmi2OK);
        assert_eq!(self.enter(), fmi2OK);
        self.get_integer(name)
    }
    fn init_from_enter(&self) {
        assert_eq!(self.exit(), fmi2OK, "{}", self.log_text());
    }
}

#[test]
fn out_of_range_parameters_are_refused_at_exit_initialization_mode() {
    for (name, value, range) in [("Nr", 0, "[2, 200]"), ("Nw", 3, "[4, 720]")] {
        let f = Fmu::new("range");
        assert_eq!(f.set_integer(vr(name), value), fmi2OK);
        assert_eq!(f.setup(0.0), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.exit(), fmi2Error, "{name}");
        f.assert_logged(
            fmi2Error,
            "logStatusError",
            &format!("fmi2ExitInitializationMode: parameter `{name}` = {value} is out of range: allowed {range}"),
        );
        // still in initialization mode: fix it and go on
        assert_eq!(f.set_integer(vr(name), 1.max(value + 1).min(10)), fmi2OK);
    }
    let f = Fmu::new("range");
    assert_eq!(f.set_real(vr("mass"), 500.0), fmi2OK);
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2ExitInitializationMode: parameter `mass` = 500 is out of range: allowed [4000, 10000]",
    );
    // an output request in initialization mode reports the same error
    assert_eq!(f.get_reals(&[vr("u")]).0, fmi2Error);
    // `integrator` must name a scheme: refused when set, the start value kept
    let f = Fmu::new("range");
    assert_eq!(f.set_integer(vr("integrator"), 3), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2SetInteger: parameter `integrator` = 3 is out of range: allowed [0, 2]",
    );
    assert_eq!(f.get_integer_after_enter("integrator"), 0);
}

// ------------------------------------------------------------------ whole messages

/// The one message a refused call logged: (status, category, text).
fn refusal(f: &Fmu, call: impl FnOnce(&Fmu) -> fmi2Status) -> (fmi2Status, String, String) {
    f.clear_log();
    let status = call(f);
    let m = f.messages();
    assert_eq!(m.len(), 1, "one message per refused call: {}", f.log_text());
    assert_eq!(m[0].instance, "whole");
    assert_eq!(m[0].status, status, "the logged status is the returned one");
    (m[0].status, m[0].category.clone(), m[0].message.clone())
}

#[test]
fn refusals_log_status_category_and_the_whole_text_with_the_function_name_once() {
    let f = Fmu::new("whole");
    let error = |text: &str| (fmi2Error, "logStatusError".to_string(), text.to_string());
    assert_eq!(
        refusal(&f, |f| f.step(0.0, H)),
        error("fmi2DoStep: not allowed in the state `instantiated` (allowed in: step complete; FMI 2.0 section 4.2.4)")
    );
    assert_eq!(refusal(&f, |f| f.set_real(9999, 1.0)), error("fmi2SetReal: unknown value reference 9999"));
    assert_eq!(
        refusal(&f, |f| f.set_real(vr("Nr"), 1.0)),
        error("fmi2SetReal: value reference 3 is `Nr`, an Integer variable, not Real")
    );
    assert_eq!(
        refusal(&f, |f| f.set_integer(vr("integrator"), 3)),
        error("fmi2SetInteger: parameter `integrator` = 3 is out of range: allowed [0, 2]")
    );
    assert_eq!(f.set_integer(vr("Nr"), 0), fmi2OK);
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(
        refusal(&f, |f| f.exit()),
        error("fmi2ExitInitializationMode: parameter `Nr` = 0 is out of range: allowed [2, 200]")
    );
    assert_eq!(f.set_integer(vr("Nr"), 10), fmi2OK);
    assert_eq!(f.exit(), fmi2OK, "{}", f.log_text());
    assert_eq!(
        refusal(&f, |f| f.set_real(vr("mass"), 7000.0)),
        error(
            "fmi2SetReal: `mass` is a fixed parameter; it can only be set before fmi2ExitInitializationMode \
             (FMI 2.0 section 2.2.7)"
        )
    );
    assert_eq!(
        refusal(&f, |f| f.set_real(vr("collective_delta"), f64::NAN)),
        error("fmi2SetReal: variable `collective_delta` = NaN is not a finite number")
    );
    assert_eq!(
        refusal(&f, |f| unsafe { fmi2GetReal(f.c, std::ptr::null(), 1, &mut 0.0) }),
        error("fmi2GetReal: the argument `vr` is NULL")
    );
    assert_eq!(
        refusal(&f, |f| f.set_real(vr("wind_down"), 1e12)),
        error("fmi2SetReal: input `wind_down` = 1000000000000 is out of range: allowed [-50, 50]")
    );
    // a step the FMU does not do: fmi2Discard under logStatusDiscard
    let (status, category, text) = refusal(&f, |f| f.step(0.0, 1e6));
    assert_eq!((status, category.as_str()), (fmi2Discard, "logStatusDiscard"));
    assert!(
        text.starts_with("fmi2DoStep: the step from t = 0 to 1000000 needs at least 10000000 internal steps"),
        "{text}"
    );
}

// ------------------------------------------------------------------ panic injection

/// The child half of [`panic_in_do_step_is_caught`]: only does something in the child process
/// started with HELIELASTIC_TEST_PANIC=1.
#[test]
fn panic_injection_child() {
    if std::env::var("HELIELASTIC_TEST_PANIC").as_deref() != Ok("1") {
        return;
    }
    let f = Fmu::new("panic");
    f.init();
    f.run(0.0, H, 2);
    let state = f.get_state();
    let before = f.outputs();
    assert_eq!(f.set_integer(TEST_PANIC_VR, 1), fmi2OK, "{}", f.log_text());
    assert_eq!(f.step(2.0 * H, H), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", &format!("fmi2DoStep: internal error (panic: test panic injected through value reference {TEST_PANIC_VR:#x} (HELIELASTIC_TEST_PANIC=1)); the instance is now in the error state: call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance"));
    // error state: no step, outputs still readable, SetFMUstate recovers
    assert_eq!(f.step(2.0 * H, H), fmi2Error);
    assert_eq!(f.set_state(state), fmi2OK, "{}", f.log_text());
    assert!(same_bits(&[f.outputs()], &[before]));
    f.run(2.0 * H, H, 1);
    // a panic inside fmi2SetInteger, recovered by fmi2Reset
    assert_eq!(f.set_integer(TEST_PANIC_VR, 2), fmi2Error);
    f.assert_logged(fmi2Error, "logStatusError", &format!("fmi2SetInteger: internal error (panic: test panic injected through value reference {TEST_PANIC_VR:#x}); the instance is now in the error state: call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance"));
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    f.init();
    f.run(0.0, H, 1);
    f.free_state(state);
    println!("PANIC-CHILD-OK");
}

#[test]
fn panic_in_do_step_is_caught() {
    // In a child process (the env var is read at fmi2Instantiate; setting it in this
    // multi-threaded test process would race with the other tests).
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "panic_injection_child", "--nocapture", "--test-threads=1"])
        .env("HELIELASTIC_TEST_PANIC", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "child failed ({:?}):\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains("PANIC-CHILD-OK"), "child did not run the test:\n{stdout}\n{stderr}");
}

// ------------------------------------------------------------------ FMU states

#[test]
fn get_set_state_round_trip_is_bit_exact() {
    let f = Fmu::new("state");
    f.init();
    assert_eq!(f.set_real(vr("collective_delta"), 2.0), fmi2OK);
    f.run(0.0, H, 5);
    let s = f.get_state();
    let first = f.run(5.0 * H, H, 15);
    assert_eq!(f.set_real(vr("collective_delta"), -3.0), fmi2OK); // changed after the save
    f.run(20.0 * H, H, 5);
    assert_eq!(f.set_state(s), fmi2OK, "{}", f.log_text());
    assert_eq!(f.get_real("collective_delta"), 2.0); // the inputs come back with the state
    let again = f.run(5.0 * H, H, 15);
    assert!(same_bits(&first, &again), "restored run differs");
    // reuse of the state object by fmi2GetFMUstate
    let mut s2 = s;
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s2) }, fmi2OK);
    assert_eq!(s2, s);
    f.free_state(s);
}

#[test]
fn serialized_state_continues_identically_in_a_fresh_instance() {
    let a = Fmu::new("ser-a");
    a.init();
    assert_eq!(a.set_real(vr("pedal_delta"), 1.5), fmi2OK);
    a.run(0.0, H, 10);
    let s = a.get_state();
    let bytes = a.serialize(s);
    assert!(bytes.starts_with(b"HELIELASTIC-FMU2"));
    let expected = a.run(10.0 * H, H, 10);

    let b = Fmu::new("ser-b"); // just instantiated
    let (st, sb) = b.deserialize(&bytes);
    assert_eq!(st, fmi2OK, "{}", b.log_text());
    assert_eq!(b.set_state(sb), fmi2OK, "{}", b.log_text());
    assert_eq!(b.get_real("pedal_delta"), 1.5);
    let got = b.run(10.0 * H, H, 10);
    assert!(same_bits(&expected, &got), "deserialized run differs");
    // serialize of the deserialized state gives the same bytes
    assert_eq!(b.serialize(sb), bytes);
    // corrupted or truncated bytes are refused with a message
    assert_eq!(b.deserialize(&bytes[..bytes.len() / 2]).0, fmi2Error);
    b.assert_logged_prefix(
        fmi2Error,
        "logStatusError",
        "fmi2DeSerializeFMUstate: serialized FMU state is corrupted: its CRC-32 is 0x",
        |rest| rest.ends_with("(a changed, missing or added byte)") && rest.contains(", the stored one 0x"),
    );
    let mut bad = bytes.clone();
    bad[0] = b'X';
    assert_eq!(b.deserialize(&bad).0, fmi2Error);
    b.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2DeSerializeFMUstate: not a serialized HeliElastic FMU state (bad magic number)",
    );
    b.free_state(sb);
    a.free_state(s);
}

#[test]
fn state_taken_before_initialization_restores_the_instantiated_state() {
    let f = Fmu::new("early");
    assert_eq!(f.set_real(vr("mass"), 7000.0), fmi2OK);
    let s = f.get_state();
    f.init();
    f.run(0.0, H, 1);
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(f.step(H, H), fmi2Error); // instantiated again
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.get_real("mass"), 7000.0);
    f.free_state(s);
}

#[test]
fn failed_step_returns_discard_and_the_instance_recovers() {
    // A step beyond the work budget of one fmi2DoStep (tests/fmi_tools.rs): the model does not
    // do it and stays as it was.
    let f = Fmu::new("discard");
    f.init();
    f.run(0.0, H, 2);
    let s = f.get_state();
    let reference = f.run(2.0 * H, H, 3);
    assert_eq!(f.set_state(s), fmi2OK, "{}", f.log_text());
    assert_eq!(f.set_real(vr("wind_down"), 10.0), fmi2OK);
    let before = f.outputs();
    assert_eq!(f.step(2.0 * H, 1e6), fmi2Discard, "{}", f.log_text());
    f.assert_logged_prefix(
        fmi2Discard,
        "logStatusDiscard",
        "fmi2DoStep: the step from t = 0.02 to 1000000.02 needs at least ",
        |rest| {
            rest.contains(" internal steps (h = 1000000 s")
                && rest.ends_with("model evaluations: use a shorter communication step")
        },
    );
    // the state is the one before the step, the outputs are finite
    assert!(same_bits(&[f.outputs()], &[before]));
    let mut t = -1.0;
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) }, fmi2OK);
    assert!((t - 2.0 * H).abs() < 1e-12, "{t}");
    // step failed: no further step and no input changes; fmi2SetFMUstate brings back the step
    // mode and the saved inputs, and the run continues exactly as without the failure
    assert_eq!(f.step(2.0 * H, H), fmi2Error);
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2DoStep: not allowed in the state `step failed` (allowed in: step complete; FMI 2.0 section 4.2.4)",
    );
    assert_eq!(f.set_state(s), fmi2OK, "{}", f.log_text());
    assert_eq!(f.get_real("wind_down"), 0.0);
    assert!(same_bits(&reference, &f.run(2.0 * H, H, 3)));
    // or fmi2Terminate / fmi2Reset after a discard
    assert_eq!(f.step(5.0 * H, 1e300), fmi2Discard);
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2OK);
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    f.init();
    f.run(0.0, H, 2);
    f.free_state(s);
}

// ------------------------------------------------------------------ reset

#[test]
fn reset_reproduces_the_run_bit_for_bit() {
    let f = Fmu::new("reset");
    let run = |f: &Fmu| {
        f.init();
        assert_eq!(f.set_real(vr("longitudinal_delta"), 1.0), fmi2OK);
        let mut r = vec![f.outputs()];
        r.extend(f.run(0.0, H, 20));
        r
    };
    assert_eq!(f.set_real(vr("mass"), 7000.0), fmi2OK);
    let _ = run(&f); // with another mass: reset must bring the start value back
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    let first = run(&f);
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2OK);
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.get_integer_after_enter("Nr"), 10);
    assert_eq!(f.get_real("mass"), 7257.9);
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    let second = run(&f);
    assert!(same_bits(&first, &second), "second run after fmi2Reset differs");
}

// ------------------------------------------------------------------ several instances

fn configured(name: &str, mass: f64, delta: f64) -> Fmu {
    let f = Fmu::new(name);
    assert_eq!(f.set_real(vr("mass"), mass), fmi2OK);
    f.init();
    assert_eq!(f.set_real(vr("collective_delta"), delta), fmi2OK);
    f
}

#[test]
fn instances_are_independent_alternately_and_in_threads() {
    const N: usize = 20;
    let alone_a = configured("a", 7257.9, 1.0).run(0.0, H, N);
    let alone_b = configured("b", 6500.0, -2.0).run(0.0, H, N);
    assert!(!same_bits(&alone_a, &alone_b));
    // alternately in one thread
    let (a, b) = (configured("a", 7257.9, 1.0), configured("b", 6500.0, -2.0));
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for k in 0..N {
        ra.extend(a.run(k as f64 * H, H, 1));
        rb.extend(b.run(k as f64 * H, H, 1));
    }
    assert!(same_bits(&alone_a, &ra) && same_bits(&alone_b, &rb));
    // in two threads at once
    let ta = std::thread::spawn(move || configured("a", 7257.9, 1.0).run(0.0, H, N));
    let tb = std::thread::spawn(move || configured("b", 6500.0, -2.0).run(0.0, H, N));
    let (ra, rb) = (ta.join().unwrap(), tb.join().unwrap());
    assert!(same_bits(&alone_a, &ra) && same_bits(&alone_b, &rb));
    // an instance created in one thread and stepped in another
    let f = configured("moved", 7257.9, 1.0);
    let r = std::thread::spawn(move || f.run(0.0, H, N)).join().unwrap();
    assert!(same_bits(&alone_a, &r));
}

#[test]
fn tolerance_goes_to_the_integrator_parameters() {
    let f = Fmu::new("tol");
    assert_eq!(unsafe { fmi2SetupExperiment(f.c, fmi2True, 1.0, 0.0, fmi2False, 0.0) }, fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2Error); // rel_tol = 1 is out of the library's range
    f.assert_logged(
        fmi2Error,
        "logStatusError",
        "fmi2ExitInitializationMode: parameter `rel_tol` = 1 is out of range: allowed [0.000000000001, 0.01]",
    );
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(unsafe { fmi2SetupExperiment(f.c, fmi2True, -1.0, 0.0, fmi2False, 0.0) }, fmi2Error);
}
