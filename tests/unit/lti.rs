//! The unit tests of `vdyn::lti` (src/lti/mod.rs).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use vdyn::lti::*;

#[test]
fn eigenvalues_of_absurd_matrices_end_instead_of_spinning() {
    // A mass-spring of m = 1 kg, k = 4 N/m: λ = ±2i, one mode of 2/(2π) Hz.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]);
    let m = try_modes_of(&a).unwrap();
    assert_eq!(m.len(), 1);
    assert!((m[0].natural_frequency_hz - 1.0 / std::f64::consts::PI).abs() < 1e-12);
    // Not finite: no modes, at once.
    let inf = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, f64::INFINITY, 0.0]);
    assert!(try_modes_of(&inf).is_none());
    // Magnitudes near f64::MAX (what a corner mass of 1.7e308 kg gives): the capped QR
    // iteration ends within a second, converged or not.
    let t = std::time::Instant::now();
    let mut big = DMatrix::from_element(8, 8, 1.7e308);
    for i in 0..8 {
        big[(i, (i + 3) % 8)] = -1e-300;
    }
    let _ = try_modes_of(&big);
    assert!(t.elapsed().as_secs_f64() < 1.0);
}

/// Mass-spring-damper m x'' + c x' + k x = F; states (x, x'), output x.
fn msd(m: f64, c: f64, k: f64) -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
}

#[test]
fn msd_frequency_response_matches_closed_form() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let s = msd(m, c, k);
    for &f in &[0.0, 0.3, 0.8, 1.5, 10.0] {
        let w = 2.0 * std::f64::consts::PI * f;
        let h = 1.0 / Complex64::new(k - m * w * w, c * w);
        let got = s.freq_response(f)[(0, 0)];
        assert!((got - h).norm() < 1e-12 * h.norm(), "f={f}");
        let phase = -(c * w).atan2(k - m * w * w);
        assert!((got.arg() - phase).abs() < 1e-12);
    }
}

#[test]
fn msd_modes_match_closed_form() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let modes = msd(m, c, k).modes();
    assert_eq!(modes.len(), 1);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let md = &modes[0];
    assert!((md.natural_frequency_hz - wn / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
    assert!((md.damping_ratio - zeta).abs() < 1e-12);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    assert!((md.damped_frequency_hz - wd / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
}

#[test]
fn step_response_matches_closed_form() {
    let (m, c, k) = (1.0, 0.4, 4.0);
    let s = msd(m, c, k);
    let h = 0.01;
    let d = s.discretise(h, Hold::Zero);
    let u = vec![vec![1.0]; 1001];
    let y = d.simulate(&DVector::zeros(2), &u).output(0);
    let wn: f64 = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    let wd = wn * (1.0 - z * z).sqrt();
    for (i, yi) in y.iter().enumerate() {
        let t = i as f64 * h;
        let exact =
            (1.0 - (-z * wn * t).exp() * ((wd * t).cos() + z * wn / wd * (wd * t).sin())) / k;
        assert!((yi - exact).abs() < 1e-12, "t={t}: {yi} vs {exact}");
    }
    let g = s.dc_gain().unwrap();
    assert!((g[(0, 0)] - 1.0 / k).abs() < 1e-14);
}

#[test]
fn fast_kernels_equal_the_general_simulation() {
    for (n, m) in [(8usize, 3usize), (2, 1), (3, 2)] {
        let a = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                -1.0 - i as f64
            } else {
                0.1 * (i as f64 - j as f64)
            }
        });
        let b = DMatrix::from_fn(n, m, |i, j| 0.3 + 0.1 * (i + j) as f64);
        let c = DMatrix::from_fn(5, n, |i, j| ((i * n + j) as f64).sin());
        let d = DMatrix::from_fn(5, m, |i, j| 0.01 * (i + j) as f64);
        let sys = StateSpace::new(a, b, c, d).discretise(0.01, Hold::First);
        let u: Vec<Vec<f64>> = (0..300)
            .map(|k| (0..m).map(|j| (0.05 * k as f64 + j as f64).cos()).collect())
            .collect();
        let flat_u: Vec<f64> = u.iter().flatten().copied().collect();
        let x0: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        let reference = sys.simulate(&DVector::from_vec(x0.clone()), &u);
        let flat = sys.simulate_flat(&x0, &flat_u);
        let chans = sys.simulate_channels(&x0, &flat_u);
        let mut block = Block::new();
        // Run twice into the same block: the second run reuses its storage.
        sys.simulate_block(&x0, &flat_u, &mut block);
        sys.simulate_block(&x0, &flat_u, &mut block);
        for k in 0..300 {
            for o in 0..5 {
                assert!((reference.y[k][o] - flat[k * 5 + o]).abs() < 1e-12);
                assert!((reference.y[k][o] - chans[o][k]).abs() < 1e-12);
                assert!((reference.y[k][o] - block.ch(o)[k]).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn foh_is_exact_for_a_ramp() {
    // Ramp input u = t into an integrator chain x'' = u: x = t³/6.
    let s = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    );
    let h = 0.1;
    let d = s.discretise(h, Hold::First);
    let u: Vec<Vec<f64>> = (0..51).map(|i| vec![i as f64 * h]).collect();
    let y = d.simulate(&DVector::zeros(2), &u).output(0);
    for (i, yi) in y.iter().enumerate() {
        let t = i as f64 * h;
        assert!((yi - t.powi(3) / 6.0).abs() < 1e-12, "t={t}");
    }
}

#[test]
fn foh_matches_fine_step_integration_for_a_smooth_input() {
    let s = msd(1.5, 0.7, 30.0);
    let h = 0.02;
    let d = s.discretise(h, Hold::First);
    // Piecewise-linear interpolation of sin(3t) at the samples is what FOH assumes;
    // integrate that interpolant with RK4 at h/200 as the reference.
    let n = 200;
    let u: Vec<Vec<f64>> = (0..=n).map(|i| vec![(3.0 * i as f64 * h).sin()]).collect();
    let y = d.simulate(&DVector::zeros(2), &u).output(0);
    let sub = 200;
    let hf = h / sub as f64;
    let uu = u.clone();
    let interp = move |t: f64| {
        let k = ((t / h).floor() as usize).min(n - 1);
        let f = t / h - k as f64;
        uu[k][0] * (1.0 - f) + uu[k + 1][0] * f
    };
    let xs = rk4(
        |t, x| vec![x[1], (interp(t) - 0.7 * x[1] - 30.0 * x[0]) / 1.5],
        &[0.0, 0.0],
        hf,
        n * sub,
    );
    for k in 0..=n {
        assert!((y[k] - xs[k * sub][0]).abs() < 1e-9, "k={k}");
    }
}
