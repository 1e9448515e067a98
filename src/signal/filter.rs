//! Causal low-pass prefiltering (the prefilter of the time-domain fits).
//!
//! A second-order Butterworth section by the bilinear transform with prewarping,
//!
//! ```text
//!   H(z) = K² (1 + z⁻¹)² / [(1 + √2 K + K²) + 2(K² − 1) z⁻¹ + (1 − √2 K + K²) z⁻²],
//!   K = tan(π f_c / f_s),   |H(f)|² = 1 / (1 + (tan(π f/f_s) / K)⁴)
//! ```
//!
//! −3 dB at f_c and falling at 40 dB/decade, started at rest. Deliberately causal and
//! started at rest rather than zero-phase: a linear time-invariant filter started at rest
//! commutes with a linear system started at rest, so filtering the input and the outputs of
//! a test alike leaves their relation exactly unchanged (a forward-backward pass on a
//! finite record does not: its backward start breaks the commutation at the record's end).
//! The phase lag it adds is the same on both sides and so cancels in the fit.

/// Low-pass of `x` sampled at `fs` [Hz] with cut-off `fc` [Hz], started at rest
/// (0 < fc < fs/2; otherwise `x` is returned unchanged).
pub fn lowpass(x: &[f64], fc: f64, fs: f64) -> Vec<f64> {
    if x.is_empty() || !(fc > 0.0 && fc < 0.5 * fs) {
        return x.to_vec();
    }
    let k = (std::f64::consts::PI * fc / fs).tan();
    let norm = 1.0 + std::f64::consts::SQRT_2 * k + k * k;
    let b = [k * k / norm, 2.0 * k * k / norm, k * k / norm];
    let a = [
        2.0 * (k * k - 1.0) / norm,
        (1.0 - std::f64::consts::SQRT_2 * k + k * k) / norm,
    ];
    // Direct form II transposed.
    let (mut z1, mut z2) = (0.0, 0.0);
    x.iter()
        .map(|&xi| {
            let y = b[0] * xi + z1;
            z1 = b[1] * xi - a[0] * y + z2;
            z2 = b[2] * xi - a[1] * y;
            y
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_magnitude_at_and_around_the_cut_off() {
        let fs = 100.0;
        let c = lowpass(&vec![3.5; 2000], 5.0, fs);
        assert!((c[1999] - 3.5).abs() < 1e-12, "unit DC gain");
        let sine = |f: f64| -> Vec<f64> {
            (0..4000)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
                .collect()
        };
        // Amplitude from the RMS over whole periods, after the start-up transient.
        let amp =
            |y: &[f64]| (2.0 * y[1000..3000].iter().map(|v| v * v).sum::<f64>() / 2000.0).sqrt();
        let warp = |f: f64| (std::f64::consts::PI * f / fs).tan();
        for f in [0.5, 5.0, 20.0] {
            let want = (1.0 / (1.0 + (warp(f) / warp(5.0)).powi(4))).sqrt();
            let got = amp(&lowpass(&sine(f), 5.0, fs));
            assert!((got - want).abs() < 2e-3, "{f} Hz: {got} vs {want}");
        }
    }

    #[test]
    fn commutes_with_a_linear_system_started_at_rest() {
        // y = h * x for a first-order system h; filtering the output equals the system's
        // response to the filtered input, to rounding.
        let system = |x: &[f64]| {
            let mut s = 0.0;
            x.iter()
                .map(|v| {
                    s = 0.9 * s + 0.1 * v;
                    s
                })
                .collect::<Vec<f64>>()
        };
        let x: Vec<f64> = (0..500)
            .map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0 + 0.3)
            .collect();
        let a = lowpass(&system(&x), 5.0, 100.0);
        let b = system(&lowpass(&x, 5.0, 100.0));
        let err = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(err < 1e-12, "{err}");
    }
}
