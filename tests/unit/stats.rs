//! The unit tests of `vdyn::stats` (src/stats.rs).

#[test]
fn binomial_tail_against_the_closed_form() {
    // P(X ≤ 18 | 20, 0.95) = 1 − P(19) − P(20) = 1 − 20·0.95¹⁹·0.05 − 0.95²⁰.
    let exact = 1.0 - 20.0 * 0.95f64.powi(19) * 0.05 - 0.95f64.powi(20);
    assert!((binomial_cdf(18, 20, 0.95) - exact).abs() < 1e-9);
    assert!((binomial_cdf(20, 20, 0.95) - 1.0).abs() < 1e-12);
}
use statrs::distribution::ContinuousCDF;
use vdyn::stats::*;

#[test]
fn student_t_matches_table() {
    // Standard table values of t_{0.975}.
    for (dof, t) in [
        (1, 12.7062),
        (2, 4.3027),
        (5, 2.5706),
        (10, 2.2281),
        (30, 2.0423),
        (120, 1.9799),
    ] {
        let q = t_quantile_975(dof);
        assert!((q / t - 1.0).abs() < 5e-5, "dof {dof}: {q} vs {t}");
    }
}

#[test]
fn runs_test_tells_structure_from_alternation() {
    // Long stretches of one sign: far too few runs.
    let blocks: Vec<f64> = (0..100)
        .map(|i| if (i / 25) % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    assert!(runs_test_p(&blocks) < 1e-6);
    // A pseudo-random sign sequence: no evidence of structure.
    let mut r = vdyn::synth::rng::Rng::new(3);
    let noise: Vec<f64> = (0..200).map(|_| r.normal()).collect();
    assert!(runs_test_p(&noise) > 0.01);
    // The closed form for 10 alternating signs: 10 runs, n1 = n2 = 5, mean 6, var 20/9.
    let alt: Vec<f64> = (0..10)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let z: f64 = (10.0 - 6.0) / (20.0f64 / 9.0).sqrt();
    let want = 2.0 * statrs::distribution::Normal::new(0.0, 1.0).unwrap().sf(z);
    assert!((runs_test_p(&alt) - want).abs() < 1e-12);
}

#[test]
fn f_distribution_matches_table() {
    // F_{0.95}(2, 10) = 4.1028, F_{0.99}(1, 20) = 8.0960.
    assert!((f_test_p(4.1028, 2, 10) - 0.05).abs() < 1e-4);
    assert!((f_test_p(8.0960, 1, 20) - 0.01).abs() < 1e-4);
}
