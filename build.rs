//! Generates `$OUT_DIR/modelDescription.xml` (FMI 2.0 §2.2) from the variable table
//! `src/vocabulary/variables.rs` with the project's writer (`modelDescription/common.rs`, shared
//! with `companions/build.rs`), and passes the model's GUID to the crate as the compile-time
//! env var `HELIELASTIC_GUID`.

#[path = "src/fmi/categories.rs"]
mod categories;
#[path = "modelDescription/common.rs"]
mod common;
#[path = "src/vocabulary/scalar_variable.rs"]
mod scalar_variable;
#[path = "modelDescription/schema.rs"]
mod schema;
#[path = "src/vocabulary/units.rs"]
mod units;
// (the re-exports and macros the crate uses are unused here)
#[allow(unused_imports)]
#[path = "src/vocabulary/variables.rs"]
mod variables;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/vocabulary/variables.rs");
    println!("cargo:rerun-if-changed=src/vocabulary/units.rs");
    common::rerun_if_changed("");
    let date = common::generation_date("");
    let (guid, xml) = common::model_description(
        "HeliElastic",
        "Helicopter flight dynamics (UH-60A) with elastic main-rotor blades",
        "helielastic build.rs (serde + quick-xml)",
        date.as_deref(),
        variables::VARIABLES,
    );
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    std::fs::write(out.join("modelDescription.xml"), xml).expect("writing modelDescription.xml");
    println!("cargo:rustc-env=HELIELASTIC_GUID={guid}");
}
