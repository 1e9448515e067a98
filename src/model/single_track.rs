//! The linear single-track ("bicycle") model, with and without tyre relaxation.
//!
//! Symbols (ISO 8855: x forward, y left, z up; a left turn gives positive δ, r, a_y):
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | m | vehicle mass | kg |
//! | a, b | CG to front / rear axle, l = a + b | m |
//! | Izz | yaw moment of inertia | kg m² |
//! | C1, C2 | front / rear AXLE cornering stiffness (Fy_i = C_i α_i) | N/rad |
//! | i_s | steering ratio, δ_s = i_s δ (δ_s steering-wheel, δ front-wheel angle) | - |
//! | k | tyre lateral stiffness per axle; relaxation length σ_i = C_i / k | N/m |
//! | u | forward speed (constant) | m/s |
//! | v, r | lateral velocity at the CG, yaw velocity | m/s, rad/s |
//!
//! Slip angles α1 = δ − (v + a r)/u, α2 = −(v − b r)/u. Equations of motion
//! m (v̇ + u r) = Fy1 + Fy2 and Izz ṙ = a Fy1 − b Fy2.
//!
//! **Without relaxation** (Fy_i = C_i α_i), states x = (v, r), input δ_s, outputs (a_y, r):
//!
//! ```text
//!   A = [ −(C1+C2)/(m u)        −(a C1 − b C2)/(m u) − u ]     B = [ C1/(m i_s)   ]
//!       [ −(a C1 − b C2)/(Izz u)  −(a² C1 + b² C2)/(Izz u) ]         [ a C1/(Izz i_s) ]
//!   C = [ −(C1+C2)/(m u)   −(a C1 − b C2)/(m u) ]                D = [ C1/(m i_s) ]
//!       [ 0                 1                  ]                     [ 0          ]
//! ```
//!
//! with a_y = v̇ + u r, the lateral acceleration at the CG.
//!
//! **With relaxation** (σ_i/u) dFy_i/dt + Fy_i = C_i α_i and σ_i = C_i/k, states
//! x = (v, r, Fy1, Fy2):
//!
//! ```text
//!   A = [ 0      −u       1/m        1/m      ]      B = [ 0           ]
//!       [ 0       0       a/Izz     −b/Izz    ]          [ 0           ]
//!       [ −k     −k a    −u k/C1     0        ]          [ u k / i_s   ]
//!       [ −k      k b     0         −u k/C2   ]          [ 0           ]
//!   C = [ 0 0 1/m 1/m ]                               D = [ 0 ]
//!       [ 0 1 0   0   ]                                   [ 0 ]
//! ```
//!
//! As k → ∞ the tyre forces follow the slip angles instantly and the 4-state model tends to
//! the 2-state one.
//!
//! Steady-state cornering on radius R (exercise 2c):
//! δ_s / i_s = l/R + η a_y and β = b/R − (m a /(l C2)) a_y, with the understeer gradient
//! η = (m/l)(b/C1 − a/C2) [rad/(m/s²)]; the yaw-velocity gain r/δ_s = u / (i_s (l + η u²)).

use crate::lti::StateSpace;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The vehicle configuration with one case selected.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleCase {
    /// Case name.
    pub case: String,
    /// Wheelbase l [m].
    pub wheelbase: f64,
    /// Steering ratio i_s [-].
    pub steering_ratio: f64,
    /// Front axle mass [kg].
    pub front_axle_mass: f64,
    /// Rear axle mass [kg].
    pub rear_axle_mass: f64,
}

impl VehicleCase {
    /// Total mass m [kg].
    pub fn mass(&self) -> f64 {
        self.front_axle_mass + self.rear_axle_mass
    }
    /// Distance front axle to CG, a = l·m_rear/m [m].
    pub fn a(&self) -> f64 {
        self.wheelbase * self.rear_axle_mass / self.mass()
    }
    /// Distance CG to rear axle, b = l·m_front/m [m].
    pub fn b(&self) -> f64 {
        self.wheelbase * self.front_axle_mass / self.mass()
    }
}

