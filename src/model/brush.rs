//! The brush tyre model for combined slip (exercise part 3; Pacejka, *Tyre and Vehicle
//! Dynamics*, ch. 3, with the theoretical-slip formulation of the course sheets).
//!
//! **Contact half-length** (empirical relation of the course sheets, VD sheets p. 181), with
//! vertical deflection ρ = Fz/c_z:
//!
//! ```text
//!   a = 0.35 · r_f · (ρ/r_f + 2.25 · √(ρ/r_f))          (× contact_scale, 1 by default)
//! ```
//!
//! **Slips.** Longitudinal slip κ = −V_sx/V_x (κ > 0 driving, κ = −1 a locked wheel),
//! side-slip angle α (α > 0 gives Fy > 0 in this module's convention). Theoretical slips
//!
//! ```text
//!   σx = κ/(1+κ),   σy = tan α/(1+κ),   σ = √(σx² + σy²)
//! ```
//!
//! computed as σx = κ cos α / d, σy = sin α / d with d = (1+κ) cos α, so that the limits
//! d → 0 (wheel lock, α = ±90°) keep their direction.
//!
//! **Forces.** Parabolic pressure and a tread stiffness c_p per unit length give the
//! composite parameter θ = 2 c_p a² / (3 μ Fz). With λ = 1 − θσ (the adhesion fraction of
//! the contact length), the resultant force acts along the theoretical slip vector:
//!
//! ```text
//!   θσ < 1:  F = μ Fz (1 − λ³) = μ Fz (3θσ − 3(θσ)² + (θσ)³)
//!   θσ ≥ 1:  F = μ Fz                                          (full sliding)
//!   Fx = F σx/σ,   Fy = F σy/σ
//!   Mz = −t Fy,    t = a λ³ (1 − λ) / (1 − λ³)   (pneumatic trail; 0 in full sliding)
//! ```
//!
//! so that at small slip Fx = C σx, Fy = C σy with the slip stiffness C = 2 c_p a² (equal
//! longitudinally and laterally), the initial trail is a/3, and |F| ≤ μ Fz always. The
//! aligning moment keeps only the pneumatic-trail term (the Fx·lateral-deflection term of
//! the full combined-slip brush model is neglected, as in the course).
//!
//! **Wheel lock** (κ = −1 exactly): 1 + κ = 0 makes σx, σy infinite; the model is taken at its
//! limit: full sliding with the force along the sliding velocity, whose direction is
//! (κ cos α, sin α) = (−cos α, sin α), so Fx = −μ Fz cos α, Fy = μ Fz sin α, and Mz = 0 (no
//! adhesion region, no trail). The values as κ → −1 tend to these.
//!
//! **α = ±90°**: the wheel slides sideways, σy is infinite whatever κ: Fx = 0, Fy = ±μ Fz,
//! Mz = 0. Is that realistic? No: at α = 90° the forward velocity V_x = V cos α is zero, so
//! κ (relative to V_x) loses its meaning; a real wheel spinning or braked while sliding
//! sideways has a circumferential sliding velocity Ω r_e that does give a longitudinal force,
//! the friction coefficient falls with the high sliding speed, and tread and carcass
//! deformation at such slip are far from the brush's straight bristles. The model only shows
//! the limit "everything slides sideways".
//!
//! **Fz = 0** gives zero forces and moment (no contact). Non-finite inputs, Fz < 0, κ < −1
//! (a wheel turning backwards) and |α| > 90° (rolling backwards) are errors.

use serde::Serialize;

/// The brush tyre of exercise part 3: `data/brush.toml`, section `[brush]`.
#[derive(Clone, Copy, Debug, serde::Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BrushParams {
    /// Free tyre radius r_f [m].
    pub r_f: f64,
    /// Tyre vertical stiffness c_z [N/m].
    pub c_z: f64,
    /// Tread element stiffness per unit length c_p [N/m²].
    pub c_p: f64,
    /// Friction coefficient μ [-].
    pub mu: f64,
    /// Scale of the empirical contact-length relation [-] (1 = the course sheets' 0.35).
    #[serde(default = "unit_scale")]
    pub contact_scale: f64,
}

fn unit_scale() -> f64 {
    1.0
}

/// Forces and moment of the road on the tyre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Forces {
    /// Longitudinal force Fx [N] (> 0 driving).
    pub fx: f64,
    /// Lateral force Fy [N] (> 0 for α > 0).
    pub fy: f64,
    /// Aligning moment Mz [N m] (< 0 for α > 0: it turns the wheel towards its velocity).
    pub mz: f64,
}

