//! The unit tests of `vdyn::io::sensors` (src/io/sensors.rs).

use std::path::Path;
use vdyn::io::sensors::*;

#[test]
fn butterworth_group_delay_at_zero_frequency() {
    // First order: τ = RC = 1/ω_c; second order: √2/ω_c (H = ω_c²/(s² + √2 ω_c s + ω_c²)).
    let w = 2.0 * std::f64::consts::PI * 10.0;
    let f1 = FilterSpec {
        order: 1,
        cutoff_hz: 10.0,
    };
    let f2 = FilterSpec {
        order: 2,
        cutoff_hz: 10.0,
    };
    assert!((filter_delay(&f1) - 1.0 / w).abs() < 1e-15);
    assert!((filter_delay(&f2) - std::f64::consts::SQRT_2 / w).abs() < 1e-15);
}

#[test]
fn positions_beyond_the_car_and_delays_out_of_range_are_refused_with_key_and_range() {
    let p = Path::new("vehicle.toml");
    let ok = SensorsTable {
        imu_position_m: Some([-1.0, 0.0, 0.3]),
        ..Default::default()
    };
    assert!(ok.validate(p, 2.5, Some(0.74)).is_ok());
    let far = SensorsTable {
        imu_position_m: Some([-6.0, 0.0, 0.3]),
        ..Default::default()
    };
    let e = far.validate(p, 2.5, Some(0.74)).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(
        e.to_string()
            .contains("sensors.imu_position_m x = -6 m is outside the car, [-4.000, 1.500] m"),
        "{e}"
    );
    let wide = SensorsTable {
        slip_sensor_position_m: Some([0.0, 1.5, 0.3]),
        ..Default::default()
    };
    let e = wide.validate(p, 2.5, Some(0.74)).unwrap_err();
    assert!(
        e.to_string().contains(
            "sensors.slip_sensor_position_m y = 1.5 m is outside the car, [-1.240, 1.240] m"
        ),
        "{e}"
    );
    let late = SensorsTable {
        delay_s: Some(ChannelValues {
            delta_s: Some(20.0),
            ..Default::default()
        }),
        ..Default::default()
    };
    let e = late.validate(p, 2.5, None).unwrap_err();
    assert!(
        e.to_string()
            .contains("sensors.delay_s.delta_s = 20 s is outside the plausible range"),
        "{e}"
    );
}

#[test]
fn a_roll_channel_in_degrees_is_refused_by_its_peak_or_its_gradient() {
    let p = Path::new("x.mat");
    let ay: Vec<f64> = (0..100).map(|i| 7.0 * (i as f64 / 99.0)).collect();
    let rad: Vec<f64> = ay.iter().map(|a| 0.006 * a).collect();
    assert!(check_roll_channel(p, &rad, &ay).is_ok());
    let deg: Vec<f64> = rad.iter().map(|v| v.to_degrees()).collect();
    let e = check_roll_channel(p, &deg, &ay).unwrap_err();
    assert!(e.to_string().contains("roll (peak |φ|) = 2.4"), "{e}");
    // Small roll in degrees (under 0.3 "rad" at its peak) is caught by its gradient.
    let small: Vec<f64> = ay.iter().map(|a| (0.0006 * a).to_degrees()).collect();
    let e = check_roll_channel(p, &small, &ay).unwrap_err();
    assert!(e.to_string().contains("roll / ay (roll gradient)"), "{e}");
}
