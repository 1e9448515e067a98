//! The unit tests of `vdyn::study::derived` (src/study/derived.rs).

use vdyn::stats::Interval;
use vdyn::study::derived::*;

#[test]
fn asymmetric_intervals_round_each_end_at_its_own_distance() {
    // A symmetric interval: every number at two significant digits of the half-width.
    assert_eq!(interval_places(237.9, [234.8, 241.0], 4), [1, 1, 1]);
    // A log-scale interval a test barely determines: the value at two significant
    // digits of its distance to the low end, the low end at two of its own, the high
    // end at two of its distance: "0.37 [0.0000052, 31000]", not "0 [0, 31000]".
    assert_eq!(interval_places(0.37, [5.2e-6, 31000.0], 4), [2, 7, -3]);
    assert_eq!(
        with_interval(0.37, [5.2e-6, 31000.0], 9),
        "0.37 [0.0000052, 31000]"
    );
}

fn iv(value: f64, lo: f64, hi: f64) -> Interval {
    Interval {
        value,
        ci95: [lo, hi],
    }
}

#[test]
fn end_points_map_a_monotone_function_and_refuse_a_singular_interval() {
    // y = 1/x on [2, 4]: [0.25, 0.5], decreasing map sorted.
    let d = end_points(&iv(3.0, 2.0, 4.0), |x| 1.0 / x, Some(0.0)).unwrap();
    assert_eq!(d.ci95, [0.25, 0.5]);
    assert!((d.value - 1.0 / 3.0).abs() < 1e-15);
    assert_eq!(d.method, Method::EndPoints);
    assert!(end_points(&iv(0.1, -1.0, 1.0), |x| 1.0 / x, Some(0.0)).is_none());
}

#[test]
fn delta_method_is_exact_for_a_linear_map() {
    // y = 2 p0 − p1 with var p0 = 1, var p1 = 4, cov = 1: var y = 4 + 4 − 4 = 4.
    let cov = vec![vec![1.0, 1.0], vec![1.0, 4.0]];
    let d = delta(&[1.0, 3.0], &cov, |p| 2.0 * p[0] - p[1]).unwrap();
    assert!((d.value + 1.0).abs() < 1e-12);
    // Half-width z·σ_y with z the two-sided 95% normal quantile.
    let z_975 = 1.959_963_984_540_054;
    assert!((d.ci95[1] - d.value - z_975 * 2.0).abs() < 1e-6, "{d:?}");
}

#[test]
fn positive_intervals_stay_positive_and_flag_a_decade() {
    // ±343% of the estimate, as a barely determined stiffness: positive, not determined.
    let p = positive(&iv(171_000.0, -428_346.0, 770_041.0)).unwrap();
    assert!(p.interval.ci95[0] > 0.0);
    assert_eq!(p.determination, Determination::NotDetermined);
    // ±2%: the same width to first order and determined.
    let p = positive(&iv(100.0, 98.0, 102.0)).unwrap();
    assert!((p.interval.ci95[1] - 102.02).abs() < 0.01, "{p:?}");
    assert!(p.determination.determined());
    assert!(positive(&iv(-1.0, -2.0, 0.0)).is_none());
}

#[test]
fn rounding_follows_the_half_width() {
    assert_eq!(decimals(0.85, 3), 2);
    assert_eq!(decimals(8.5, 3), 1);
    assert_eq!(decimals(85.0, 3), 0);
    assert_eq!(decimals(850.0, 3), -1);
    assert_eq!(decimals(0.0, 3), 3);
    assert_eq!(rounded(1617.94, -1), "1620");
    assert_eq!(rounded(1617.94, 1), "1617.9");
    assert_eq!(with_interval(1.2345, [1.1, 1.4], 3), "1.23 [1.10, 1.40]");
    assert_eq!(
        with_interval(0.5, [0.49999, 0.50001], 3),
        "0.500 [0.500, 0.500]"
    );
    assert_eq!(with_interval(2.0, [f64::NAN, 3.0], 2), "2.00");
}
