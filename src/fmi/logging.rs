//! Logging through the importer's callback (FMI 2.0 §2.1.5): which categories are passed on,
//! and the text of a message. Error, fatal and discard messages always reach the logger; the
//! other categories only when enabled (fmi2SetDebugLogging, or loggingOn at fmi2Instantiate).
//! Warnings (calls that return fmi2Warning) reach it always too: they report a value the model
//! changed (a saturated input), which must never pass silently.

use super::categories::Category;
use super::failure::Failure;
use super::ffi::call_logger;
use super::types::{fmi2CallbackFunctions, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Status, fmi2Warning};
use std::ffi::CString;

/// The logger of one instance: the importer's callbacks, the instance name, the categories on.
pub struct Logger {
    callbacks: fmi2CallbackFunctions,
    name: CString,
    enabled: [bool; 6],
}

impl Logger {
    pub fn new(callbacks: fmi2CallbackFunctions, name: CString, on: bool) -> Logger {
        Logger { callbacks, name, enabled: [on; 6] }
    }

    /// Is `category` passed to the logger?
    pub fn logs(&self, category: Category) -> bool {
        matches!(category, Category::Error | Category::Fatal | Category::Discard | Category::Warning)
            || self.enabled[category as usize]
    }

    /// Sends `message` under `category` when that category is passed on.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if self.logs(category) {
            call_logger(&self.callbacks, &self.name, status, category, message);
        }
    }

    /// Logs the failure of `function` under the category of its status, the function name
    /// once in front: `fmi2SetReal: unknown value reference 9999`.
    pub fn failure(&self, function: &str, failure: &Failure) {
        let status = failure.status();
        self.log(status, category_of(status), &format!("{function}: {}", failure.message()));
    }

    /// fmi2SetDebugLogging: no categories means all of them; an unknown name refuses the call
    /// (and changes nothing).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), Failure> {
        if categories.is_empty() {
            self.enabled = [on; 6];
            return Ok(());
        }
        let mut chosen = Vec::with_capacity(categories.len());
        for c in categories {
            match Category::named(c) {
                Some(cat) => chosen.push(cat),
                None => {
                    let names: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                    return Err(Failure::Error(format!(
                        "unknown log category `{c}`; the categories are {}",
                        names.join(", ")
                    )));
                }
            }
        }
        for c in chosen {
            self.enabled[c as usize] = on;
        }
        Ok(())
    }
}

/// The category of a call's status.
pub fn category_of(status: fmi2Status) -> Category {
    #[allow(non_upper_case_globals)]
    match status {
        fmi2Warning => Category::Warning,
        fmi2Discard => Category::Discard,
        fmi2Error => Category::Error,
        fmi2Fatal => Category::Fatal,
        _ => Category::All,
    }
}
