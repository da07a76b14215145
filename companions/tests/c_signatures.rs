//! Proves that the companions' binary exports the FMI 2.0 functions with the standard's C
//! signatures: the same check as HeliElastic's (tests/c/signatures.rs), with WindShear's GUID.

#[path = "../../tests/c/signatures.rs"]
mod signatures;

use std::path::Path;

#[test]
fn exports_match_the_standard_c_signatures() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("companions_c_signatures");
    std::fs::create_dir_all(&work).unwrap();
    let stdout = signatures::compile_and_run(
        root,
        &work,
        "WINDSHEAR",
        &[format!("-DFMU_GUID=\"{}\"", heli_companions::GUIDS[0])],
        &signatures::cdylib("heli_companions"),
    );
    assert!(stdout.contains("[logStatusError] c (3): fmi2CancelStep: not supported"), "{stdout}");
    assert!(
        stdout.contains(
            "[logStatusError] c (3): fmi2SetInteger: value reference 0 is `W20`, a Real variable, not Integer"
        ),
        "the refused fmi2SetInteger: {stdout}"
    );
}
