//! One row of an FMU's variable table, an FMI 2.0 `<ScalarVariable>` (§2.2.7), the units a row
//! may name, and a value of any FMI base type: the types of the tables of the project's three
//! FMUs (HeliElastic's `variables.rs`, the companions' `companions/src/table.rs`). The FMI kit
//! (`src/fmi/`) serves a table at run time; the build scripts (`modelDescription/common.rs`) turn
//! the same table into `modelDescription.xml`.
//!
//! Pure data with no dependencies (`core`/`std` only), so that the build scripts can compile it
//! through `#[path]` next to the tables.

#![allow(dead_code)]

/// FMI 2.0 §2.2.7 `causality`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI 2.0 §2.2.7 `variability`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// FMI 2.0 §2.2.7 `initial`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

/// The FMI 2.0 base type of a variable (the child element of `<ScalarVariable>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
}

impl Type {
    /// The name of the type in FMI 2.0 (and in messages).
    pub const fn name(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
            Type::String => "String",
        }
    }
    /// The name with its indefinite article ("an Integer").
    pub const fn with_article(self) -> &'static str {
        match self {
            Type::Real => "a Real",
            Type::Integer => "an Integer",
            Type::Boolean => "a Boolean",
            Type::String => "a String",
        }
    }
}

/// A start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// No start value (outputs with `initial="calculated"`).
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

impl Start {
    /// The start value of a Real variable; 0 for a variable without a start value (an output).
    /// Panics for another type (the build scripts check that every start value has the type of
    /// its variable).
    pub const fn real(self) -> f64 {
        match self {
            Start::Real(x) => x,
            Start::None => 0.0,
            _ => panic!("not the start value of a Real variable"),
        }
    }
    /// The start value of an Integer variable.
    pub const fn integer(self) -> i32 {
        match self {
            Start::Integer(i) => i,
            _ => panic!("not the start value of an Integer variable"),
        }
    }
    /// The start value of a Boolean variable.
    pub const fn boolean(self) -> bool {
        match self {
            Start::Boolean(b) => b,
            _ => panic!("not the start value of a Boolean variable"),
        }
    }
    /// The start value as a [`Value`] (`None` for no start value).
    pub fn value(self) -> Option<Value> {
        Some(match self {
            Start::None => return None,
            Start::Real(x) => Value::Real(x),
            Start::Integer(i) => Value::Integer(i),
            Start::Boolean(b) => Value::Boolean(b),
            Start::String(s) => Value::String(s.to_string()),
        })
    }
}

/// One value of any FMI 2.0 base type.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    pub fn ty(&self) -> Type {
        match self {
            Value::Real(_) => Type::Real,
            Value::Integer(_) => Type::Integer,
            Value::Boolean(_) => Type::Boolean,
            Value::String(_) => Type::String,
        }
    }
    /// A Real or Integer value as a number (integers are exact in an f64).
    pub fn number(&self) -> Option<f64> {
        match *self {
            Value::Real(x) => Some(x),
            Value::Integer(i) => Some(i as f64),
            _ => None,
        }
    }
}

/// One row of a variable table (one FMI 2.0 `<ScalarVariable>`). `I` identifies the variable
/// inside its model (HeliElastic: `variables::Id`; the companions: the value reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable<I> {
    pub id: I,
    pub vr: u32,
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: the attribute is not written (inputs).
    pub initial: Option<Initial>,
    pub ty: Type,
    /// A name from [`UNITS`]; for Integer, Boolean and String variables, which have no `unit`
    /// attribute in FMI 2.0, documentation only and always `"1"`.
    pub unit: &'static str,
    pub start: Start,
    /// The range of a Real or Integer value (integers are stored exactly in an f64); with
    /// finiteness, the rule a value must obey (`ModelError::check`).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    /// The unit a tool shows the value in (FMI 2.0 `displayUnit`, a name of [`DISPLAY_UNITS`]
    /// of the row's `unit`); `None`: the unit itself.
    pub display_unit: Option<&'static str>,
    /// The inputs (by name) an output depends on directly, within the same communication point
    /// (its `<ModelStructure>` `dependencies`, FMI 2.0 §2.2.8): `Some(&[])` for an output with
    /// no direct feedthrough (a state of the model); `None`: not stated (every input).
    pub depends_on: Option<&'static [&'static str]>,
}

