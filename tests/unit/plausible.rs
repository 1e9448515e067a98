//! The unit tests of `vdyn::plausible` (src/plausible.rs).

use vdyn::plausible::*;

#[test]
fn a_value_is_plausible_inside_its_range_and_refused_with_key_value_and_range_outside() {
    assert!(VEHICLE_MASS.contains(1200.0));
    assert!(VEHICLE_MASS.contains(50.0) && VEHICLE_MASS.contains(100_000.0));
    for v in [1e300, -1.0, 0.0, f64::NAN, f64::INFINITY, 1e-300, 49.9] {
        assert!(!VEHICLE_MASS.contains(v), "{v}");
    }
    let e = VEHICLE_MASS
        .check("fits/loaded.toml", "vehicle.mass", 1e300)
        .unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert_eq!(e.to_string(), format!("fits/loaded.toml: vehicle.mass = 1e300 kg is outside the plausible range of a vehicle mass, [50, 100000] kg — {CHECK_UNIT}"));
    let e = SPEED_KMH.check_option("--speed", 1e-9).unwrap_err();
    assert_eq!(e.to_string(), "--speed: 1e-9 km/h is outside the plausible range of a vehicle speed, [0.5, 500] km/h — give a value in [0.5, 500] km/h");
    // A unitless quantity prints no unit after its value.
    assert_eq!(
        STEERING_RATIO.fault("steering_ratio", 1e300).unwrap(),
        "steering_ratio = 1e300 is outside the plausible range of a steering ratio, [1, 60]"
    );
    // Zero and below are said to be not positive.
    assert!(AXLE_MASS
        .fault("m", -800.0)
        .unwrap()
        .contains("-800 kg is not positive, outside"));
}

#[test]
fn every_range_is_ordered_finite_and_documented() {
    for r in ALL {
        assert!(
            r.min.is_finite() && r.max.is_finite() && r.min < r.max,
            "{r:?}"
        );
    }
    // A cornering stiffness of 100 kN/rad typed in kN/rad falls out of the range.
    assert!(CORNERING_STIFFNESS.contains(100e3) && !CORNERING_STIFFNESS.contains(100.0));
    let doc = include_str!("../../docs/robustness.md");
    assert!(
        doc.contains(&markdown_table()),
        "docs/robustness.md must hold plausible::markdown_table():\n{}",
        markdown_table()
    );
}

#[test]
fn work_sizes_are_counted_before_allocation_and_bounded() {
    assert_eq!(work_size("--duration", 10.0, 0.001).unwrap(), 10_001);
    let e = work_size("--duration", 1e12, 0.001).unwrap_err();
    assert!(e.to_string().contains("more than the limit of 2e7"), "{e}");
    // NaN, infinite and negative counts are refused too.
    assert!(work_size("x", f64::NAN, 1.0).is_err());
    assert!(work_size("x", 1.0, 0.0).is_err());
    assert!(work_size("x", -1.0, 1.0).is_err());
}

#[test]
fn agreement_within_its_tolerance() {
    assert!(agree("f", "a + b = l", 2.51, 2.51 + 1e-12, 1e-6, "fix").is_ok());
    let e = agree("f", "a + b = l", 3.0, 2.51, 1e-6, "fix").unwrap_err();
    assert!(e.to_string().contains("a + b = l: 3 ≠ 2.51"), "{e}");
}
