//! THE modelDescription.xml writer of every FMU of the project (`build.rs` of HeliElastic,
//! `companions/build.rs` of WindShear and RateDamper): the checks of a variable table, the
//! `<ScalarVariable>` elements, the units, the log categories, the Co-Simulation capability
//! flags, the serialization with quick-xml and the GUID.
//!
//! A build script compiles this file through `#[path]` as the module `common` of its crate
//! root, next to `schema` (`modelDescription/schema.rs`), `scalar_variable`
//! (`src/vocabulary/scalar_variable.rs`, the row type) and `categories`
//! (`src/fmi/categories.rs`).
//!
//! GUID: the XML is first serialized with an empty `guid` attribute; the 128-bit FNV-1a hash of
//! that text is formatted as `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` and the XML serialized
//! again with it. Any change of the table (or of the crate version, which is in the XML) changes
//! the GUID; an unchanged table gives the same GUID on every machine.

#![allow(dead_code)]

use crate::categories::LOG_CATEGORIES;
use crate::scalar_variable::{Causality, Initial, Start, Type, Variability, Variable, UNITS};
use crate::schema::*;
use serde::Serialize;
use std::collections::HashSet;

/// Refuses (panics, failing the build) a table that breaks a rule:
/// * value references and names unique (one namespace of value references for all types, which
///   FMI 2.0 §2.2.7 allows);
/// * a description and a unit of [`UNITS`] for every variable ("1" for non-Real ones);
/// * the causality / variability / initial combinations of FMI 2.0 §2.2.7: a parameter fixed or
///   tunable, exact, with a start value; an input continuous without `initial`, with a Real
///   start value; an output continuous, calculated, Real, without a start value;
/// * start values of the variable's type inside its range; ranges only on numbers.
pub fn check_table<I>(model: &str, table: &[Variable<I>]) {
    let mut vrs = HashSet::new();
    let mut names = HashSet::new();
    for v in table {
        let at = format!("{model}.{}", v.name);
        assert!(vrs.insert(v.vr), "{at}: duplicate value reference {}", v.vr);
        assert!(names.insert(v.name), "{at}: duplicate variable name");
        assert!(!v.description.trim().is_empty(), "{at} has no description");
        assert!(UNITS.iter().any(|u| u.name == v.unit), "{at} has the undeclared unit {:?}", v.unit);
        if v.ty != Type::Real {
            assert_eq!(v.unit, "1", "{at}: only Real variables carry a unit in FMI 2.0");
        }
        let ok = match (v.causality, v.variability, v.initial) {
            (Causality::Parameter, Variability::Fixed | Variability::Tunable, Some(Initial::Exact)) => {
                v.start != Start::None
            }
            (Causality::Input, Variability::Continuous, None) => matches!(v.start, Start::Real(_)),
            (Causality::Output, Variability::Continuous, Some(Initial::Calculated)) => {
                v.start == Start::None && v.ty == Type::Real
            }
            _ => false,
        };
        assert!(ok, "{at}: causality/variability/initial/start combination not allowed (FMI 2.0 §2.2.7)");
        let start_type_ok = matches!(
            (v.ty, v.start),
            (_, Start::None)
                | (Type::Real, Start::Real(_))
                | (Type::Integer, Start::Integer(_))
                | (Type::Boolean, Start::Boolean(_))
                | (Type::String, Start::String(_))
        );
        assert!(start_type_ok, "{at}: start value of the wrong type");
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            assert!(lo <= hi, "{at}: min > max");
        }
        let in_range = |x: f64| v.min.is_none_or(|lo| x >= lo) && v.max.is_none_or(|hi| x <= hi);
        match v.start {
            Start::Real(x) => assert!(in_range(x), "{at}: start outside [min, max]"),
            Start::Integer(i) => assert!(in_range(i as f64), "{at}: start outside [min, max]"),
            _ => {}
        }
        if matches!(v.ty, Type::Boolean | Type::String) {
            assert!(v.min.is_none() && v.max.is_none(), "{at}: a range on a non-numeric variable");
        }
    }
}

/// The shortest text that round-trips ("46.39", "1e-6").
pub fn num(x: f64) -> String {
    format!("{x:?}")
}

