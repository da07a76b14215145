//! Proves that HeliElastic's exported functions have the C signatures of the FMI 2.0 standard
//! (tests/c/signatures.rs: the cbindgen header of the kit's `fmi2_exports!`, compiled with the
//! standard `fmi2Functions.h`, then linked against the built cdylib and run), and that its
//! modelDescription.xml passes FMPy's validation (the same venv's FMPy).

#[path = "c/signatures.rs"]
mod signatures;

use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn exports_match_the_standard_c_signatures() {
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_signatures");
    std::fs::create_dir_all(&work).unwrap();
    let stdout = signatures::compile_and_run(
        Path::new(ROOT),
        &work,
        "HELIELASTIC",
        &[format!("-DFMU_GUID=\"{}\"", helielastic::fmu::GUID), format!("-DFMU_RESOURCES=\"file://{ROOT}/resources\"")],
        &signatures::cdylib("helielastic"),
    );
    // the refused fmi2CancelStep came through the variadic logger, function name once in front
    assert!(stdout.contains("[logStatusError] c (3): fmi2CancelStep: not supported"), "{stdout}");
}

#[test]
fn model_description_passes_fmpy_validation() {
    let python = signatures::venv_python(Path::new(ROOT))
        .unwrap_or_else(|| panic!("no {ROOT}/.venv: scripts/setup-venv creates it (CI does)"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("model_description");
    std::fs::create_dir_all(&dir).unwrap();
    let xml = dir.join("modelDescription.xml");
    std::fs::write(&xml, helielastic::fmu::model_description_xml()).unwrap();
    let script = "import sys\n\
from fmpy.model_description import read_model_description\n\
from fmpy.validation import validate_model_description\n\
md = read_model_description(sys.argv[1], validate=True)\n\
problems = validate_model_description(md, validate_variable_names=True, validate_model_structure=True)\n\
print(md.guid)\n\
for p in problems: print('PROBLEM', p)\n\
sys.exit(1 if problems else 0)\n";
    let out = Command::new(&python).arg("-c").arg(script).arg(&xml).output().expect("running python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "FMPy found problems:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains(helielastic::fmu::GUID));
}
