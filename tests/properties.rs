//! Property tests (random cases, `common::for_cases`): physical bounds, discretisation, and
//! invariances of the identification.

use crate::common::{for_cases, uniform_in};
use nalgebra::{DMatrix, DVector};
use vdyn::lti::{Hold, StateSpace};
use vdyn::model::brush::{exercise_params, forces};

/// |F| ≤ μ Fz for every finite input in the model's domain (2000 cases).
#[test]
fn brush_force_never_exceeds_friction() {
    use std::f64::consts::FRAC_PI_2;
    for_cases(2000, |rng| {
        let (k, a) = (
            uniform_in(rng, -1.0, 5.0),
            uniform_in(rng, -FRAC_PI_2, FRAC_PI_2),
        );
        let fz = uniform_in(rng, 0.0, 20000.0);
        let (cp, mu) = (uniform_in(rng, 1e5, 1e8), uniform_in(rng, 0.1, 2.0));
        let p = vdyn::io::config::BrushParams {
            c_p: cp,
            mu,
            ..exercise_params()
        };
        let f = forces(k, a, fz, &p).unwrap();
        let at = format!("kappa {k}, alpha {a}, fz {fz}, c_p {cp}, mu {mu}");
        assert!(f.fx.hypot(f.fy) <= mu * fz * (1.0 + 1e-12), "{at}");
        assert!(
            f.fx.is_finite() && f.fy.is_finite() && f.mz.is_finite(),
            "{at}"
        );
    });
}

/// ZOH discretisation equals the matrix-exponential solution x(h) = e^{Ah} x0 +
/// ∫ e^{A(h−s)} ds B u for random stable 3-state systems (the integral by the identity
/// A⁻¹(e^{Ah} − I) B u), 200 cases.
#[test]
fn discretisation_matches_the_matrix_exponential() {
    for_cases(200, |rng| {
        let vals: Vec<f64> = (0..9).map(|_| uniform_in(rng, -1.0, 1.0)).collect();
        let bv: Vec<f64> = (0..3).map(|_| uniform_in(rng, -1.0, 1.0)).collect();
        let (h, shift) = (uniform_in(rng, 0.001, 0.5), uniform_in(rng, 0.5, 3.0));
        // A = M − (ρ(M) + shift) I is stable.
        let m = DMatrix::from_row_slice(3, 3, &vals);
        let rho = m
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max);
        let a = &m - DMatrix::identity(3, 3) * (rho + shift);
        let b = DMatrix::from_row_slice(3, 1, &bv);
        let s = StateSpace::new(
            a.clone(),
            b.clone(),
            DMatrix::identity(3, 3),
            DMatrix::zeros(3, 1),
        );
        let d = s.discretise(h, Hold::Zero);
        let e = (&a * h).exp();
        let x0 = DVector::from_vec(vec![0.3, -0.2, 0.1]);
        let u = 0.7;
        let exact =
            &e * &x0 + a.clone().try_inverse().unwrap() * (&e - DMatrix::identity(3, 3)) * &b * u;
        let got = &d.phi * &x0 + &d.gamma1 * u;
        assert!(
            (got - exact).norm() < 1e-10,
            "M {vals:?}, b {bv:?}, h {h}, shift {shift}"
        );
    });
}

