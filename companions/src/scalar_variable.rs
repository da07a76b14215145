//! The row type of the companions' tables: HeliElastic's (`src/vocabulary/scalar_variable.rs`),
//! re-exported under the name `table.rs` uses, which `build.rs` gives the same file through
//! `#[path]`.

pub use helielastic::vocabulary::scalar_variable::*;
