//! The unit tests of `vdyn::ident::lsq` (src/ident/lsq.rs).

use argmin::core::Jacobian;
use nalgebra::DVector;
use vdyn::ident::lsq::*;
use vdyn::ident::warning::FitWarning;
use vdyn::stats::t_quantile_975;

/// y = p0 · exp(−p1 x) with known noise: a textbook nonlinear fit.
struct Decay {
    x: Vec<f64>,
    y: Vec<f64>,
    sigma: f64,
}
impl Problem for Decay {
    fn names(&self) -> Vec<String> {
        vec!["amplitude".into(), "rate".into()]
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.x
            .iter()
            .zip(&self.y)
            .map(|(x, y)| (y - p[0] * (-p[1] * x).exp()) / self.sigma)
            .collect()
    }
}

#[test]
fn an_estimate_at_its_bound_never_rounds_beyond_it() {
    let d = Decay {
        x: vec![0.0],
        y: vec![1.0],
        sigma: 1.0,
    };
    let b = Bounded {
        prob: &d,
        lo: vec![1e4, -1.0],
        hi: vec![1e8, 1.0],
        deadline: std::time::Instant::now(),
    };
    // Far out on the logistic map q rounds to about ln hi, and its exp to an ulp or two
    // either side of hi (a relaxation fit at its k bound wrote 1.0000000000000018e8).
    for t in [40.0, 1e3, -40.0, -1e3] {
        let p = b.to_p(&[t, t]);
        assert!((1e4..=1e8).contains(&p[0]), "{t}: {}", p[0]);
        assert!((-1.0..=1.0).contains(&p[1]), "{t}: {}", p[1]);
    }
}

#[test]
fn a_fit_past_its_time_cap_ends_in_a_one_line_error_naming_the_data() {
    let x: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = x.iter().map(|x| 2.5 * (-1.3 * x).exp()).collect();
    let d = Decay { x, y, sigma: 1.0 };
    let b = [(1e-3, 1e3), (1e-3, 1e3)];
    let t = std::time::Instant::now();
    let e = solve_within(&d, &[1.0, 0.5], &b, "decay", std::time::Duration::ZERO).unwrap_err();
    assert!(t.elapsed().as_secs_f64() < 1.0);
    assert_eq!(e.exit_code(), 2);
    assert!(
        e.to_string()
            .starts_with("decay: the least-squares fit did not finish within 0 s"),
        "{e}"
    );
    // The same fit with the default cap converges.
    assert!(solve(&d, &[1.0, 0.5], &b, "decay").is_ok());
}

#[test]
fn recovers_noise_free_parameters_exactly() {
    let x: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = x.iter().map(|x| 2.5 * (-1.3 * x).exp()).collect();
    let d = Decay { x, y, sigma: 1.0 };
    let f = solve(&d, &[1.0, 0.5], &[(1e-3, 1e3), (1e-3, 1e3)], "decay").unwrap();
    assert!((f.estimates[0].value / 2.5 - 1.0).abs() < 1e-9);
    assert!((f.estimates[1].value / 1.3 - 1.0).abs() < 1e-9);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
}

#[test]
fn flags_a_non_identifiable_parameter() {
    struct Sum;
    impl Problem for Sum {
        fn names(&self) -> Vec<String> {
            vec!["a".into(), "b".into()]
        }
        fn residuals(&self, p: &[f64]) -> Vec<f64> {
            (0..10)
                .map(|i| p[0] + p[1] - 3.0 + 0.01 * (i as f64 - 4.5))
                .collect()
        }
    }
    let f = solve(&Sum, &[1.0, 1.0], &[(1e-3, 1e3), (1e-3, 1e3)], "sum");
    let w = f.map(|f| f.warnings).unwrap_or_default();
    assert!(
        w.iter().any(|w| matches!(
            w,
            FitWarning::RankDeficient { .. } | FitWarning::IllConditioned { .. }
        )),
        "{w:?}"
    );
}

/// r_i = a·b − 2 + e_i: only the product is determined, so JᵀJ is singular along the
/// curve of minima (rank 1 of 2). Closed-form minimum: a·b = 2 − mean(e), cost
/// ½ Σ (e_i − mean e)².
struct Product;
impl Problem for Product {
    fn names(&self) -> Vec<String> {
        vec!["a".into(), "b".into()]
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        (0..10)
            .map(|i| p[0] * p[1] - 2.0 + 0.01 * (i as f64 - 4.0))
            .collect()
    }
}

fn bounded<'a>(prob: &'a dyn Problem, b: &[(f64, f64)]) -> Bounded<'a> {
    Bounded {
        prob,
        lo: b.iter().map(|x| x.0).collect(),
        hi: b.iter().map(|x| x.1).collect(),
        deadline: std::time::Instant::now() + SOLVE_TIME_CAP,
    }
}

