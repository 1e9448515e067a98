//! International Roughness Index (ASTM E1926): the golden quarter car driven over a profile
//! at 80 km/h, IRI = the average rectified suspension velocity divided by the speed [m/km].
//!
//! Golden car per unit sprung mass: k1 = 653 s⁻² (tyre), k2 = 63.3 s⁻² (spring),
//! c = 6 s⁻¹ (damper), μ = 0.15 (unsprung/sprung mass):
//!
//! ```text
//!   z̈_s = −k2 (z_s − z_u) − c (ż_s − ż_u)
//!   μ z̈_u = k2 (z_s − z_u) + c (ż_s − ż_u) − k1 (z_u − z_r)
//! ```
//!
//! The profile is first smoothed with a 250 mm moving average; the states start at the
//! profile's slope over the first 11 m (the standard's lead-in). Simulated by exact
//! discretisation (first-order hold between profile points).

use crate::lti::{Hold, StateSpace};
use nalgebra::{DMatrix, DVector};

/// Golden-car constants (k1, k2, c, μ).
pub const GOLDEN: (f64, f64, f64, f64) = (653.0, 63.3, 6.0, 0.15);
/// Simulation speed [m/s] (80 km/h).
pub const SPEED: f64 = crate::units::kmh_to_ms(80.0);
/// Moving-average base length [m].
pub const SMOOTHING: f64 = 0.25;
/// Lead-in length for the initial slope [m].
pub const LEAD_IN: f64 = 11.0;

/// The golden car: states (z_s, ż_s, z_u, ż_u), input z_r, output ż_s − ż_u.
pub fn golden_car() -> StateSpace {
    let (k1, k2, c, mu) = GOLDEN;
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 1.0, 0.0, 0.0,
        -k2, -c, k2, c,
        0.0, 0.0, 0.0, 1.0,
        k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu,
    ]);
    StateSpace::new(
        a,
        DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 0.0, k1 / mu]),
        DMatrix::from_row_slice(1, 4, &[0.0, 1.0, 0.0, -1.0]),
        DMatrix::zeros(1, 1),
    )
}

/// 250 mm moving average of a profile sampled every `dx` m (centred; symmetric and
/// narrower at the ends).
pub fn smooth(z: &[f64], dx: f64) -> Vec<f64> {
    let k = ((SMOOTHING / dx).round() as usize).max(1);
    if k <= 1 {
        return z.to_vec();
    }
    let n = z.len();
    let mut cum = vec![0.0; n + 1];
    for i in 0..n {
        cum[i + 1] = cum[i] + z[i];
    }
    (0..n)
        .map(|i| {
            // Symmetric window, narrowed at the ends so a ramp stays a ramp.
            let h = (k / 2).min(i).min(n - 1 - i);
            (cum[i + h + 1] - cum[i - h]) / (2 * h + 1) as f64
        })
        .collect()
}

/// IRI [m/km] of a profile `z` [m] sampled every `dx` [m].
pub fn iri(z: &[f64], dx: f64) -> f64 {
    if z.len() < 3 {
        return f64::NAN;
    }
    let zs = smooth(z, dx);
    let dt = dx / SPEED;
    let d = golden_car().discretise(dt, Hold::First);
    let lead = ((LEAD_IN / dx).round() as usize).min(zs.len() - 1).max(1);
    let slope = (zs[lead] - zs[0]) / (lead as f64 * dx);
    let x0 = DVector::from_vec(vec![zs[0], slope * SPEED, zs[0], slope * SPEED]);
    let y = d
        .select_outputs(&[0])
        .simulate_channels(x0.as_slice(), &zs)
        .swap_remove(0);
    let mean_abs = y.iter().map(|v| v.abs()).sum::<f64>() / y.len() as f64;
    1000.0 * mean_abs / SPEED
}
