//! The unit tests of `vdyn::report::part2` (src/report/part2/mod.rs).

use vdyn::report::text::fill;

#[test]
fn method_templates_have_exactly_their_placeholders() {
    let templates: [(&str, &[&str]); 5] = [
        (include_str!("../../src/report/part2/radius_method.md"), &[]),
        (
            include_str!("../../src/report/part2/cornering_method.md"),
            &["ay_min", "ay_max"],
        ),
        (
            include_str!("../../src/report/part2/frf_method.md"),
            &["window", "overlap", "coherence", "f_min", "f_max"],
        ),
        (
            include_str!("../../src/report/part2/nonlinear_method.md"),
            &["window_ay_max", "held_c"],
        ),
        (
            include_str!("../../src/report/part2/timedomain_method.md"),
            &["max_samples", "held_c", "prefilter_hz"],
        ),
    ];
    for (t, names) in templates {
        for n in names {
            assert_eq!(t.matches(&format!("{{{n}}}")).count(), 1, "{n} in {t}");
        }
        let values: Vec<(&str, &str)> = names.iter().map(|n| (*n, "7")).collect();
        let p = fill(t, &values);
        assert!(
            !p.contains('{') && !p.contains('}') && !p.ends_with('\n'),
            "{p}"
        );
    }
}
