//! The unit tests of `vdyn::units` (src/units.rs).

use vdyn::units::*;

#[test]
fn conversions_invert_and_match_their_definitions() {
    // 100 km/h = 27.777… m/s, and back (to rounding).
    assert!((kmh_to_ms(100.0) - 250.0 / 9.0).abs() < 1e-12);
    assert!((ms_to_kmh(kmh_to_ms(80.0)) - 80.0).abs() < 1e-12);
    // 180° = π rad; the helper agrees with std to the last bits.
    assert!((deg_to_rad(180.0) - std::f64::consts::PI).abs() < 1e-15);
    assert!((deg_to_rad(15.0) - 15f64.to_radians()).abs() < 1e-15);
    assert!((DEG_PER_RAD * RAD_PER_DEG - 1.0).abs() < 1e-15);
    // 1 rad/g = 1/G rad/(m/s²) is 180/π deg/g.
    assert!((deg_per_g(1.0 / G) - DEG_PER_RAD).abs() < 1e-12);
}
