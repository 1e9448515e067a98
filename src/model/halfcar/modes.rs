//! Modes of the half car (natural frequencies, damping ratios, mode shapes) and the
//! wheelbase-filtering frequencies of a road input.

use super::HalfCar;
use nalgebra::DMatrix;
use serde::Serialize;

/// A mode of the half car.
#[derive(Clone, Debug, Serialize)]
pub struct HalfCarMode {
    /// Name from the dominant motion.
    pub name: String,
    /// Undamped natural frequency [Hz].
    pub undamped_hz: f64,
    /// Damped natural frequency [Hz].
    pub damped_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Undamped mode shape (z_s [m], θ [rad], z_u1 [m], z_u2 [m]), largest entry 1.
    pub shape: [f64; 4],
}

/// Modes: undamped from M⁻¹K (symmetrised), damped from the eigenvalues of A, matched by
/// frequency. None when a decomposition does not converge within
/// [`crate::lti::MAX_QR_ITERATIONS`] or a number is not finite (absurd parameters).
pub fn modes(car: &HalfCar) -> Option<Vec<HalfCarMode>> {
    let ss = car.state_space();
    let a = &ss.a;
    // −M⁻¹K is the lower-left block; M is diagonal.
    let st = car.statics();
    let m = [
        st.m_s,
        car.p.pitch_inertia,
        car.p.unsprung_mass_front,
        car.p.unsprung_mass_rear,
    ];
    let mut k = DMatrix::zeros(4, 4);
    for i in 0..4 {
        for j in 0..4 {
            k[(i, j)] = -a[(4 + i, j)] * m[i];
        }
    }
    let mut s = DMatrix::zeros(4, 4);
    for i in 0..4 {
        for j in 0..4 {
            s[(i, j)] = 0.5 * (k[(i, j)] + k[(j, i)]) / (m[i] * m[j]).sqrt();
        }
    }
    if !s.iter().all(|v| v.is_finite()) {
        return None;
    }
    let eig = nalgebra::SymmetricEigen::try_new(s, f64::EPSILON, crate::lti::MAX_QR_ITERATIONS)?;
    let mut und: Vec<(f64, [f64; 4])> = (0..4)
        .map(|c| {
            let w2 = eig.eigenvalues[c].max(0.0);
            let mut phi = [0.0; 4];
            for i in 0..4 {
                phi[i] = eig.eigenvectors[(i, c)] / m[i].sqrt();
            }
            // Normalise: z-like entries relative; pitch scaled by the wheelbase for naming.
            let big = phi.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            let sign = if phi
                .iter()
                .cloned()
                .fold(0.0, |acc: f64, v| if v.abs() > acc.abs() { v } else { acc })
                < 0.0
            {
                -1.0
            } else {
                1.0
            };
            for v in &mut phi {
                *v *= sign / big;
            }
            (w2.sqrt() / (2.0 * std::f64::consts::PI), phi)
        })
        .collect();
    und.sort_by(|x, y| x.0.total_cmp(&y.0));
    let damped = crate::lti::try_modes_of(a)?;
    let out: Vec<HalfCarMode> = und
        .iter()
        .enumerate()
        .map(|(i, (f, phi))| {
            let l = car.p.wheelbase;
            let w = [
                phi[0].abs(),
                phi[1].abs() * l / 2.0,
                phi[2].abs(),
                phi[3].abs(),
            ];
            let dom = (0..4).max_by(|x, y| w[*x].total_cmp(&w[*y])).unwrap_or(0);
            let name = [
                "body bounce",
                "body pitch",
                "front wheel hop",
                "rear wheel hop",
            ][dom]
                .to_string();
            let d = damped.get(i);
            HalfCarMode {
                name,
                undamped_hz: *f,
                damped_hz: d.map_or(f64::NAN, |d| d.damped_frequency_hz),
                damping_ratio: d.map_or(f64::NAN, |d| d.damping_ratio),
                shape: *phi,
            }
        })
        .collect();
    let finite =
        |m: &HalfCarMode| m.undamped_hz.is_finite() && m.shape.iter().all(|v| v.is_finite());
    out.iter().all(finite).then_some(out)
}

/// Wheelbase-filtering frequencies up to `f_max` [Hz]: heave input cancels at
/// (2k+1)·V/(2L), pitch input at k·V/L (k ≥ 1).
pub fn wheelbase_filter(speed: f64, wheelbase: f64, f_max: f64) -> (Vec<f64>, Vec<f64>) {
    let base = speed / wheelbase;
    let heave = (0..)
        .map(|k| (2 * k + 1) as f64 * base / 2.0)
        .take_while(|f| *f <= f_max)
        .collect();
    let pitch = (1..)
        .map(|k| k as f64 * base)
        .take_while(|f| *f <= f_max)
        .collect();
    (heave, pitch)
}
