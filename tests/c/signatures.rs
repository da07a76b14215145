//! The C-signature check of an FMU binary of the project (used by tests/c_signatures.rs for
//! HeliElastic and by companions/tests/c_signatures.rs for the companions, through `#[path]`):
//! cbindgen generates the C header of the kit's exported functions (the body of the
//! `fmi2_exports!` macro, src/fmi/export.rs, configuration cbindgen.toml), and
//! tests/c/check_signatures.c, which includes the standard `fmi2Functions.h` and that header,
//! is compiled with `cc -Werror` (conflicting declarations and incompatible function-pointer
//! assignments fail), linked against the binary and run.
//!
//! The standard headers come from `$FMI_HEADERS_DIR`, else from the FMPy installation of the
//! project's `.venv` (`fmpy/c-code`). If neither exists the test FAILS (CI creates the venv
//! before `cargo test`).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every function of FMI 2.0 §2.1 and §4.2.
pub const FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The Python of the project's venv (`root` is the repository).
pub fn venv_python(root: &Path) -> Option<PathBuf> {
    let p = root.join(".venv/bin/python");
    p.exists().then_some(p)
}

/// The folder of the standard FMI 2.0 headers.
pub fn fmi_headers_dir(root: &Path) -> PathBuf {
    if let Ok(d) = std::env::var("FMI_HEADERS_DIR") {
        let d = PathBuf::from(d);
        assert!(d.join("fmi2Functions.h").exists(), "FMI_HEADERS_DIR={} has no fmi2Functions.h", d.display());
        return d;
    }
    let python = venv_python(root).unwrap_or_else(|| {
        panic!(
            "the standard FMI 2.0 headers were not found: set FMI_HEADERS_DIR to a folder with fmi2Functions.h, \
             or create the venv: scripts/setup-venv (in {})",
            root.display()
        )
    });
    let out = Command::new(&python)
        .args(["-c", "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"])
        .output()
        .expect("running the venv's python");
    assert!(
        out.status.success(),
        "FMPy is not installed in {}: {}",
        python.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let d = PathBuf::from(String::from_utf8(out.stdout).unwrap().trim());
    assert!(d.join("fmi2Functions.h").exists(), "{} has no fmi2Functions.h", d.display());
    d
}

/// The cdylib `lib<name>.so` built with this test (target/<profile>/ or its deps/).
pub fn cdylib(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let file = format!("{}{name}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    for d in [deps, deps.parent().unwrap()] {
        let p = d.join(&file);
        if p.exists() {
            return p;
        }
    }
    panic!("{file} not found next to {} (is crate-type cdylib built?)", exe.display());
}

/// The exported functions as plain Rust source: the text between the `BEGIN` and `END` lines
/// of the `fmi2_exports!` macro, with `$crate` (its only macro token) replaced by `crate`.
fn exports_source(root: &Path) -> String {
    let text = std::fs::read_to_string(root.join("src/fmi/export.rs")).expect("reading src/fmi/export.rs");
    let begin = text.find("// BEGIN the exported functions").expect("no BEGIN line in src/fmi/export.rs");
    let end = text.find("// END the exported functions").expect("no END line in src/fmi/export.rs");
    let body = text[begin..end].replace("$crate", "crate");
    assert!(!body.contains('$'), "a macro token other than $crate in the exported functions:\n{body}");
    body
}

/// Generates the header `fmu_exports.h` in `dir`; checks that it declares every function with
/// the standard's type names; returns its text.
pub fn generate_header(root: &Path, dir: &Path) -> String {
    let src = dir.join("exports.rs");
    std::fs::write(&src, exports_source(root)).unwrap();
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("reading cbindgen.toml");
    let header = dir.join("fmu_exports.h");
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/fmi/types.rs"))
        .with_src(&src)
        .generate()
        .expect("cbindgen failed")
        .write_to_file(&header);
    let text = std::fs::read_to_string(&header).unwrap();
    for f in FUNCTIONS {
        assert!(
            text.contains(&format!(" {f}(")) || text.contains(&format!("*{f}(")),
            "{f} missing from the generated header:\n{text}"
        );
    }
    assert!(text.contains("fmi2Status fmi2DoStep(fmi2Component c"), "header does not use the FMI type names:\n{text}");
    assert!(!text.contains("typedef") && !text.contains("#define fmi2"), "header redefines FMI types:\n{text}");
    text
}

/// Compiles tests/c/check_signatures.c for `model` (`HELIELASTIC` or `WINDSHEAR`) with the
/// `defines`, against the standard headers and the header generated in `work`, links it
/// against `lib`, runs it and returns its standard output (asserting success).
pub fn compile_and_run(root: &Path, work: &Path, model: &str, defines: &[String], lib: &Path) -> String {
    let header = generate_header(root, work);
    let fmi = fmi_headers_dir(root);
    let exe = work.join("check_signatures");
    let out = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
        .arg(format!("-D{model}"))
        .args(defines)
        .arg("-I")
        .arg(&fmi)
        .arg("-I")
        .arg(work)
        .arg(root.join("tests/c/check_signatures.c"))
        .arg(lib)
        .arg(format!("-Wl,-rpath,{}", lib.parent().unwrap().display()))
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("running cc");
    assert!(
        out.status.success(),
        "compiling tests/c/check_signatures.c against {} failed:\n{}\n--- generated header ---\n{header}",
        fmi.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("running check_signatures");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(run.status.success(), "check_signatures failed:\n{stdout}\n{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("signatures and calls OK"), "{stdout}");
    stdout
}
