//! The unit tests of `vdyn::report::document::captions` (src/report/document/captions.rs).

use vdyn::report::document::captions::*;

#[test]
fn every_stem_has_one_reading_and_a_per_case_stem_finds_its_prefix() {
    let jturn = reading("fig_2j_jturn_any case name").unwrap();
    assert!(jturn.contains("Table 2j.2"), "{jturn}");
    assert_eq!(reading("fig_2j_jturn_loaded"), Some(jturn));
    assert_ne!(
        reading("fig_1d_flat_preload"),
        reading("fig_1d_flat_no_preload")
    );
    assert!(reading("fig_9z_unknown").is_none());
    // No key is a prefix of another, so a stem never depends on which of two keys wins.
    for (a, _) in READINGS {
        for (b, _) in READINGS {
            assert!(a == b || !b.starts_with(a), "{a} is a prefix of {b}");
        }
    }
}
