//! The unit tests of `vdyn::signal::iso2631` (src/signal/iso2631.rs).

use vdyn::signal::iso2631::*;

#[test]
fn matches_the_tabulated_wk_factors() {
    // ISO 2631-1:1997 Table 3, Wk factors ×1000 (rounded to three digits in the standard).
    let table = [
        (0.5, 418.0),
        (1.0, 482.0),
        (2.0, 531.0),
        (4.0, 967.0),
        (6.3, 1054.0),
        (8.0, 1036.0),
        (16.0, 768.0),
        (31.5, 405.0),
        (63.0, 186.0),
    ];
    for (f, w) in table {
        let got = 1000.0 * wk_magnitude(f);
        assert!((got / w - 1.0).abs() < 0.02, "{f} Hz: {got} vs {w}");
    }
}

#[test]
fn state_space_realisation_matches_the_transfer_function() {
    let s = wk_system();
    for f in [0.3, 1.0, 5.0, 20.0, 80.0] {
        let h = s.freq_response(f)[(0, 0)].norm();
        assert!((h / wk_magnitude(f) - 1.0).abs() < 1e-9, "{f}");
    }
    // A 6.3 Hz sine of amplitude 1 weighted: RMS = |Wk|/√2.
    let dt = 1e-3;
    let x: Vec<f64> = (0..20_000)
        .map(|i| (2.0 * std::f64::consts::PI * 6.3 * i as f64 * dt).sin())
        .collect();
    let w = weight(&x, dt);
    let tail = &w[10_000..];
    let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
    assert!((rms / (wk_magnitude(6.3) / 2f64.sqrt()) - 1.0).abs() < 2e-3);
}
