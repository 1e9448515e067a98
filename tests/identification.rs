//! Honest identification: the uncertainty of C1, C2 propagates into Izz and k, the adequacy
//! checks tell a lag that is not tyre relaxation from one that is, and a solver failure is
//! never a silently returned start.

use crate::common;

use common::*;
use num_complex::Complex64;
use vdyn::ident::frf::{self, Band, FrfData};
use vdyn::ident::lsq::{self, Problem};
use vdyn::ident::warning::FitWarning;
use vdyn::ident::warning::FrfWarning;
use vdyn::model::single_track::{Params, AY, R};
use vdyn::study::{cornering, dynamics, InputFile, Test};

#[test]
fn intervals_of_izz_and_k_widen_when_c1_c2_are_uncertain() {
    let folder = bundled_folder();
    let (vf, cases) = folder.cases(&["loaded".to_string()], false).unwrap();
    let cs = cornering::run(&folder, &vf, &cases[0], Default::default()).unwrap();
    let d = folder.load(&vf, Test::PseudoRandom, "loaded").unwrap();
    let input = InputFile::of(&folder.test_path(Test::PseudoRandom, "loaded")).unwrap();
    let cov = cs.chosen().covariance_c1_c2;
    assert!(cov[0][0] > 0.0 && cov[1][1] > 0.0);
    let run = |c| {
        dynamics::frf_study(
            "loaded",
            cs.params(1.0),
            dynamics::HeldStiffness {
                covariance_c1_c2: c,
                ..dynamics::secant_stiffness(&cs)
            },
            &d,
            vdyn::model::single_track_roll::RollGiven::defaults(cs.params(1.0).m),
            input.clone(),
            Default::default(),
        )
        .unwrap()
    };
    let (exact, uncertain) = (run([[0.0; 2]; 2]), run(cov));
    let w = |i: vdyn::ident::Interval| i.ci95[1] - i.ci95[0];
    // With exact C1, C2 only the relaxation fit's amplitude model form is propagated: the
    // shift of Izz, k when C1, C2 are fitted too.
    let shift = exact.amplitude;
    for (a, b, model_form) in [
        (
            &exact.izz_relaxed_u,
            &uncertain.izz_relaxed_u,
            (shift.izz_ratio - 1.0).abs() * exact.izz_relaxed_u.value,
        ),
        (
            &exact.k_u,
            &uncertain.k_u,
            (shift.k_ratio - 1.0).abs() * exact.k_u.value,
        ),
        (&exact.izz_u, &uncertain.izz_u, 0.0),
    ] {
        assert!(
            (a.propagated_std - model_form).abs() <= 1e-9 * a.value,
            "{}: {} vs {model_form}",
            a.name,
            a.propagated_std
        );
        assert!(b.propagated_std > a.propagated_std, "{}", b.name);
        assert!(
            w(b.default) > w(a.default),
            "{}: {:?} vs {:?}",
            b.name,
            b.default,
            a.default
        );
        assert!(b.default_kind.contains("propagated"));
        // The noise-only interval does not depend on C1, C2's uncertainty.
        assert_eq!(a.noise.ci95, b.noise.ci95);
    }
    // The jackknife over the Welch segments is there for every FRF parameter.
    assert!(uncertain.k_u.resampled.is_some());
    // And over the runs for the steady-state parameters.
    assert!(cs
        .chosen()
        .uncertainty
        .iter()
        .all(|u| u.resampled.is_some()));
}

fn params() -> Params {
    Params {
        m: 1300.0,
        a: 1.0,
        b: 1.5,
        c1: 110_000.0,
        c2: 90_000.0,
        izz: 2100.0,
        is: 17.0,
    }
}

/// FRFs on a 0.05-3 Hz grid from a model response times an extra factor `extra(f)`.
fn frfs(resp: impl Fn(f64) -> (Complex64, Complex64), extra: impl Fn(f64) -> Complex64) -> FrfData {
    let f: Vec<f64> = (1..=60).map(|k| 0.05 * k as f64).collect();
    let (h_ay, h_r): (Vec<_>, Vec<_>) = f
        .iter()
        .map(|&x| {
            let (a, r) = resp(x);
            (a * extra(x), r * extra(x))
        })
        .unzip();
    FrfData {
        coh_ay: vec![0.99; f.len()],
        coh_r: vec![0.99; f.len()],
        f,
        h_ay,
        h_r,
        segments: 20,
        roll: None,
    }
}

