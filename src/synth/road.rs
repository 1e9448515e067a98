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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{iso8608, Welch};

    #[test]
    fn generated_roads_are_classified_right_for_classes_a_to_e() {
        for (i, c) in ['A', 'B', 'C', 'D', 'E'].iter().enumerate() {
            let gd = iso8608::class_mean(i);
            let mut rng = Rng::new(100 + i as u64);
            let (zl, zr) = generate(gd, 2.0, 12000, 0.05, &mut rng);
            for z in [&zl, &zr] {
                let (f, p) = Welch::new(20.0, 2048).psd(z, "road").unwrap();
                let cl = iso8608::estimate(&f, &p, 0.02, 2.83, 2.0).unwrap();
                assert_eq!(cl.class, *c, "Gd {} vs {}", cl.gd_n0, gd);
                // Estimate within 25% of the target (a class spans a factor of 4).
                assert!((cl.gd_n0 / gd - 1.0).abs() < 0.25, "{} vs {gd}", cl.gd_n0);
            }
        }
    }

    #[test]
    fn track_coherence_follows_the_model() {
        let mut rng = Rng::new(9);
        let (zl, zr) = generate(64e-6, 2.0, 100_000, 0.05, &mut rng);
        let est = Welch::new(20.0, 1024).h1(&zl, &zr, "road").unwrap();
        // Averaged over bands: a single bin's estimate from ~195 segments scatters by ~0.05.
        for (lo, hi) in [(0.03, 0.1), (0.1, 0.25), (0.25, 0.6), (0.6, 2.0)] {
            let (mut got, mut model, mut n) = (0.0, 0.0, 0.0);
            for (f, c) in est.f.iter().zip(&est.coherence) {
                if *f >= lo && *f < hi {
                    got += c;
                    model += coherence_amplitude(*f).powi(2);
                    n += 1.0;
                }
            }
            let (got, model) = (got / n, model / n);
            assert!((got - model).abs() < 0.05, "{lo}-{hi}: {got} vs {model}");
        }
    }
}
