//! The unit tests of `vdyn::io::names` (src/io/names.rs).

use vdyn::io::names::*;

#[test]
fn names_that_could_leave_a_folder_are_refused() {
    for ok in ["loaded", "unloaded", "case_2", "v1.2", "A-b"] {
        assert!(is_valid(ok), "{ok}");
    }
    for bad in [
        "", "../evil", "a/b", "a\\b", "..", "a..b", ".hidden", "-x", "a b", "é",
    ] {
        assert!(!is_valid(bad), "{bad}");
    }
    assert!(!is_valid(&"x".repeat(65)));
}
