//! ISO 8608 road roughness classes.
//!
//! The standard describes a road track's displacement PSD as Gd(n) = Gd(n0) · (n/n0)^(−w)
//! with n0 = 0.1 cycles/m and waviness w = 2, and classes it by Gd(n0) in 1e-6 m³:
//! A < 32, B 32-128, C 128-512, D 512-2048, E 2048-8192, F 8192-32768, G 32768-131072,
//! H above; the class means are 16, 64, 256, ... (geometric centres of the bands, ×4 per
//! class).

use serde::Serialize;

/// Reference spatial frequency n0 [cycles/m].
pub const N0: f64 = 0.1;
/// Class letters in order.
pub const CLASSES: [char; 8] = ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'];

/// Upper bound of class `i` (A = 0) of Gd(n0) [m³]; H has none.
pub fn upper_bound(i: usize) -> f64 {
    32e-6 * 4f64.powi(i as i32)
}

/// Class mean Gd(n0) [m³] of class `i` (A = 0): 16e-6 · 4^i.
pub fn class_mean(i: usize) -> f64 {
    16e-6 * 4f64.powi(i as i32)
}

/// Index of a class letter.
pub fn class_index(c: char) -> Option<usize> {
    CLASSES.iter().position(|&x| x == c.to_ascii_uppercase())
}

/// Class of a road with Gd(n0) = `gd` [m³].
pub fn classify(gd: f64) -> char {
    for (i, &c) in CLASSES.iter().enumerate().take(7) {
        if gd < upper_bound(i) {
            return c;
        }
    }
    'H'
}

/// Estimate of Gd(n0) from a displacement PSD with the waviness fixed at `w`: the geometric
/// mean over the band of p(n) · (n/n0)^w, i.e. the least-squares intercept on log-log axes
/// with the slope held at −w.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Classification {
    /// Gd(n0) [m³].
    pub gd_n0: f64,
    /// ISO 8608 class.
    pub class: char,
    /// Band used [cycles/m].
    pub band: (f64, f64),
    /// Bins used.
    pub bins: usize,
}

/// Fits Gd(n0) with slope −w over [lo, hi] and classifies it.
pub fn estimate(f: &[f64], p: &[f64], lo: f64, hi: f64, w: f64) -> Option<Classification> {
    let logs: Vec<f64> = f
        .iter()
        .zip(p)
        .filter(|(n, g)| **n >= lo && **n <= hi && **g > 0.0)
        .map(|(n, g)| (g * (n / N0).powf(w)).ln())
        .collect();
    if logs.is_empty() {
        return None;
    }
    let gd = (logs.iter().sum::<f64>() / logs.len() as f64).exp();
    Some(Classification {
        gd_n0: gd,
        class: classify(gd),
        band: (lo, hi),
        bins: logs.len(),
    })
}
