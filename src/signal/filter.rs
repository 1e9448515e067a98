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
