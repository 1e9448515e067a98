//! Nonlinear axle characteristics Fy(α) and the nonlinear single-track model built on them
//! (beyond the exercise: what the linear model leaves out).
//!
//! Two characteristics, each an odd function of the axle slip angle α [rad] giving the axle
//! lateral force Fy [N] (Fy > 0 for α > 0):
//!
//! ```text
//!   Magic Formula:  Fy = D sin(C atan(Bα − E(Bα − atan Bα)))     tangent at 0: B·C·D
//!   brush axle:     Fy = 2 · Fy_brush(κ = 0, α, Fz = F_axle/2)     tangent at 0: 2 · 2 c_p a²
//! ```
//!
//! The brush axle is two tyres of [`crate::model::brush`], with the contact length of each
//! following from its share of the static axle load.
//!
//! The nonlinear single-track model keeps the linear model's kinematics (small angles,
//! [`crate::model::single_track`]) and replaces C_i α_i by these characteristics:
//!
//! ```text
//!   α1 = δ − (v + a r)/u,   α2 = −(v − b r)/u,   δ = δ_s / i_s
//!   m (v̇ + u r) = Fy1 + Fy2,   Izz ṙ = a Fy1 − b Fy2,   a_y = (Fy1 + Fy2)/m
//! ```
//!
//! optionally with first-order relaxation (σ_i/u) dFy_i/dt + Fy_i = Fy_i,ss(α_i). It is
//! integrated by classical Runge-Kutta (fourth order) with [`SUBSTEPS`] steps per sample,
//! the steering read as linear between samples (as the linear model's first-order hold).

use crate::model::brush::{self, BrushParams};
use crate::model::single_track::Params;
use serde::Serialize;

/// Integration steps per sample of the nonlinear model.
pub const SUBSTEPS: usize = 8;

/// An axle characteristic.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum AxleCurve {
    /// Magic-Formula-type curve.
    MagicFormula {
        /// Stiffness factor B [1/rad].
        b: f64,
        /// Shape factor C [-].
        c: f64,
        /// Peak D [N].
        d: f64,
        /// Curvature E [-].
        e: f64,
    },
    /// Two brush tyres sharing the axle load.
    Brush {
        /// The tyre (r_f and c_z of brush.toml; c_p and μ fitted).
        tyre: BrushParams,
        /// Load of one tyre [N].
        fz_tyre: f64,
    },
    /// A straight line (for checks against the linear model).
    Linear {
        /// Cornering stiffness [N/rad].
        c: f64,
    },
}

impl AxleCurve {
    /// Axle lateral force at slip angle `alpha` [rad].
    pub fn force(&self, alpha: f64) -> f64 {
        match *self {
            AxleCurve::MagicFormula { b, c, d, e } => {
                let x = b * alpha;
                d * (c * (x - e * (x - x.atan())).atan()).sin()
            }
            AxleCurve::Brush { tyre, fz_tyre } => {
                let a = alpha.clamp(-1.5, 1.5);
                2.0 * brush::forces(0.0, a, fz_tyre, &tyre).map_or(0.0, |f| f.fy)
            }
            AxleCurve::Linear { c } => c * alpha,
        }
    }

    /// Small-signal (tangent) cornering stiffness dFy/dα at α = 0 [N/rad].
    pub fn tangent(&self) -> f64 {
        match *self {
            AxleCurve::MagicFormula { b, c, d, .. } => b * c * d,
            AxleCurve::Brush { tyre, fz_tyre } => 2.0 * brush::slip_stiffness(fz_tyre, &tyre),
            AxleCurve::Linear { c } => c,
        }
    }

    /// The slip angle at which the curve reaches `fy` on its rising branch (bisection up
    /// to the peak), or None beyond the peak.
    pub fn slip_for(&self, fy: f64) -> Option<f64> {
        let s = fy.signum();
        let target = fy.abs();
        let (mut lo, mut hi): (f64, f64) = (0.0, 0.35);
        // The rising branch ends at the curve's maximum within 20°.
        let mut peak = (0.0, 0.0);
        for i in 1..=350 {
            let a = i as f64 * 1e-3;
            let f = self.force(a);
            if f > peak.1 {
                peak = (a, f);
            }
        }
        if target > peak.1 {
            return None;
        }
        hi = hi.min(peak.0);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if self.force(m) < target {
                lo = m;
            } else {
                hi = m;
            }
        }
        Some(s * 0.5 * (lo + hi))
    }
}