#[test]
fn a_second_order_lag_is_not_reported_as_tyre_relaxation_and_true_relaxation_is() {
    let p = params();
    let u = 100.0 / 3.6;
    let relaxed = |f: f64| {
        let h = p.state_space_relaxed(u, 240_000.0).freq_response(f);
        (h[(AY, 0)], h[(R, 0)])
    };
    let rigid = |f: f64| {
        let h = p.state_space(u).freq_response(f);
        (h[(AY, 0)], h[(R, 0)])
    };
    // A roll-like second-order lag at 1.5 Hz, damping 0.7.
    let lag = second_order(1.5, 0.7);
    let one = |_: f64| Complex64::new(1.0, 0.0);
    let mut base = p;
    base.izz = 1.0;
    let band = band();
    let true_relaxation = frf::fit(&frfs(relaxed, one), base, u, band, "relaxed").unwrap();
    assert!(true_relaxation.relaxation_supported);
    assert!(true_relaxation.relaxation_plausible);
    assert!(
        !true_relaxation
            .warnings
            .iter()
            .any(|w| matches!(w, FrfWarning::NotRelaxation { .. })),
        "{:?}",
        true_relaxation.warnings
    );
    assert!((true_relaxation.sigma[0] / (110_000.0 / 240_000.0) - 1.0).abs() < 1e-3);
    let other_lag = frf::fit(&frfs(rigid, lag), base, u, band, "lagged").unwrap();
    assert!(!other_lag.relaxation_supported);
    assert!(!other_lag.relaxation_plausible);
    assert!(
        other_lag
            .warnings
            .iter()
            .any(|w| matches!(w, FrfWarning::NotRelaxation { .. })),
        "{:?}",
        other_lag.warnings
    );
    assert!(!other_lag
        .warnings
        .iter()
        .any(|w| matches!(w, FrfWarning::Remainder { .. })));
    // The model that cannot follow the lag leaves structured residuals and a large χ².
    assert!(other_lag.reduced_chi2[0] > frf::CHI2_TOO_LARGE);
    assert!(other_lag.runs_test_p[0] < frf::RUNS_P_STRUCTURED);
}

/// The FRF band of the synthetic tests: 0.05-3 Hz where the coherence is at least 0.8.
fn band() -> Band {
    Band {
        f_min: 0.05,
        f_max: 3.0,
        coherence: 0.8,
    }
}

/// A second-order lag at `fnat` Hz with damping `z`, as roll or a compliant suspension adds.
fn second_order(fnat: f64, z: f64) -> impl Fn(f64) -> Complex64 {
    move |f| {
        let w = 2.0 * std::f64::consts::PI * fnat;
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
        w * w / (s * s + 2.0 * z * w * s + w * w)
    }
}