/// Parameters of the linear single-track model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Mass m [kg].
    pub m: f64,
    /// CG to front axle a [m].
    pub a: f64,
    /// CG to rear axle b [m].
    pub b: f64,
    /// Front axle cornering stiffness C1 [N/rad].
    pub c1: f64,
    /// Rear axle cornering stiffness C2 [N/rad].
    pub c2: f64,
    /// Yaw inertia Izz [kg m²].
    pub izz: f64,
    /// Steering ratio i_s [-].
    pub is: f64,
}

/// Output index of a_y.
pub const AY: usize = 0;
/// Output index of r.
pub const R: usize = 1;

impl Params {
    /// Wheelbase l = a + b [m].
    pub fn l(&self) -> f64 {
        self.a + self.b
    }

    /// Understeer gradient η = (m/l)(b/C1 − a/C2) [rad/(m/s²)] (front-wheel angle).
    pub fn understeer_gradient(&self) -> f64 {
        self.m / self.l() * (self.b / self.c1 - self.a / self.c2)
    }

    /// Steady-state steering-wheel angle on radius `r_m` at lateral acceleration `ay` [rad].
    pub fn steer_ss(&self, r_m: f64, ay: f64) -> f64 {
        self.is * (self.l() / r_m + self.understeer_gradient() * ay)
    }

    /// Steady-state side-slip angle at the CG [rad].
    pub fn beta_ss(&self, r_m: f64, ay: f64) -> f64 {
        self.b / r_m - self.m * self.a / (self.l() * self.c2) * ay
    }

    /// Steady-state yaw-velocity gain r/δ_s at speed `u` [1/s].
    pub fn yaw_gain(&self, u: f64) -> f64 {
        u / (self.is * (self.l() + self.understeer_gradient() * u * u))
    }

    /// Characteristic speed sqrt(l/η) (understeer) or critical speed sqrt(−l/η)
    /// (oversteer) [m/s]; `None` for neutral steer.
    pub fn characteristic_speed(&self) -> Option<f64> {
        let eta = self.understeer_gradient();
        if eta == 0.0 {
            None
        } else {
            Some((self.l() / eta.abs()).sqrt())
        }
    }