/// The nonlinear single-track model.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Nonlinear {
    /// Mass, geometry, Izz and steering ratio (the C1, C2 of `p` are not used).
    pub p: Params,
    /// Front axle characteristic.
    pub front: AxleCurve,
    /// Rear axle characteristic.
    pub rear: AxleCurve,
    /// Relaxation lengths σ1, σ2 [m]; None: forces follow the slip angles at once.
    pub sigma: Option<[f64; 2]>,
}

impl Nonlinear {
    fn deriv(&self, x: &[f64; 4], delta_s: f64, u: f64) -> [f64; 4] {
        let p = &self.p;
        let (v, r) = (x[0], x[1]);
        let a1 = delta_s / p.is - (v + p.a * r) / u;
        let a2 = -(v - p.b * r) / u;
        let (f1ss, f2ss) = (self.front.force(a1), self.rear.force(a2));
        let (f1, f2, d1, d2) = match self.sigma {
            Some([s1, s2]) => (x[2], x[3], u / s1 * (f1ss - x[2]), u / s2 * (f2ss - x[3])),
            None => (f1ss, f2ss, 0.0, 0.0),
        };
        [
            (f1 + f2) / p.m - u * r,
            (p.a * f1 - p.b * f2) / p.izz,
            d1,
            d2,
        ]
    }

    fn ay(&self, x: &[f64; 4], delta_s: f64, u: f64) -> f64 {
        let p = &self.p;
        match self.sigma {
            Some(_) => (x[2] + x[3]) / p.m,
            None => {
                let a1 = delta_s / p.is - (x[0] + p.a * x[1]) / u;
                let a2 = -(x[0] - p.b * x[1]) / u;
                (self.front.force(a1) + self.rear.force(a2)) / p.m
            }
        }
    }

    /// Simulated (a_y, r) for a steering-wheel record `delta_s` sampled every `dt` at the
    /// forward speeds `speed` (one per sample, or one for all), from straight running.
    pub fn simulate(&self, delta_s: &[f64], dt: f64, speed: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = delta_s.len();
        let u_at = |k: usize| speed[k.min(speed.len() - 1)].max(0.5);
        let mut x = [0.0; 4];
        let (mut ay, mut rr) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let h = dt / SUBSTEPS as f64;
        for k in 0..n {
            ay.push(self.ay(&x, delta_s[k], u_at(k)));
            rr.push(x[1]);
            if k + 1 == n {
                break;
            }
            let (d0, d1) = (delta_s[k], delta_s[k + 1]);
            let (u0, u1) = (u_at(k), u_at(k + 1));
            for j in 0..SUBSTEPS {
                let s = |f: f64| (j as f64 + f) / SUBSTEPS as f64;
                let inp = |f: f64| (d0 + (d1 - d0) * s(f), u0 + (u1 - u0) * s(f));
                let add = |a: &[f64; 4], b: &[f64; 4], w: f64| {
                    [
                        a[0] + w * b[0],
                        a[1] + w * b[1],
                        a[2] + w * b[2],
                        a[3] + w * b[3],
                    ]
                };
                let (i0, i5, i1) = (inp(0.0), inp(0.5), inp(1.0));
                let k1 = self.deriv(&x, i0.0, i0.1);
                let k2 = self.deriv(&add(&x, &k1, h / 2.0), i5.0, i5.1);
                let k3 = self.deriv(&add(&x, &k2, h / 2.0), i5.0, i5.1);
                let k4 = self.deriv(&add(&x, &k3, h), i1.0, i1.1);
                for q in 0..4 {
                    x[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
                }
            }
        }
        (ay, rr)
    }
}
