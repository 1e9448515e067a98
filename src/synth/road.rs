//! Road profiles with an ISO 8608 displacement PSD, two tracks with a realistic coherence.
//!
//! Spectral synthesis: z(x) = Σ_k A_k cos(2π n_k x + φ_k), n_k = k/L, with
//! A_k = sqrt(2 Gd(n_k) Δn), Gd(n) = Gd(n0) (n/n0)^(−w) for n ≥ 0.011 cycles/m (the standard's
//! lower limit; held constant below it) and uniformly random phases. The right track shares
//! each component with the left one by the amplitude coherence γ(n):
//!
//! ```text
//!   Z_R(n) = γ(n) Z_L(n) + sqrt(1 − γ(n)²) Z_indep(n),   γ(n) = (1 + (n / 0.12)²)^(−1/2)
//! ```
//!
//! so that the squared coherence of the two tracks is γ², about 0.85 at 0.05 cycles/m, 0.5 at
//! 0.12 and 0.01 at 1 cycle/m — the long waves common to both tracks of a 1.5 m track width,
//! the short ones independent, as measured roads show. The mean of each track is removed.

use super::rng::Rng;
use crate::signal::iso8608::N0;
use num_complex::Complex64;
use realfft::RealFftPlanner;

/// Lowest spatial frequency of the ISO 8608 description [cycles/m].
pub const N_MIN: f64 = 0.011;
/// Spatial frequency where the tracks' coherence has fallen to 1/√2 [cycles/m].
pub const COHERENCE_CORNER: f64 = 0.12;

/// Amplitude coherence of the left and right tracks at `n` cycles/m.
pub fn coherence_amplitude(n: f64) -> f64 {
    1.0 / (1.0 + (n / COHERENCE_CORNER).powi(2)).sqrt()
}

/// Two tracks (left, right) of `n` points at spacing `dx` [m] with Gd(n0) = `gd` [m³] and
/// waviness `w`.
pub fn generate(gd: f64, w: f64, n: usize, dx: f64, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let len = n as f64 * dx;
    let dn = 1.0 / len;
    let mut planner = RealFftPlanner::<f64>::new();
    let ifft = planner.plan_fft_inverse(n);
    let mut left = ifft.make_input_vec();
    let mut right = ifft.make_input_vec();
    let kmax = left.len() - 1;
    for k in 1..kmax {
        let nk = k as f64 * dn;
        let g = gd * (nk.max(N_MIN) / N0).powf(-w);
        let amp = (2.0 * g * dn).sqrt() / 2.0;
        let p1 = 2.0 * std::f64::consts::PI * rng.uniform();
        let p2 = 2.0 * std::f64::consts::PI * rng.uniform();
        let c = coherence_amplitude(nk);
        left[k] = Complex64::from_polar(amp, p1);
        right[k] = Complex64::from_polar(amp, p1) * c
            + Complex64::from_polar(amp, p2) * (1.0 - c * c).sqrt();
    }
    let mut zl = ifft.make_output_vec();
    let mut zr = ifft.make_output_vec();
    // Spectrum built with the plan's own lengths and zero DC/Nyquist: cannot fail.
    let _ = ifft.process(&mut left, &mut zl);
    let _ = ifft.process(&mut right, &mut zr);
    for z in [&mut zl, &mut zr] {
        let m = z.iter().sum::<f64>() / n as f64;
        for v in z.iter_mut() {
            *v -= m;
        }
    }
    (zl, zr)
}