#[test]
fn the_damped_step_converges_where_the_gauss_newton_system_is_singular() {
    let bd = [(-10.0, 10.0), (-10.0, 10.0)];
    let b = bounded(&Product, &bd);
    // At a = b = 0 (θ = 0) the Jacobian of a·b is zero in b's column and a's: every
    // column vanishes, GN has nothing to solve; start beside it on the ridge instead,
    // where JᵀJ = J₀ᵀJ₀ is rank one.
    let th0 = DVector::from_vec(b.to_theta(&[1.0, 1.0]));
    let j = Jacobian::jacobian(&b, &th0).unwrap();
    let jtj = j.transpose() * &j;
    assert!(jtj.determinant().abs() < 1e-12 * jtj.norm_squared());
    let end = levenberg_marquardt(&b, &th0).unwrap();
    assert!(end.converged, "{}", end.why);
    let p = b.to_p(end.theta.as_slice());
    // mean(e) = 0.01·(4.5 − 4) = 0.005; the product to 1e-9 (stopping tolerances 1e-14
    // on the cost, whose curvature along the product is 10 per unit²).
    assert!((p[0] * p[1] - 1.995).abs() < 1e-9, "{p:?}");
    // solve() gets there too (through the damped step if GN fails) and says the split
    // is not identifiable.
    let f = solve(&Product, &[1.0, 1.0], &bd, "product").unwrap();
    assert!((f.values()[0] * f.values()[1] - 1.995).abs() < 1e-9);
    assert!(f.converged);
    assert!(f
        .warnings
        .iter()
        .any(|w| matches!(w, FitWarning::RankDeficient { .. })));
}

#[test]
fn the_damped_step_and_gauss_newton_reach_the_same_minimum() {
    // The decay fit with noise: both minima equal to 1e-9 relative (both stop far
    // below that: GN on a norm change of 1e-12, the damped step on 1e-14 of the cost).
    let x: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, x)| 2.5 * (-1.3 * x).exp() + 0.02 * ((i * 7 % 5) as f64 - 2.0))
        .collect();
    let d = Decay { x, y, sigma: 0.02 };
    let bd = [(1e-3, 1e3), (1e-3, 1e3)];
    let gn = solve(&d, &[1.0, 0.5], &bd, "decay").unwrap();
    let b = bounded(&d, &bd);
    let end = levenberg_marquardt(&b, &DVector::from_vec(b.to_theta(&[1.0, 0.5]))).unwrap();
    assert!(end.converged, "{}", end.why);
    let lm = b.to_p(end.theta.as_slice());
    for (g, l) in gn.values().iter().zip(&lm) {
        assert!((g / l - 1.0).abs() < 1e-9, "{g} {l}");
    }
}

#[test]
fn sandwich_covers_the_mean_of_correlated_noise() {
    // y_t = μ + e_t with AR(1) noise e_t = ρ e_{t−1} + w_t: the least-squares mean has
    // Var = σ_w²/(1−ρ)²/N asymptotically, (1+ρ)/(1−ρ) = 9 times the noise-only s²/N at
    // ρ = 0.8. Over 400 records the sandwich's 95% interval must contain μ about 95% of
    // the time (binomial 2σ band: 92.8-97.2%; allowed 90-99% for the bandwidth's
    // finite-sample bias), the noise-only interval far less often.
    struct Mean(Vec<f64>);
    impl Problem for Mean {
        fn names(&self) -> Vec<String> {
            vec!["mu".into()]
        }
        fn residuals(&self, p: &[f64]) -> Vec<f64> {
            self.0.iter().map(|y| y - p[0]).collect()
        }
    }
    let mut rng = vdyn::synth::rng::Rng::new(7);
    let (mut hac, mut naive) = (0, 0);
    let reps = 400;
    for _ in 0..reps {
        let mut e = 0.0;
        let y: Vec<f64> = (0..1000)
            .map(|_| {
                e = 0.8 * e + rng.normal();
                1.0 + e
            })
            .collect();
        let prob = Mean(y);
        let mu = vdyn::signal::mean(&prob.0);
        let j = jacobian(&prob, &[mu]);
        let r = prob.residuals(&[mu]);
        let sw = sandwich(&j, &r, 1).unwrap();
        let t = t_quantile_975(sw.dof);
        hac += usize::from((mu - 1.0).abs() <= t * sw.covariance[(0, 0)].sqrt());
        let s2 = r.iter().map(|v| v * v).sum::<f64>() / 999.0;
        naive += usize::from((mu - 1.0).abs() <= 1.96 * (s2 / 1000.0).sqrt());
    }
    let (hac, naive) = (hac as f64 / reps as f64, naive as f64 / reps as f64);
    assert!((0.90..=0.99).contains(&hac), "sandwich coverage {hac}");
    assert!(naive < 0.75, "noise-only coverage {naive}");
}
