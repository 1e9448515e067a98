//! The unit tests of `vdyn::signal::iso7401` (src/signal/iso7401.rs).

use vdyn::signal::iso7401::*;

/// Unit steering step at 1 s, sampled at 1 kHz for 20 s.
fn step() -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..20_000).map(|i| i as f64 * 1e-3).collect();
    let d = t
        .iter()
        .map(|&t| if t >= 1.0 { 1.0 } else { 0.0 })
        .collect();
    (t, d)
}

#[test]
fn second_order_step_has_the_closed_form_overshoot_and_peak_time() {
    // y = 1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t): peak at π/ω_d, overshoot
    // exp(−ζπ/√(1−ζ²)) = 16.30% for ζ = 0.5 (sampling at 1 ms puts the peak within 1 ms).
    let (t, d) = step();
    let (z, w) = (0.5_f64, 2.0 * std::f64::consts::PI);
    let wd = w * (1.0 - z * z).sqrt();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| {
            let s = (t - 1.0).max(0.0);
            1.0 - (-z * w * s).exp() * ((wd * s).cos() + z / (1.0 - z * z).sqrt() * (wd * s).sin())
        })
        .collect();
    let r = response_times(&t, &d, &y);
    let Some(Peak::At {
        time_s,
        overshoot_percent,
    }) = r.peak
    else {
        panic!("{r:?}")
    };
    let os = 100.0 * (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
    assert!(
        (overshoot_percent - os).abs() < 0.01,
        "{overshoot_percent} vs {os}"
    );
    assert!(
        (time_s - std::f64::consts::PI / wd).abs() < 1.5e-3,
        "{time_s}"
    );
}

#[test]
fn first_order_step_has_no_overshoot_and_its_response_time() {
    // y = 1 − e^{−t/τ}: 90% at τ ln 10, no peak.
    let (t, d) = step();
    let tau = 0.2;
    let y: Vec<f64> = t
        .iter()
        .map(|&t| 1.0 - (-(t - 1.0).max(0.0) / tau).exp())
        .collect();
    let r = response_times(&t, &d, &y);
    assert_eq!(r.peak, Some(Peak::NoOvershoot));
    assert!((r.response_time.unwrap() - tau * 10f64.ln()).abs() < 1.5e-3);
}

#[test]
fn an_overshoot_below_the_threshold_is_a_plateau() {
    // A 0.5% bump on the plateau (the rigid model's a_y of the bundled J-turn rises
    // 0.56% above its last second's mean) is no peak.
    let (t, d) = step();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| {
            if t < 1.0 {
                0.0
            } else if (3.0..3.5).contains(&t) {
                1.005
            } else {
                1.0
            }
        })
        .collect();
    assert_eq!(response_times(&t, &d, &y).peak, Some(Peak::NoOvershoot));
    let y: Vec<f64> = y
        .iter()
        .map(|v| if *v > 1.001 { 1.05 } else { *v })
        .collect();
    let p = response_times(&t, &d, &y).peak;
    assert!(
        matches!(p, Some(Peak::At { overshoot_percent, .. }) if (overshoot_percent - 5.0).abs() < 1e-9),
        "{p:?}"
    );
}