/// An input outside the model's domain.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BrushError {
    /// NaN or infinite input.
    #[error("{0} is not a finite number")]
    NotFinite(&'static str),
    /// Negative load.
    #[error("Fz = {0} N is negative: the tyre cannot pull the road")]
    NegativeLoad(f64),
    /// κ < −1.
    #[error("kappa = {0} < -1 means the wheel turns backwards, outside the brush model")]
    KappaBelowLock(f64),
    /// |α| > 90°.
    #[error("alpha = {0}° is beyond ±90° (the tyre rolls backwards)")]
    AlphaBeyond90(f64),
}

/// Contact half-length a(Fz) [m] (course sheets' empirical relation × `contact_scale`).
///
/// ```
/// let p = vdyn::model::brush::exercise_params();
/// let a = vdyn::model::brush::contact_half_length(4000.0, &p);
/// assert!((a - 0.06016).abs() < 5e-6);
/// ```
pub fn contact_half_length(fz: f64, p: &BrushParams) -> f64 {
    if fz <= 0.0 {
        return 0.0;
    }
    let rho = fz / p.c_z;
    let q = rho / p.r_f;
    p.contact_scale * 0.35 * p.r_f * (q + 2.25 * q.sqrt())
}

/// Slip stiffness C = 2 c_p a² [N/rad or N per unit slip].
pub fn slip_stiffness(fz: f64, p: &BrushParams) -> f64 {
    let a = contact_half_length(fz, p);
    2.0 * p.c_p * a * a
}

/// Composite parameter θ = 2 c_p a² / (3 μ Fz) [-].
pub fn theta(fz: f64, p: &BrushParams) -> f64 {
    if fz <= 0.0 {
        return 0.0;
    }
    slip_stiffness(fz, p) / (3.0 * p.mu * fz)
}

/// The exercise's parameters (r_f 0.3 m, c_z 250 kN/m, c_p 9e6 N/m², μ 1.2).
pub fn exercise_params() -> BrushParams {
    BrushParams {
        r_f: 0.3,
        c_z: 250_000.0,
        c_p: 9e6,
        mu: 1.2,
        contact_scale: 1.0,
    }
}

// `forces` is in a file of its own, which the report lists as it is (item 3b).
include!("brush/forces.rs");

/// The brush model at one load: a, θ and μ·Fz computed once, for slip sweeps.
#[derive(Clone, Copy, Debug)]
pub struct AtLoad {
    fz: f64,
    a: f64,
    theta: f64,
    mu_fz: f64,
}

impl AtLoad {
    /// Precomputes the load-dependent quantities (`fz` ≥ 0 and finite).
    pub fn new(fz: f64, p: &BrushParams) -> Self {
        let a = contact_half_length(fz, p);
        let mu_fz = p.mu * fz;
        let theta = if fz > 0.0 {
            2.0 * p.c_p * a * a / (3.0 * mu_fz)
        } else {
            0.0
        };
        AtLoad {
            fz,
            a,
            theta,
            mu_fz,
        }
    }

    /// [`forces`] at this load.
    pub fn forces(&self, kappa: f64, alpha: f64) -> Result<Forces, BrushError> {
        if !kappa.is_finite() {
            return Err(BrushError::NotFinite("kappa"));
        }
        if !alpha.is_finite() {
            return Err(BrushError::NotFinite("alpha"));
        }
        if kappa < -1.0 {
            return Err(BrushError::KappaBelowLock(kappa));
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        if alpha.abs() > half_pi * (1.0 + 1e-12) {
            return Err(BrushError::AlphaBeyond90(alpha.to_degrees()));
        }
        let zero = Forces {
            fx: 0.0,
            fy: 0.0,
            mz: 0.0,
        };
        if self.fz == 0.0 {
            return Ok(zero);
        }
        let (sa, ca) = alpha.sin_cos();
        // Exactly ±90° must give cos α = 0 (sin_cos(π/2) leaves 6e-17).
        let ca = if alpha.abs() >= half_pi { 0.0 } else { ca };
        // Direction (vx, vy) of the theoretical slip and its scale 1/d.
        let vx = kappa * ca;
        let vy = sa;
        let vn = (vx * vx + vy * vy).sqrt();
        if vn == 0.0 {
            return Ok(zero);
        }
        let d = (1.0 + kappa) * ca;
        // θσ = θ |v| / d; full sliding when d ≤ θ |v| (covers d = 0: lock, 90°).
        let (f, trail) = if d <= self.theta * vn {
            (self.mu_fz, 0.0)
        } else {
            let lam = 1.0 - self.theta * vn / d;
            let l3 = lam * lam * lam;
            (
                self.mu_fz * (1.0 - l3),
                self.a * l3 * (1.0 - lam) / (1.0 - l3),
            )
        };
        let s = f / vn;
        let fx = s * vx;
        let fy = s * vy;
        Ok(Forces {
            fx,
            fy,
            mz: if trail == 0.0 { 0.0 } else { -trail * fy },
        })
    }
}