impl<I: Copy> Variable<I> {
    /// The row shown in the display unit `unit` (a name of [`DISPLAY_UNITS`]).
    pub const fn display(self, unit: &'static str) -> Self {
        Variable { display_unit: Some(unit), ..self }
    }
    /// The row with the range `[min, max]`.
    pub const fn range(self, min: f64, max: f64) -> Self {
        Variable { min: Some(min), max: Some(max), ..self }
    }
    /// The output row depending directly on the inputs named `inputs` (none: no direct
    /// feedthrough).
    pub const fn depends(self, inputs: &'static [&'static str]) -> Self {
        Variable { depends_on: Some(inputs), ..self }
    }
}

/// A fixed parameter (`initial="exact"`) with its type, unit, start value and range.
#[allow(clippy::too_many_arguments)]
pub const fn parameter<I>(
    id: I,
    vr: u32,
    name: &'static str,
    ty: Type,
    unit: &'static str,
    start: Start,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
) -> Variable<I> {
    Variable {
        id,
        vr,
        name,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        ty,
        unit,
        start,
        min,
        max,
        description,
        display_unit: None,
        depends_on: None,
    }
}

/// A continuous Real input (no `initial` attribute, start value 0) or output
/// (`initial="calculated"`, no start value), without a range.
pub const fn signal<I>(
    causality: Causality,
    id: I,
    vr: u32,
    name: &'static str,
    unit: &'static str,
    description: &'static str,
) -> Variable<I> {
    let output = matches!(causality, Causality::Output);
    Variable {
        id,
        vr,
        name,
        causality,
        variability: Variability::Continuous,
        initial: if output { Some(Initial::Calculated) } else { None },
        ty: Type::Real,
        unit,
        start: if output { Start::None } else { Start::Real(0.0) },
        min: None,
        max: None,
        description,
        display_unit: None,
        depends_on: None,
    }
}

/// The row of `table` with value reference `vr`.
pub fn by_vr<I>(table: &[Variable<I>], vr: u32) -> Option<&Variable<I>> {
    table.iter().find(|v| v.vr == vr)
}

/// The row of `table` named `name`.
pub fn by_name<'a, I>(table: &'a [Variable<I>], name: &str) -> Option<&'a Variable<I>> {
    table.iter().find(|v| v.name == name)
}

/// A unit and its SI base-unit exponents and factor (FMI 2.0 §2.2.2 `<BaseUnit>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub factor: f64,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> UnitDef {
    UnitDef { name, kg, m, s, rad, factor }
}

/// Every unit a variable of the project's FMUs may name; a modelDescription.xml declares those
/// its variables use, in this order.
pub const UNITS: &[UnitDef] = &[
    unit("m", 0, 1, 0, 0, 1.0),
    unit("m/s", 0, 1, -1, 0, 1.0),
    unit("rad", 0, 0, 0, 1, 1.0),
    unit("rad/s", 0, 0, -1, 1, 1.0),
    unit("N", 1, 1, -2, 0, 1.0),
    unit("N.m", 1, 2, -2, 0, 1.0),
    unit("W", 1, 2, -3, 0, 1.0),
    unit("kg", 1, 0, 0, 0, 1.0),
    unit("s", 0, 0, 1, 0, 1.0),
    unit("%", 0, 0, 0, 0, 0.01),
    unit("1", 0, 0, 0, 0, 1.0),
    unit("%/(rad/s)", 0, 0, 1, -1, 0.01),
];

/// A display unit of a unit (FMI 2.0 §2.2.2 `<DisplayUnit>`): shown value = `factor` × value
/// (no offset is needed here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnitDef {
    pub name: &'static str,
    /// The unit of [`UNITS`] it shows.
    pub unit: &'static str,
    pub factor: f64,
}

/// One foot, m (international foot, exact).
const FOOT_M: f64 = 0.3048;
/// One knot, m/s (one nautical mile, 1852 m exact, per hour).
const KNOT_MPS: f64 = 1852.0 / 3600.0;

/// The display units a variable may name; a modelDescription.xml declares, under each of its
/// units, those its variables use.
pub const DISPLAY_UNITS: &[DisplayUnitDef] = &[
    DisplayUnitDef { name: "deg", unit: "rad", factor: 180.0 / core::f64::consts::PI },
    DisplayUnitDef { name: "deg/s", unit: "rad/s", factor: 180.0 / core::f64::consts::PI },
    DisplayUnitDef { name: "rpm", unit: "rad/s", factor: 60.0 / core::f64::consts::TAU },
    DisplayUnitDef { name: "kn", unit: "m/s", factor: 1.0 / KNOT_MPS },
    DisplayUnitDef { name: "ft/min", unit: "m/s", factor: 60.0 / FOOT_M },
    DisplayUnitDef { name: "ft", unit: "m", factor: 1.0 / FOOT_M },
];