    /// The 2-state model at forward speed `u` [m/s]: input δ_s, outputs (a_y, r).
    pub fn state_space(&self, u: f64) -> StateSpace {
        let Params {
            m,
            a,
            b,
            c1,
            c2,
            izz,
            is,
        } = *self;
        let a11 = -(c1 + c2) / (m * u);
        let a12 = -(a * c1 - b * c2) / (m * u) - u;
        let a21 = -(a * c1 - b * c2) / (izz * u);
        let a22 = -(a * a * c1 + b * b * c2) / (izz * u);
        StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[a11, a12, a21, a22]),
            DMatrix::from_row_slice(2, 1, &[c1 / (m * is), a * c1 / (izz * is)]),
            DMatrix::from_row_slice(2, 2, &[a11, a12 + u, 0.0, 1.0]),
            DMatrix::from_row_slice(2, 1, &[c1 / (m * is), 0.0]),
        )
    }

    /// The 4-state model with tyre relaxation, lateral stiffness `k` [N/m] per axle.
    pub fn state_space_relaxed(&self, u: f64, k: f64) -> StateSpace {
        let Params {
            m,
            a,
            b,
            c1,
            c2,
            izz,
            is,
        } = *self;
        #[rustfmt::skip]
        let am = DMatrix::from_row_slice(4, 4, &[
            0.0, -u, 1.0 / m, 1.0 / m,
            0.0, 0.0, a / izz, -b / izz,
            -k, -k * a, -u * k / c1, 0.0,
            -k, k * b, 0.0, -u * k / c2,
        ]);
        StateSpace::new(
            am,
            DMatrix::from_row_slice(4, 1, &[0.0, 0.0, u * k / is, 0.0]),
            DMatrix::from_row_slice(2, 4, &[0.0, 0.0, 1.0 / m, 1.0 / m, 0.0, 1.0, 0.0, 0.0]),
            DMatrix::zeros(2, 1),
        )
    }

    /// The frequency responses (a_y/δ_s, r/δ_s) at `f_hz` [Hz] and speed `u` [m/s], with
    /// tyre relaxation when `k` [N/m] is given, in closed form: with s = j2πf, the axle
    /// forces are F_i = G_i α_i with G_i = C_i / (1 + s σ_i/u) (G_i = C_i without
    /// relaxation), and the equations of motion in (v, r) are the 2 × 2 complex system
    ///
    /// ```text
    ///   [ m s + (G1+G2)/u        m u + (a G1 − b G2)/u   ] [v]   [ G1 ]
    ///   [ (a G1 − b G2)/u        Izz s + (a² G1 + b² G2)/u ] [r] = [ a G1 ] δ,   δ = δ_s / i_s
    /// ```
    ///
    /// solved by Cramer's rule; a_y = (F1 + F2)/m. The same transfer functions as
    /// [`Params::state_space`] and [`Params::state_space_relaxed`] (tested to 1e-10), without
    /// a matrix: this is what the FRF fits evaluate thousands of times.
    pub fn frequency_response(
        &self,
        u: f64,
        k: Option<f64>,
        f_hz: f64,
    ) -> (num_complex::Complex64, num_complex::Complex64) {
        use num_complex::Complex64 as C;
        let Params {
            m,
            a,
            b,
            c1,
            c2,
            izz,
            is,
        } = *self;
        let s = C::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        let g = |c: f64| match k {
            Some(k) => C::from(c) / (1.0 + s * (c / (k * u))),
            None => C::from(c),
        };
        let (g1, g2) = (g(c1), g(c2));
        let m11 = s * m + (g1 + g2) / u;
        let m12 = (g1 * a - g2 * b) / u + m * u;
        let m21 = (g1 * a - g2 * b) / u;
        let m22 = s * izz + (g1 * (a * a) + g2 * (b * b)) / u;
        let delta = 1.0 / is;
        let (r1, r2) = (g1 * delta, g1 * (a * delta));
        let det = m11 * m22 - m12 * m21;
        let v = (r1 * m22 - m12 * r2) / det;
        let r = (m11 * r2 - m21 * r1) / det;
        let f1 = g1 * (delta - (v + r * a) / u);
        let f2 = -g2 * ((v - r * b) / u);
        ((f1 + f2) / m, r)
    }

    /// Relaxation lengths (σ1, σ2) = (C1/k, C2/k) [m].
    pub fn relaxation_lengths(&self, k: f64) -> (f64, f64) {
        (self.c1 / k, self.c2 / k)
    }
}

/// Which single-track model: without or with tyre relaxation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Model {
    /// 2-state, no relaxation.
    Rigid(Params),
    /// 4-state with tyre lateral stiffness k.
    Relaxed(Params, f64),
}

impl Model {
    /// The state-space system at forward speed `u` [m/s].
    pub fn system(&self, u: f64) -> crate::lti::StateSpace {
        match self {
            Model::Rigid(p) => p.state_space(u),
            Model::Relaxed(p, k) => p.state_space_relaxed(u, *k),
        }
    }
}

/// Simulated (a_y, r) of `model` for a steering-wheel record `delta_s` sampled every `dt`
/// (exact discretisation with a first-order hold, [`crate::lti::drive`]).
pub fn simulate(
    model: &Model,
    delta_s: &[f64],
    dt: f64,
    speed: &crate::lti::drive::Speed,
) -> (Vec<f64>, Vec<f64>) {
    let mut y = crate::lti::drive::simulate_scheduled(|u| model.system(u), delta_s, dt, speed);
    let r = y.remove(R);
    let ay = y.remove(AY);
    (ay, r)
}
