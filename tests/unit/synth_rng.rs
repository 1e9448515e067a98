//! The unit tests of `vdyn::synth::rng` (src/synth/rng.rs).

use vdyn::synth::rng::*;

#[test]
fn normal_moments() {
    let mut r = Rng::new(1);
    let x: Vec<f64> = (0..200_000).map(|_| r.normal()).collect();
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / x.len() as f64;
    // Standard errors: mean 0.0022, variance 0.0032; 5 sigma bounds.
    assert!(m.abs() < 0.012 && (v - 1.0).abs() < 0.016, "{m} {v}");
}