/// `<BaseUnit>` from SI exponents and a factor; `None` when all are trivial.
fn base_unit(kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> Option<BaseUnit> {
    let nz = |e: i32| if e == 0 { None } else { Some(e) };
    let base = BaseUnit {
        kg: nz(kg),
        m: nz(m),
        s: nz(s),
        rad: nz(rad),
        factor: if factor == 1.0 { None } else { Some(num(factor)) },
    };
    let empty =
        base.kg.is_none() && base.m.is_none() && base.s.is_none() && base.rad.is_none() && base.factor.is_none();
    (!empty).then_some(base)
}

fn scalar_variable<I>(v: &Variable<I>) -> ScalarVariable {
    let start = match v.start {
        Start::None => None,
        Start::Real(x) => Some(num(x)),
        Start::Integer(i) => Some(i.to_string()),
        Start::Boolean(b) => Some(b.to_string()),
        Start::String(s) => Some(s.to_string()),
    };
    let int = |x: Option<f64>| x.map(|x| (x as i64).to_string());
    let value = match v.ty {
        Type::Real => TypeElement::Real { unit: v.unit.to_string(), start, min: v.min.map(num), max: v.max.map(num) },
        Type::Integer => TypeElement::Integer { start, min: int(v.min), max: int(v.max) },
        Type::Boolean => TypeElement::Boolean { start },
        Type::String => TypeElement::String { start },
    };
    ScalarVariable {
        name: v.name.to_string(),
        value_reference: v.vr,
        description: v.description.to_string(),
        causality: match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
        .to_string(),
        variability: match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        }
        .to_string(),
        initial: v.initial.map(|i| match i {
            Initial::Exact => "exact".to_string(),
            Initial::Calculated => "calculated".to_string(),
        }),
        value,
    }
}

/// `<CoSimulation>` of this project's FMUs (what the FMI kit does): variable communication
/// steps, FMU states with serialization, no interpolation, no directional derivatives,
/// synchronous steps.
fn co_simulation(model_identifier: &str) -> CoSimulation {
    CoSimulation {
        model_identifier: model_identifier.into(),
        needs_execution_tool: false,
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        can_run_asynchronuously: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
    }
}

/// The `<fmiModelDescription>` of the Co-Simulation FMU `model_name` (also its
/// modelIdentifier) with the variables of `table`; version and license are those of the crate
/// being built.
fn description<I>(
    model_name: &str,
    guid: &str,
    description: &str,
    generation_tool: &str,
    table: &[Variable<I>],
) -> FmiModelDescription {
    // the units the variables name, in the order of UNITS
    let units = UNITS
        .iter()
        .filter(|u| table.iter().any(|v| v.unit == u.name))
        .map(|u| Unit { name: u.name.to_string(), base_unit: base_unit(u.kg, u.m, u.s, u.rad, u.factor) })
        .collect();
    // ModelStructure (§2.2.8): every output is listed in <Outputs>; <InitialUnknowns> holds the
    // outputs with initial="calculated" (there are no calculated parameters or states in CS).
    // An index is 1-based into <ModelVariables>; without `dependencies` an unknown may depend on
    // every known.
    let indices = |keep: fn(&Variable<I>) -> bool| -> Unknowns {
        let unknowns = table.iter().enumerate().filter(|(_, v)| keep(v)).map(|(i, _)| Unknown { index: i + 1 });
        Unknowns { unknowns: unknowns.collect() }
    };
    FmiModelDescription {
        fmi_version: "2.0".into(),
        model_name: model_name.into(),
        guid: guid.into(),
        description: description.into(),
        version: std::env::var("CARGO_PKG_VERSION").unwrap_or_default(),
        license: std::env::var("CARGO_PKG_LICENSE").unwrap_or_default(),
        generation_tool: generation_tool.into(),
        variable_naming_convention: "flat".into(),
        number_of_event_indicators: 0,
        co_simulation: co_simulation(model_name),
        unit_definitions: UnitDefinitions { units },
        log_categories: LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|(n, d)| Category { name: n.to_str().unwrap_or_default().to_string(), description: d.to_string() })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start_time: "0".into(),
            stop_time: "10".into(),
            tolerance: "1e-6".into(),
            step_size: "0.01".into(),
        },
        model_variables: ModelVariables { variables: table.iter().map(scalar_variable).collect() },
        model_structure: ModelStructure {
            outputs: indices(|v| v.causality == Causality::Output),
            initial_unknowns: indices(|v| v.causality == Causality::Output && v.initial == Some(Initial::Calculated)),
        },
    }
}

fn to_xml(md: &FmiModelDescription) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser).expect("serializing modelDescription.xml");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// 128-bit FNV-1a.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes.iter().fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

fn guid_of(hash: u128) -> String {
    let h = format!("{hash:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
}

/// `(guid, xml)`: the checked `table` of the FMU `model_name` as its modelDescription.xml.
pub fn model_description<I>(
    model_name: &str,
    text: &str,
    generation_tool: &str,
    table: &[Variable<I>],
) -> (String, String) {
    check_table(model_name, table);
    let build = |guid: &str| description(model_name, guid, text, generation_tool, table);
    let guid = guid_of(fnv1a_128(to_xml(&build("")).as_bytes()));
    let xml = to_xml(&build(&guid));
    (guid, xml)
}

/// The files a build script using this writer depends on (relative to `root`, the repository
/// root seen from the build script's crate), for `cargo:rerun-if-changed`.
pub fn rerun_if_changed(root: &str) {
    for f in [
        "modelDescription/common.rs",
        "modelDescription/schema.rs",
        "src/vocabulary/scalar_variable.rs",
        "src/fmi/categories.rs",
    ] {
        println!("cargo:rerun-if-changed={root}{f}");
    }
}