fn steady_record(perm_seed: u64) -> vdyn::io::handling::HandlingData {
    use vdyn::synth::rng::Rng;
    let p = vdyn::model::single_track::Params {
        m: 1306.5,
        a: 1.0,
        b: 1.5,
        c1: 1e5,
        c2: 9e4,
        izz: 2000.0,
        is: 17.0,
    };
    let mut rng = Rng::new(3);
    let mut rows = Vec::new();
    for (k, &ay) in [0.5f64, 1.5, 2.5, 3.5, -1.0, -2.0, -3.0].iter().enumerate() {
        let v = (ay.abs() * 40.0f64).sqrt();
        let rr = ay.signum() * 40.0;
        for _ in 0..30 {
            rows.push([
                v,
                ay + 0.02 * rng.normal(),
                v / rr,
                p.steer_ss(rr, ay) + 0.02 * rng.normal(),
                p.beta_ss(rr, ay) + 0.002 * rng.normal(),
                (k + 1) as f64,
            ]);
        }
    }
    // Shuffle the samples (a record sorted differently, time kept uniform).
    let mut prng = Rng::new(perm_seed);
    for i in (1..rows.len()).rev() {
        let j = (prng.next_u64() % (i as u64 + 1)) as usize;
        rows.swap(i, j);
    }
    vdyn::io::handling::HandlingData {
        path: "perm.mat".into(),
        t: (0..rows.len()).map(|i| i as f64 * 0.01).collect(),
        vx: rows.iter().map(|r| r[0]).collect(),
        ay: rows.iter().map(|r| r[1]).collect(),
        r: rows.iter().map(|r| r[2]).collect(),
        delta_s: rows.iter().map(|r| r[3]).collect(),
        beta: Some(rows.iter().map(|r| r[4]).collect()),
        run: Some(rows.iter().map(|r| r[5]).collect()),
        roll: None,
        fs: 100.0,
    }
}

/// The steady-state identification does not depend on the order of the samples (20
/// shuffles).
#[test]
fn cornering_fit_is_invariant_to_sample_order() {
    let case = vdyn::io::config::VehicleCase {
        case: "t".into(),
        wheelbase: 2.5,
        steering_ratio: 17.0,
        front_axle_mass: 783.9,
        rear_axle_mass: 522.6,
    };
    let a = vdyn::ident::cornering::fit(&steady_record(0), &case, Default::default()).unwrap();
    for_cases(20, |rng| {
        let seed = 1 + rng.next_u64() % 999_999;
        let b =
            vdyn::ident::cornering::fit(&steady_record(seed), &case, Default::default()).unwrap();
        assert!(
            (a.free.c1.value / b.free.c1.value - 1.0).abs() < 1e-9,
            "{seed}"
        );
        assert!(
            (a.free.c2.value / b.free.c2.value - 1.0).abs() < 1e-9,
            "{seed}"
        );
        assert!(
            (a.free.c1.ci95[1] / b.free.c1.ci95[1] - 1.0).abs() < 1e-9,
            "{seed}"
        );
    });
}

/// The FRF estimate is invariant to a common time shift of input and output: it depends on
/// the samples, not on where the clock started (20 shifts within ±10⁴ s).
#[test]
fn frf_estimate_is_invariant_to_a_common_time_shift() {
    use vdyn::synth::rng::Rng;
    let mut noise = Rng::new(5);
    let n = 4096;
    let x: Vec<f64> = (0..n).map(|_| noise.normal()).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| 0.5 * x[i] + if i > 2 { 0.3 * x[i - 3] } else { 0.0 })
        .collect();
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let fs_a = vdyn::io::handling::check_time(std::path::Path::new("a"), &t).unwrap();
    let ea = vdyn::signal::Welch::new(fs_a, 512).h1(&x, &y, "a").unwrap();
    for_cases(20, |rng| {
        let t0 = uniform_in(rng, -1e4, 1e4);
        let ts: Vec<f64> = t.iter().map(|v| v + t0).collect();
        let fs_b = vdyn::io::handling::check_time(std::path::Path::new("b"), &ts).unwrap();
        assert!((fs_a / fs_b - 1.0).abs() < 1e-6, "t0 {t0}");
        let eb = vdyn::signal::Welch::new(fs_b, 512).h1(&x, &y, "b").unwrap();
        for k in 0..ea.h.len() {
            assert!((ea.h[k] - eb.h[k]).norm() < 1e-9, "t0 {t0}");
            assert!(
                (ea.f[k] / eb.f[k].max(1e-300) - 1.0).abs() < 1e-6 || ea.f[k] == 0.0,
                "t0 {t0}"
            );
        }
    });
}
