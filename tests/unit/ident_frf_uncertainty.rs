//! The unit tests of `vdyn::ident::frf_uncertainty` (src/ident/frf_uncertainty.rs).

use vdyn::ident::frf_uncertainty::*;

#[test]
fn the_joint_keeps_the_propagated_covariance_and_refuses_a_broken_matrix() {
    // One fitted parameter θ with dθ/dC = (2, −1), own variance 9, Σ_C = [[4, 1], [1, 9]]:
    // cov(θ, C) = gΣ = (7, −7), var θ = 9 + gΣgᵀ = 9 + 21 = 30 (closed form).
    let cov = joint_covariance([[4.0, 1.0], [1.0, 9.0]], &[[2.0, -1.0]], &[vec![9.0]]);
    assert_eq!(cov[2][0], 7.0);
    assert_eq!(cov[0][2], 7.0);
    assert_eq!(cov[2][1], -7.0);
    assert_eq!(cov[2][2], 30.0);
    // Widening θ's standard deviation by 1.1 keeps its covariances with C.
    let j = Joint::from_covariance(
        &["c1_n_per_rad", "c2_n_per_rad", "izz_kgm2"],
        &cov,
        &[1.0, 1.0, 1.1],
    );
    let back = j.covariance();
    assert!((back[2][0] - 7.0).abs() < 1e-12 && (back[2][1] + 7.0).abs() < 1e-12);
    assert!((back[2][2] - 1.21 * 30.0).abs() < 1e-9);
    let allowed = ["c1_n_per_rad", "c2_n_per_rad", "izz_kgm2"];
    assert_eq!(j.problem(&allowed), None);
    let mut asym = j.clone();
    asym.correlation[0][2] += 0.1;
    assert!(asym.problem(&allowed).unwrap().contains("symmetric"));
    // |ρ| ≤ 1 everywhere, but not positive semi-definite: C1 ≈ C2 ≈ θ yet C1 ≈ −θ.
    let mut indefinite = j.clone();
    indefinite.correlation = vec![
        vec![1.0, 0.9, -0.9],
        vec![0.9, 1.0, 0.9],
        vec![-0.9, 0.9, 1.0],
    ];
    assert!(indefinite
        .problem(&allowed)
        .unwrap()
        .contains("semi-definite"));
    assert!(j.problem(&allowed[..2]).unwrap().contains("izz_kgm2"));
}
