//! The unit tests of `vdyn::report::text` (src/report/text.rs).

use vdyn::report::text::*;
use vdyn::stats::Interval;

#[test]
fn numbers_lists_and_intervals() {
    assert_eq!(f(1.23456, 2), "1.23");
    assert_eq!(f(-0.5, 0), "-0");
    assert_eq!(ci([1.0, 2.25], 1), "[1.0, 2.2]");
    let v = Interval {
        value: 1.23456,
        ci95: [3.0, 3.3],
    };
    assert_eq!(iv(&v, 2), "1.23 [3.00, 3.30]");
    assert_eq!(list(&[1.0, 2.5], 1), "1.0, 2.5");
    assert_eq!(list(&[], 1), "");
}

#[test]
fn plain_numbers_follow_the_interval_or_the_significant_digits() {
    let v = |value, lo, hi| Interval {
        value,
        ci95: [lo, hi],
    };
    // Half-width 1076 N/rad = 1.076 kN/rad: two significant digits end at 0.1 kN/rad.
    assert_eq!(
        ivr(&v(109058.0, 107982.0, 110134.0), 1e-3),
        "109.1 [108.0, 110.1]"
    );
    // Half-width 387 kN/m: tens; a lower end below zero keeps its sign.
    assert_eq!(ivr(&v(250.9e3, -136.0e3, 637.9e3), 1e-3), "250 [-140, 640]");
    // An interval that rounds to zero at one end prints "0.0", not "-0.0".
    assert_eq!(ivr(&v(1.0887, -0.0444, 2.2218), 1.0), "1.1 [0.0, 2.2]");
    // No width: four significant digits of the value.
    assert_eq!(ivr(&v(2.5, 2.5, 2.5), 1.0), "2.500 [2.500, 2.500]");
    assert_eq!(sig(0.031443, 3), "0.0314");
    assert_eq!(sig(237880.0, 3), "238000");
    assert_eq!(sig(0.0, 3), "0.00");
    assert_eq!(p_value(0.0153), "0.015");
    assert_eq!(p_value(2.67e-103), "< 0.001");
    assert_eq!(p_value(1.0), "1.000");
    assert_eq!(sci(3.2e-13, 2), "3.2 × 10⁻¹³");
    assert_eq!(sci(6.089e7, 3), "6.09 × 10⁷");
    assert_eq!(
        matrix(&[vec![0.0, -27.7778, 7.654e-4], vec![-237880.4, 1.0, -59.974]]),
        "  [      0  -27.778  0.0007654]\n  [-237880        1    -59.974]\n"
    );
    for s in [
        ivr(&v(1e-7, 0.0, 2e-7), 1.0),
        sig(6.0e-6, 2),
        sig(8.256e7, 4),
    ] {
        assert!(!s.contains('e'), "{s}");
    }
}

#[test]
fn and_list_joins_the_last_with_and() {
    let s = |v: &[&str]| and_list(&v.iter().map(|x| x.to_string()).collect::<Vec<_>>());
    assert_eq!(s(&[]), "");
    assert_eq!(s(&["a"]), "a");
    assert_eq!(s(&["a", "b"]), "a and b");
    assert_eq!(s(&["a", "b", "c"]), "a, b and c");
}

#[test]
fn fill_replaces_named_placeholders_and_drops_the_final_newline() {
    let t = "From {a} to {b} m/s², {a} again; {missing} stays.\n";
    assert_eq!(
        fill(t, &[("a", "1"), ("b", "2.5")]),
        "From 1 to 2.5 m/s², 1 again; {missing} stays."
    );
    assert_eq!(fill("static\n", &[]), "static");
}
