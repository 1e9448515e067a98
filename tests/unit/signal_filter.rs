//! The unit tests of `vdyn::signal::filter` (src/signal/filter.rs).

use vdyn::signal::filter::*;

#[test]
fn butterworth_magnitude_at_and_around_the_cut_off() {
    let fs = 100.0;
    let c = lowpass(&vec![3.5; 2000], 5.0, fs);
    assert!((c[1999] - 3.5).abs() < 1e-12, "unit DC gain");
    let sine = |f: f64| -> Vec<f64> {
        (0..4000)
            .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
            .collect()
    };
    // Amplitude from the RMS over whole periods, after the start-up transient.
    let amp = |y: &[f64]| (2.0 * y[1000..3000].iter().map(|v| v * v).sum::<f64>() / 2000.0).sqrt();
    let warp = |f: f64| (std::f64::consts::PI * f / fs).tan();
    for f in [0.5, 5.0, 20.0] {
        let want = (1.0 / (1.0 + (warp(f) / warp(5.0)).powi(4))).sqrt();
        let got = amp(&lowpass(&sine(f), 5.0, fs));
        assert!((got - want).abs() < 2e-3, "{f} Hz: {got} vs {want}");
    }
}

#[test]
fn commutes_with_a_linear_system_started_at_rest() {
    // y = h * x for a first-order system h; filtering the output equals the system's
    // response to the filtered input, to rounding.
    let system = |x: &[f64]| {
        let mut s = 0.0;
        x.iter()
            .map(|v| {
                s = 0.9 * s + 0.1 * v;
                s
            })
            .collect::<Vec<f64>>()
    };
    let x: Vec<f64> = (0..500)
        .map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0 + 0.3)
        .collect();
    let a = lowpass(&system(&x), 5.0, 100.0);
    let b = system(&lowpass(&x, 5.0, 100.0));
    let err = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(err < 1e-12, "{err}");
}
