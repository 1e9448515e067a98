//! The unit tests of `vdyn::ident::frf_delay` (src/ident/frf_delay.rs).

use num_complex::Complex64;
use vdyn::ident::frf::FrfData;
use vdyn::ident::frf_delay::*;
use vdyn::model::single_track::Params;

/// Noise-free FRFs of the 2-state model of a generic car (not the bundled one's values)
/// times e^{iωd}: the fit returns d and Izz exactly.
#[test]
fn a_pure_delay_on_noise_free_frfs_is_recovered() {
    let base = Params {
        m: 1500.0,
        a: 1.2,
        b: 1.5,
        c1: 9e4,
        c2: 1.1e5,
        izz: 2400.0,
        is: 16.0,
    };
    let u = 25.0;
    let f: Vec<f64> = (1..=60).map(|i| 0.05 * i as f64).collect();
    let dly = 0.03;
    let (h_ay, h_r): (Vec<_>, Vec<_>) = f
        .iter()
        .map(|&f| {
            let (a, r) = base.frequency_response(u, None, f);
            let e = Complex64::from_polar(1.0, 2.0 * std::f64::consts::PI * f * dly);
            (a * e, r * e)
        })
        .unzip();
    let data = FrfData {
        coh_ay: vec![0.99; f.len()],
        coh_r: vec![0.99; f.len()],
        f,
        h_ay,
        h_r,
        segments: 20,
        roll: None,
    };
    let idx: Vec<usize> = (0..data.f.len()).collect();
    let n_eff = 4.0 * idx.len() as f64 / vdyn::signal::HANN_ENBW_BINS;
    let r = fit_one(&data, &idx, base, u, &[2000.0, 0.0], n_eff, "test").unwrap();
    assert!((r.delay_s.value - dly).abs() < 1e-7, "{:?}", r.delay_s);
    assert!((r.fit.values()[0] / 2400.0 - 1.0).abs() < 1e-6);
}
