//! The unit tests of `vdyn::study::manoeuvres` (src/study/manoeuvres.rs).

use vdyn::signal::iso7401::{self};
use vdyn::study::manoeuvres::*;

/// A steering step at 1 s and the step response of a second-order system (ζ = 0.5,
/// f_n = 1 Hz) with white noise σ, at 100 Hz for 12 s.
fn noisy_step(seed: u64, sigma: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (z, w) = (0.5_f64, 2.0 * std::f64::consts::PI);
    let wd = w * (1.0 - z * z).sqrt();
    let mut rng = vdyn::synth::rng::Rng::new(seed);
    let t: Vec<f64> = (0..1200).map(|i| i as f64 * 0.01).collect();
    let d = t
        .iter()
        .map(|&t| if t >= 1.0 { 1.0 } else { 0.0 })
        .collect();
    let y = t
        .iter()
        .map(|&t| {
            let s = t - 1.0;
            let clean = if s < 0.0 {
                0.0
            } else {
                1.0 - (-z * w * s).exp()
                    * ((wd * s).cos() + z / (1.0 - z * z).sqrt() * (wd * s).sin())
            };
            clean + sigma * rng.normal()
        })
        .collect();
    (t, d, y)
}

#[test]
fn a_measured_peak_interval_contains_the_closed_form_peak() {
    // Peak at π/ω_d = 0.577 s after the step, overshoot exp(−ζπ/√(1−ζ²)) = 16.30%. The
    // noise (σ = 0.01, 1% of the rise) makes a 95% interval; over 20 seeds it must hold
    // the closed form in at least 17 (the binomial 2.5% tail of 20 draws at p = 0.95 is
    // 16 or fewer).
    let (z, w) = (0.5_f64, 2.0 * std::f64::consts::PI);
    let (tp, over) = (
        std::f64::consts::PI / (w * (1.0 - z * z).sqrt()),
        100.0 * (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp(),
    );
    let (mut time_in, mut over_in) = (0, 0);
    for seed in 1..=20 {
        let (t, d, y) = noisy_step(seed, 0.01);
        let peak = iso7401::response_times(&t, &d, &y).peak;
        let ci = measured_peak_interval(&t, &d, &y, peak).expect("an overshoot");
        assert!(ci.time_s[0] <= ci.time_s[1] && ci.overshoot_percent[0] < ci.overshoot_percent[1]);
        time_in += usize::from(ci.time_s[0] <= tp && tp <= ci.time_s[1]);
        over_in += usize::from(ci.overshoot_percent[0] <= over && over <= ci.overshoot_percent[1]);
    }
    assert!(time_in >= 17, "peak time inside in {time_in} of 20");
    assert!(over_in >= 17, "overshoot inside in {over_in} of 20");
    // Without noise the interval closes to ±dt about the parabola's vertex, which holds
    // the peak.
    let (t, d, y) = noisy_step(1, 0.0);
    let peak = iso7401::response_times(&t, &d, &y).peak;
    let ci = measured_peak_interval(&t, &d, &y, peak).unwrap();
    assert!((ci.time_s[1] - ci.time_s[0] - 0.02).abs() < 1e-9, "{ci:?}");
    assert!(
        ci.time_s[0] <= tp && tp <= ci.time_s[1],
        "{ci:?} against {tp}"
    );
}
