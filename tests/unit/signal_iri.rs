//! The unit tests of `vdyn::signal::iri` (src/signal/iri.rs).

use vdyn::signal::iri::*;
use vdyn::signal::iso8608::N0;
use vdyn::synth::{rng::Rng, road};

#[test]
fn flat_and_constant_slope_roads_have_zero_iri() {
    assert!(iri(&vec![0.0; 2000], 0.05).abs() < 1e-12);
    let ramp: Vec<f64> = (0..2000).map(|i| 0.01 * i as f64 * 0.05).collect();
    assert!(iri(&ramp, 0.05).abs() < 1e-6);
}

#[test]
fn iri_of_a_random_road_matches_the_frequency_domain_prediction() {
    // For a Gaussian profile E|v| = sqrt(2/π) σ_v with σ_v² = ∫ |H_v(nV)|² |MA(n)|² G(n) dn.
    let gd = 256e-6;
    let dx = 0.05;
    let n = 200_000; // 10 km
    let mut rng = Rng::new(4);
    let (zl, _) = road::generate(gd, 2.0, n, dx, &mut rng);
    let got = iri(&zl, dx);
    let s = golden_car();
    let len = n as f64 * dx;
    let mut var = 0.0;
    for k in 1..n / 2 {
        let nk = k as f64 / len;
        let g = gd * (nk.max(road::N_MIN) / N0).powi(-2);
        let h = s.freq_response(nk * SPEED)[(0, 0)].norm();
        let x = std::f64::consts::PI * nk * SMOOTHING;
        let ma = if x > 0.0 { x.sin() / x } else { 1.0 };
        var += h * h * ma * ma * g / len;
    }
    let want = 1000.0 * (2.0 / std::f64::consts::PI).sqrt() * var.sqrt() / SPEED;
    assert!((got / want - 1.0).abs() < 0.05, "IRI {got} vs {want}");
}
