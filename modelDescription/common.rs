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
//! again with it (the generation date left out of the hash). Any change of the table (or of the
//! crate version, which is in the XML) changes the GUID; an unchanged table gives the same GUID on
//! every machine and at every commit.

#![allow(dead_code)]

use crate::categories::LOG_CATEGORIES;
use crate::scalar_variable::{Causality, Initial, Start, Type, Variability, Variable, DISPLAY_UNITS, UNITS};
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
        if let Some(d) = v.display_unit {
            assert!(v.ty == Type::Real, "{at}: a display unit on a non-Real variable");
            assert!(
                DISPLAY_UNITS.iter().any(|u| u.name == d && u.unit == v.unit),
                "{at}: display unit {d:?} is not one of the unit {:?} (scalar_variable.rs DISPLAY_UNITS)",
                v.unit
            );
        }
        if let Some(deps) = v.depends_on {
            assert!(v.causality == Causality::Output, "{at}: only outputs declare dependencies");
            for d in deps {
                let ok = table.iter().any(|k| k.name == *d && k.causality == Causality::Input);
                assert!(ok, "{at}: depends on {d:?}, which is not an input of the table");
            }
        }
    }
}

/// The generation date of the description (FMI 2.0 `generationDateAndTime`, xs:dateTime in
/// UTC): `SOURCE_DATE_EPOCH` when set (reproducible builds), else the commit time of the
/// source's git HEAD; `None` when neither is known. Never the build's wall clock, so that the
/// same source gives the same modelDescription.xml.
pub fn generation_date(root: &str) -> Option<String> {
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");
    let epoch: i64 = match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(v) => v.trim().parse().ok()?,
        Err(_) => {
            let dir = if root.is_empty() { "." } else { root };
            let git = |args: &[&str]| -> Option<String> {
                let o = std::process::Command::new("git").arg("-C").arg(dir).args(args).output().ok()?;
                o.status.success().then(|| String::from_utf8_lossy(&o.stdout).trim().to_string())
            };
            // rerun when HEAD moves (a commit, a checkout)
            for path in ["HEAD", "logs/HEAD"] {
                if let Some(p) = git(&["rev-parse", "--path-format=absolute", "--git-path", path]) {
                    println!("cargo:rerun-if-changed={p}");
                }
            }
            git(&["log", "-1", "--format=%ct", "HEAD"])?.parse().ok()?
        }
    };
    Some(utc_date_time(epoch))
}

/// `YYYY-MM-DDThh:mm:ssZ` of a Unix time (proleptic Gregorian calendar, H. Hinnant's
/// days-from-civil inverse).
fn utc_date_time(epoch: i64) -> String {
    let (days, secs) = (epoch.div_euclid(86_400), epoch.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", secs / 3600, secs / 60 % 60, secs % 60)
}

/// Who wrote the model and under which terms (FMI 2.0 `author`, `copyright`, `license`): the
/// `authors` and `license` of the crate being built; the copyright year is that of the
/// generation date.
struct Provenance {
    author: String,
    copyright: String,
    license: String,
}

fn provenance(date: Option<&str>) -> Provenance {
    let author = std::env::var("CARGO_PKG_AUTHORS").unwrap_or_default().replace(':', ", ");
    let year = date.map(|d| d[..4].to_string()).unwrap_or_default();
    let license = std::env::var("CARGO_PKG_LICENSE").unwrap_or_default();
    let copyright = format!("Copyright (c) {year} {author}").replace("  ", " ");
    Provenance { author, copyright, license }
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
        Type::Real => TypeElement::Real {
            unit: v.unit.to_string(),
            display_unit: v.display_unit.map(str::to_string),
            start,
            min: v.min.map(num),
            max: v.max.map(num),
        },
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
    date: Option<&str>,
    table: &[Variable<I>],
) -> FmiModelDescription {
    let meta = provenance(date);
    // the units the variables name, in the order of UNITS
    let units = UNITS
        .iter()
        .filter(|u| table.iter().any(|v| v.unit == u.name))
        .map(|u| Unit {
            name: u.name.to_string(),
            base_unit: base_unit(u.kg, u.m, u.s, u.rad, u.factor),
            // the display units of this unit that a variable uses, in the order of DISPLAY_UNITS
            display_units: DISPLAY_UNITS
                .iter()
                .filter(|d| d.unit == u.name && table.iter().any(|v| v.display_unit == Some(d.name)))
                .map(|d| DisplayUnit { name: d.name.to_string(), factor: num(d.factor) })
                .collect(),
        })
        .collect();
    // ModelStructure (§2.2.8): every output is listed in <Outputs>; <InitialUnknowns> holds the
    // outputs with initial="calculated" (there are no calculated parameters or states in CS).
    // An index is 1-based into <ModelVariables>; without `dependencies` an unknown may depend on
    // every known.
    // `dependencies` (§2.2.8): an output declaring its direct inputs lists them (empty: a state,
    // no feedthrough); as an initial unknown it depends on those inputs and on the parameters
    // (the knowns of initialization: inputs and initial="exact" variables).
    let index_of = |name: &str| table.iter().position(|k| k.name == name).map(|i| i + 1);
    let list = |mut ix: Vec<usize>| {
        ix.sort_unstable();
        ix.dedup();
        ix.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
    };
    let direct = |v: &Variable<I>| -> Option<Vec<usize>> {
        v.depends_on.map(|deps| deps.iter().filter_map(|d| index_of(d)).collect())
    };
    let parameters: Vec<usize> = table
        .iter()
        .enumerate()
        .filter(|(_, k)| k.causality == Causality::Parameter && k.initial == Some(Initial::Exact))
        .map(|(i, _)| i + 1)
        .collect();
    let outputs = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| Unknown { index: i + 1, dependencies: direct(v).map(list) })
        .collect();
    let initial_unknowns = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output && v.initial == Some(Initial::Calculated))
        .map(|(i, v)| Unknown {
            index: i + 1,
            dependencies: direct(v).map(|d| list(d.into_iter().chain(parameters.iter().copied()).collect())),
        })
        .collect();
    FmiModelDescription {
        fmi_version: "2.0".into(),
        model_name: model_name.into(),
        guid: guid.into(),
        description: description.into(),
        author: meta.author,
        version: std::env::var("CARGO_PKG_VERSION").unwrap_or_default(),
        copyright: meta.copyright,
        license: meta.license,
        generation_tool: generation_tool.into(),
        generation_date_and_time: date.map(str::to_string),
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
            outputs: Unknowns { unknowns: outputs },
            initial_unknowns: Unknowns { unknowns: initial_unknowns },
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

/// `(guid, xml)`: the checked `table` of the FMU `model_name` as its modelDescription.xml,
/// generated on `date` ([`generation_date`]). The GUID hashes the XML without the GUID and
/// without the date: it changes with the model, not with the commit.
pub fn model_description<I>(
    model_name: &str,
    text: &str,
    generation_tool: &str,
    date: Option<&str>,
    table: &[Variable<I>],
) -> (String, String) {
    check_table(model_name, table);
    let undated = to_xml(&description(model_name, "", text, generation_tool, None, table));
    let guid = guid_of(fnv1a_128(undated.as_bytes()));
    let xml = to_xml(&description(model_name, &guid, text, generation_tool, date, table));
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
