//! The unit tests of `vdyn::study::ride` (src/study/ride.rs).

use vdyn::model::halfcar::modes::HalfCarMode;
use vdyn::study::ride::*;

fn mode(name: &str, hz: f64) -> HalfCarMode {
    HalfCarMode {
        name: name.into(),
        undamped_hz: hz,
        damped_hz: hz,
        damping_ratio: 0.3,
        shape: [1.0, 0.0, 0.0, 0.0],
    }
}

#[test]
fn spectra_features_find_the_peaks_and_notches_that_are_there() {
    // Spectra on a 0.25 Hz grid: resonance bumps (Lorentzians) and a narrow
    // multiplicative notch to 1% at 4 Hz.
    let f: Vec<f64> = (0..=120).map(|k| 0.25 * k as f64).collect();
    let bump = |x: f64, at: f64, w: f64| 1.0 / (1.0 + ((x - at) / w).powi(2));
    let notch = |x: f64| 1.0 - 0.99 * (-((x - 4.0) / 0.2).powi(2)).exp();
    let cg: Vec<f64> = f.iter().map(|&x| bump(x, 1.5, 0.4) * notch(x)).collect();
    // The pitch spectrum's largest value in the body band lies at 3 Hz, far from a mode,
    // and it has no notch at its first cancellation (8 Hz).
    let pitch: Vec<f64> = f.iter().map(|&x| bump(x, 3.0, 0.3) + 0.1).collect();
    let front: Vec<f64> = f.iter().map(|&x| bump(x, 11.0, 1.0)).collect();
    let rear: Vec<f64> = f.iter().map(|&x| bump(x, 20.0, 1.0)).collect();
    let modes = [
        mode("body bounce", 1.4),
        mode("body pitch", 1.6),
        mode("front wheel hop", 10.5),
        mode("rear wheel hop", 11.5),
    ];
    let s = spectra_features(&f, &[cg, pitch, front, rear], &modes, &[4.0], &[8.0]);
    assert!((s.band_split_hz - (1.6f64 * 10.5).sqrt()).abs() < 1e-12);
    assert_eq!(s.peak_hz, [1.5, 3.0, 11.0, 20.0]);
    assert_eq!(s.peak_near_mode, [true, false, true, false]);
    assert!(s.notch_depth[0] < 0.02, "{:?}", s.notch_depth);
    assert!(s.notch_depth[1] > NOTCH_DEPTH_MAX, "{:?}", s.notch_depth);
    // A cancellation frequency beyond the spectra has no depth.
    let s = spectra_features(
        &f,
        &[
            vec![1.0; 121],
            vec![1.0; 121],
            vec![1.0; 121],
            vec![1.0; 121],
        ],
        &modes,
        &[40.0],
        &[],
    );
    assert!(s.notch_depth[0].is_nan() && s.notch_depth[1].is_nan());
}
