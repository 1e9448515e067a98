//! Names that come from input files and become parts of file names (case names, figure
//! stems, fit-file sections) or that name variables (channel map entries): they must match
//! [`RULE`], so that a data folder cannot make vdyn read or write outside its folders.

use crate::error::{Error, Result};

/// The rule, as printed in errors.
pub const RULE: &str = "a letter or digit, then letters, digits, '_', '.' or '-', without '..' (at most 64 characters)";

/// True when `name` matches [`RULE`].
pub fn is_valid(name: &str) -> bool {
    let mut ch = name.chars();
    matches!(ch.next(), Some(c) if c.is_ascii_alphanumeric())
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-'))
        && !name.contains("..")
}

/// Checks `name`, found at `key` of `source` (a file or an option).
pub fn check(source: &str, key: &str, name: &str) -> Result<()> {
    if is_valid(name) {
        Ok(())
    } else {
        Err(Error::input(
            source,
            format!("{key} '{}' is not a valid name", name.escape_debug()),
            format!("use {RULE}"),
        ))
    }
}
