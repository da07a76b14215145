//! The log categories of every FMU of the project (FMI 2.0 §2.2.4 `<LogCategories>`, §2.1.5
//! fmi2SetDebugLogging): their names and descriptions, in one place for the kit's logger
//! (`logging.rs`) and the modelDescription writer of the build scripts
//! (`modelDescription/common.rs`, which compiles this file through `#[path]`: no dependencies).

#![allow(dead_code)]

use std::ffi::CStr;

/// A log category; `Category as usize` indexes [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events,
    Warning,
    Discard,
    Error,
    Fatal,
    All,
}

/// `(name, description)` of each [`Category`], in the order of the enum and of
/// `<LogCategories>`.
pub const LOG_CATEGORIES: [(&CStr, &str); 6] = [
    (c"logEvents", "state-machine transitions (initialization, termination, reset)"),
    (c"logStatusWarning", "calls that return fmi2Warning (for example an input saturated at a stop); always logged"),
    (c"logStatusDiscard", "calls that return fmi2Discard (for example a failed fmi2DoStep); always logged"),
    (c"logStatusError", "calls that return fmi2Error; always logged"),
    (c"logStatusFatal", "calls that return fmi2Fatal; always logged"),
    (c"logAll", "every call of the FMI interface"),
];

impl Category {
    pub const ALL: [Category; 6] =
        [Category::Events, Category::Warning, Category::Discard, Category::Error, Category::Fatal, Category::All];

    /// The name, as the importer passes it to fmi2SetDebugLogging.
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0.to_str().unwrap_or("?")
    }

    pub fn c_name(self) -> &'static CStr {
        LOG_CATEGORIES[self as usize].0
    }

    /// The category named `name`.
    pub fn named(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }
}
