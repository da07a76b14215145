//! Generates `$OUT_DIR/WindShear.xml` and `$OUT_DIR/RateDamper.xml`, the modelDescription.xml
//! of the two companion FMUs, from the tables of `src/table.rs` with the project's writer
//! (`modelDescription/common.rs`, shared with HeliElastic's `build.rs`). The GUIDs reach the
//! library as the compile-time env vars `GUID_WindShear` and `GUID_RateDamper`.

#[path = "../src/fmi/categories.rs"]
mod categories;
#[path = "../modelDescription/common.rs"]
mod common;
#[path = "../src/vocabulary/scalar_variable.rs"]
mod scalar_variable;
#[path = "../modelDescription/schema.rs"]
mod schema;
#[path = "src/table.rs"]
mod table;

fn main() {
    for f in ["build.rs", "src/table.rs"] {
        println!("cargo:rerun-if-changed={f}");
    }
    common::rerun_if_changed("../");
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let date = common::generation_date("..");
    for m in table::COMPANIONS {
        // the library finds a variable's value at the index of its value reference
        for (i, v) in m.variables.iter().enumerate() {
            assert!(v.vr as usize == i && v.id == v.vr, "{}.{}: value reference and id must be {i}", m.id, v.name);
        }
        let tool = "heli-companions build.rs (serde + quick-xml)";
        let (guid, xml) = common::model_description(m.id, m.description, tool, date.as_deref(), m.variables);
        std::fs::write(out.join(format!("{}.xml", m.id)), xml).expect("writing the modelDescription");
        println!("cargo:rustc-env=GUID_{}={guid}", m.id);
    }
}
