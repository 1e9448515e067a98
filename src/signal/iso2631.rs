//! ISO 2631-1 frequency weighting Wk (vertical whole-body vibration, seated or standing).
//!
//! The weighting is the product of four filters (ISO 2631-1:1997, Annex A), with ω = 2πf:
//!
//! ```text
//!   band limiting   H_h = s² / (s² + ω1 s/Q1 + ω1²)          f1 = 0.4 Hz, Q1 = 1/√2
//!                   H_l = ω2² / (s² + ω2 s/Q2 + ω2²)          f2 = 100 Hz, Q2 = 1/√2
//!   a-v transition  H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)   f3 = f4 = 12.5 Hz, Q4 = 0.63
//!   upward step     H_s = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)   (gain (f5/f6)² → 1)
//!                                                        f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91
//! ```
//!
//! realised as one 8th-order state-space system, so a time signal is weighted by exact
//! discretisation and its weighted RMS a_w follows.

use crate::lti::{Hold, StateSpace};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Numerator and denominator (highest power first) of the 2nd-order sections.
fn sections() -> Vec<([f64; 3], [f64; 3])> {
    let w = |f: f64| 2.0 * std::f64::consts::PI * f;
    let q1 = std::f64::consts::FRAC_1_SQRT_2;
    let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
    let (q4, q5, q6) = (0.63, 0.91, 0.91);
    vec![
        ([1.0, 0.0, 0.0], [1.0, w1 / q1, w1 * w1]),
        ([0.0, 0.0, w2 * w2], [1.0, w2 / q1, w2 * w2]),
        // (1 + s/ω3) / (1 + s/(Q4ω4) + s²/ω4²) = (ω4²/ω3)(s + ω3) / (s² + ω4 s/Q4 + ω4²)
        ([0.0, w4 * w4 / w3, w4 * w4], [1.0, w4 / q4, w4 * w4]),
        ([1.0, w5 / q5, w5 * w5], [1.0, w6 / q6, w6 * w6]),
    ]
}

/// |Wk| at frequency `f` [Hz].
pub fn wk_magnitude(f: f64) -> f64 {
    let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
    let mut h = Complex64::new(1.0, 0.0);
    for (n, d) in sections() {
        h *= (n[0] * s * s + n[1] * s + n[2]) / (d[0] * s * s + d[1] * s + d[2]);
    }
    h.norm()
}

/// Controllable canonical form of one section.
fn section_ss(n: [f64; 3], d: [f64; 3]) -> StateSpace {
    // H = (n0 s² + n1 s + n2)/(s² + d1 s + d2) = n0 + ((n1 − n0 d1) s + (n2 − n0 d2))/(…)
    let (d1, d2) = (d[1] / d[0], d[2] / d[0]);
    let (n0, n1, n2) = (n[0] / d[0], n[1] / d[0], n[2] / d[0]);
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -d2, -d1]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[n2 - n0 * d2, n1 - n0 * d1]),
        DMatrix::from_row_slice(1, 1, &[n0]),
    )
}

/// Series connection y = H2(H1(u)).
fn series(s1: &StateSpace, s2: &StateSpace) -> StateSpace {
    let (n1, n2) = (s1.n_states(), s2.n_states());
    let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
    a.view_mut((0, 0), (n1, n1)).copy_from(&s1.a);
    a.view_mut((n1, n1), (n2, n2)).copy_from(&s2.a);
    a.view_mut((n1, 0), (n2, n1)).copy_from(&(&s2.b * &s1.c));
    let mut b = DMatrix::zeros(n1 + n2, 1);
    b.view_mut((0, 0), (n1, 1)).copy_from(&s1.b);
    b.view_mut((n1, 0), (n2, 1)).copy_from(&(&s2.b * &s1.d));
    let mut c = DMatrix::zeros(1, n1 + n2);
    c.view_mut((0, 0), (1, n1)).copy_from(&(&s2.d * &s1.c));
    c.view_mut((0, n1), (1, n2)).copy_from(&s2.c);
    StateSpace::new(a, b, c, &s2.d * &s1.d)
}

/// The Wk weighting as one state-space system.
pub fn wk_system() -> StateSpace {
    let secs = sections();
    let mut sys = section_ss(secs[0].0, secs[0].1);
    for (n, d) in secs.iter().skip(1) {
        sys = series(&sys, &section_ss(*n, *d));
    }
    sys
}

/// Wk-weighted signal of an acceleration sampled every `dt` s.
pub fn weight(acc: &[f64], dt: f64) -> Vec<f64> {
    let d = wk_system().discretise(dt, Hold::First);
    d.simulate_channels(&[0.0; 8], acc).swap_remove(0)
}

/// Weighted RMS a_w [m/s²].
pub fn weighted_rms(acc: &[f64], dt: f64) -> f64 {
    let w = weight(acc, dt);
    (w.iter().map(|v| v * v).sum::<f64>() / w.len().max(1) as f64).sqrt()
}