#[test]
fn lags_of_another_shape_leave_much_of_the_misfit_and_relaxation_with_a_remainder_is_named() {
    // Noise-free FRFs of the linear model; the weights of coherence 0.99 set the noise level.
    let p = params();
    let u = 100.0 / 3.6;
    let mut base = p;
    base.izz = 1.0;
    let band = band();
    let rigid = |f: f64| {
        let h = p.state_space(u).freq_response(f);
        (h[(AY, 0)], h[(R, 0)])
    };
    let relaxed = |k: f64| {
        move |f: f64| {
            let h = p.state_space_relaxed(u, k).freq_response(f);
            (h[(AY, 0)], h[(R, 0)])
        }
    };
    let one = |_: f64| Complex64::new(1.0, 0.0);
    let not_relaxation = |r: &frf::FrfResult| {
        r.warnings
            .iter()
            .any(|w| matches!(w, FrfWarning::NotRelaxation { .. }))
    };
    // First-order lags of 10-80 ms and second-order lags of 1-8 Hz on the model without
    // relaxation: the best relaxation fit leaves at least 17% of the misfit beyond the noise
    // (over three times the 5% allowed), and none is credited to the tyres. (A 5 ms lag is within the noise
    // of these FRFs: no test can tell it from relaxation.)
    let first = |tau: f64| {
        move |f: f64| 1.0 / (1.0 + Complex64::new(0.0, 2.0 * std::f64::consts::PI * f * tau))
    };
    let mut lags: Vec<(String, FrfData)> = [0.01, 0.02, 0.04, 0.08]
        .iter()
        .map(|&tau| (format!("first-order {tau} s"), frfs(rigid, first(tau))))
        .collect();
    for (fnat, z) in [
        (1.0, 0.7),
        (1.5, 0.7),
        (2.5, 0.7),
        (4.0, 0.7),
        (6.0, 0.5),
        (8.0, 0.3),
    ] {
        lags.push((
            format!("second-order {fnat} Hz"),
            frfs(rigid, second_order(fnat, z)),
        ));
    }
    for (name, d) in &lags {
        let r = frf::fit(d, base, u, band, name).unwrap();
        assert!(!r.relaxation_supported, "{name}");
        // The typed flag the report renders from and the warning say the same.
        assert_eq!(r.not_relaxation, not_relaxation(&r), "{name}");
        // Called not tyre relaxation, or (the slowest lags, where relaxation cannot improve
        // the fit at all) not a significant improvement.
        assert!(
            not_relaxation(&r) || r.f_test_p >= 0.05,
            "{name}: {:?}",
            r.warnings
        );
        // The damped solver finds the relaxation fit's minimum where Gauss-Newton stopped
        // short: the 1 Hz second-order lag leaves 7.2% (above 15% with Gauss-Newton alone),
        // still above the share tyre relaxation may leave.
        assert!(
            r.lag_share_left > 1.4 * frf::LAG_SHARE_MAX,
            "{name}: {}",
            r.lag_share_left
        );
    }
    // Pure tyre relaxation: explained to rounding, no remainder.
    for k in [1.2e5, 2.4e5, 5.0e5] {
        let r = frf::fit(&frfs(relaxed(k), one), base, u, band, "relaxed").unwrap();
        assert!(r.relaxation_supported && !r.remainder, "k {k}");
        assert!(r.lag_share_left < 1e-6, "k {k}: {}", r.lag_share_left);
    }
    // Relaxation with a small further lag (30 Hz): credited to the tyres with the structured
    // remainder named, not called "not tyre relaxation".
    let r = frf::fit(
        &frfs(relaxed(2.4e5), second_order(30.0, 0.7)),
        base,
        u,
        band,
        "remainder",
    )
    .unwrap();
    assert!(r.relaxation_supported && r.remainder, "{:?}", r.warnings);
    assert!(r.reduced_chi2[1] > frf::CHI2_TOO_LARGE && r.runs_test_p[1] < frf::RUNS_P_STRUCTURED);
    assert!(r.lag_share_left <= frf::LAG_SHARE_MAX);
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, FrfWarning::Remainder { .. })));
    assert!(!not_relaxation(&r));
    assert!(!r.not_relaxation);
}

/// Residuals that do not depend on the parameters: a singular problem.
struct Flat;
impl Problem for Flat {
    fn names(&self) -> Vec<String> {
        vec!["x".into()]
    }
    fn residuals(&self, _p: &[f64]) -> Vec<f64> {
        vec![1.0, -2.0, 0.5]
    }
}

/// r = p − 1: near zero the finite-difference step must not collapse.
struct Offset;
impl Problem for Offset {
    fn names(&self) -> Vec<String> {
        vec!["offset".into()]
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        vec![p[0] - 1e-3, p[0] - 2e-3, p[0]]
    }
}

#[test]
fn a_failed_solve_is_a_warning_never_a_silent_start() {
    let r = lsq::solve(&Flat, &[3.0], &[(1.0, 10.0)], "flat").unwrap();
    assert!(!r.converged);
    assert!(
        matches!(r.warnings[0], FitWarning::SolverFailed { .. })
            && r.warnings[0].to_string().contains("starting point"),
        "{:?}",
        r.warnings
    );
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, FitWarning::RankDeficient { .. })));
    // A parameter at zero still gets a Jacobian.
    let j = lsq::jacobian(&Offset, &[0.0]);
    assert!((j[(0, 0)] - 1.0).abs() < 1e-6, "{j}");
    let fit = lsq::solve(&Offset, &[0.05], &[(-0.1, 0.1)], "offset").unwrap();
    assert!(fit.converged);
    assert!((fit.values()[0] - 1e-3).abs() < 1e-9);
}
