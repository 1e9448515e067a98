//! The unit tests of `vdyn::report::part1` (src/report/part1/mod.rs).

use vdyn::report::text::fill;

#[test]
fn flat_road_template_has_exactly_its_placeholders() {
    let t = include_str!("../../src/report/part1/flat_road.md");
    let names = [
        "hand_mm",
        "spring_front_mm",
        "preload_front",
        "spring_front",
        "spring_rear_mm",
        "preload_rear",
        "spring_rear",
        "tyre_front_mm",
        "tyre_rear_mm",
        "cg_moves",
        "cg_mm",
        "max_acc",
    ];
    for n in names {
        assert_eq!(t.matches(&format!("{{{n}}}")).count(), 1, "{n}");
    }
    let values: Vec<(&str, &str)> = names.iter().map(|n| (*n, "7")).collect();
    let p = fill(t, &values);
    assert!(!p.contains('{') && !p.contains('}'), "{p}");
    assert!(p.contains("the CG 7 7 mm"), "{p}");
}
