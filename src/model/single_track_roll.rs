//! The single-track model with a roll degree of freedom, with and without tyre relaxation.
//!
//! Why: a car that rolls feeds its roll motion back into the tyres (the wheels follow the
//! roll axis while the sprung mass swings above it; roll steer and roll camber add axle
//! force in proportion to the roll angle). The 2-state model of [`super::single_track`]
//! cannot hold that lag and leaves structured misfit in the FRFs of such a car.
//!
//! Symbols (ISO 8855: x forward, y left, z up; φ > 0 rotates the body about +x, right side
//! down, as in a left turn), beside those of [`super::single_track`]:
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | m_s | sprung (rolling) mass | kg |
//! | h | roll arm: sprung CG above the roll axis | m |
//! | I_xx | roll inertia of the sprung mass ABOUT THE ROLL AXIS, I_xx,CG + m_s h² | kg m² |
//! | K_φ | roll stiffness of both axles together | N m/rad |
//! | D_φ | roll damping | N m s/rad |
//! | e1, e2 | axle force per roll angle (roll steer and roll camber lumped) | N/rad |
//! | v | lateral velocity of the roll-axis point below the CG | m/s |
//! | φ | roll angle | rad |
//!
//! **Derivation.** The sprung CG sits at (0, −h sin φ, h cos φ) above the roll-axis point
//! O: a positive roll moves it to −y by h φ (linearised), so its lateral acceleration is
//! v̇ + u r − h φ̈. The wheels move with O, so the tyres see v, and the slip angles are those
//! of the 2-state model in v: α1 = δ − (v + a r)/u, α2 = −(v − b r)/u. Written in the sprung
//! CG's lateral velocity v_s = v − h φ̇ they carry the extra h φ̇/u of a multi-body car. With
//! the unsprung mass m − m_s on the roll axis, the axle forces F_i = C_i α_i + e_i φ and
//! Newton-Euler about O (r_G/O × a_O has x component −h a_O):
//!
//! ```text
//!   lateral   m (v̇ + u r) − m_s h φ̈ = F1 + F2
//!   yaw       Izz ṙ = a F1 − b F2
//!   roll      I_xx φ̈ = m_s h (v̇ + u r) + m_s g h φ − K_φ φ − D_φ φ̇
//! ```
//!
//! The mass matrix [[m, 0, −m_s h], [0, Izz, 0], [−m_s h, 0, I_xx]] is symmetric, as a
//! Lagrangian derivation requires. (With φ counted positive left side down the sign of both
//! coupling terms flips, which is the "+ m_s h φ̈" form sometimes quoted.) Sign of e_i: the
//! force is positive to the left; e1 < 0 or e2 > 0 is roll understeer. Products of inertia
//! (I_xz) and the roll of the unsprung masses are neglected.
//!
//! **Outputs.** a_y = (F1 + F2)/m, the lateral acceleration of the whole vehicle's CG
//! (= v̇ + u r − (m_s h/m) φ̈: it includes the sprung mass's swing), r and φ. This is what the
//! data contract's `ay` is.
//!
//! **State space**, x = (v, r, φ, φ̇), input δ_s: M ẋ_(v,r,φ̇) = f with f1 = −m u r + F1 + F2,
//! f2 = a F1 − b F2, f3 = m_s h u r + (m_s g h − K_φ) φ − D_φ φ̇, F_i linear in (v, r, φ, δ);
//! A and B follow by M⁻¹ (computed, not typed out). **With relaxation**
//! (σ_i/u) Ḟ_i + F_i = C_i α_i + e_i φ with σ_i = C_i/k, x = (v, r, φ, φ̇, F1, F2): the roll
//! steer and camber force lags like the slip force.
//!
//! **Frequency response** (s = j2πf), G_i = C_i/(1 + s σ_i/u) and E_i = e_i/(1 + s σ_i/u)
//! (G_i = C_i, E_i = e_i without relaxation), δ = δ_s/i_s:
//!
//! ```text
//!   [ m s + (G1+G2)/u     m u + (a G1 − b G2)/u         −m_s h s² − E1 − E2      ] [v]   [ G1   ]
//!   [ (a G1 − b G2)/u     Izz s + (a² G1 + b² G2)/u     −a E1 + b E2             ] [r] = [ a G1 ] δ
//!   [ −m_s h s            −m_s h u                      I_xx s² + D_φ s + K_φ − m_s g h ] [φ]   [ 0    ]
//! ```
//!
//! **Steady state** (s = 0, a_y = u r): φ/a_y = m_s h/(K_φ − m_s g h), the roll gradient
//! [rad/(m/s²)]; the axle forces keep their 2-state values, so α_i shifts by −e_i φ/C_i and
//! the understeer gradient becomes η_φ = η − (φ/a_y)(e1/C1 − e2/C2); r/δ_s =
//! u/(i_s (l + η_φ u²)). As K_φ → ∞ (or h → 0 with e_i = 0) φ → 0 and the model tends to the
//! 2-state one (tested).

use super::single_track::Params;
use crate::lti::StateSpace;
use crate::units::G;
use nalgebra::{DMatrix, Matrix3};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Output index of a_y.
pub const AY: usize = 0;
/// Output index of r.
pub const R: usize = 1;
/// Output index of φ.
pub const PHI: usize = 2;

/// The roll parameters of the single-track roll model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RollParams {
    /// Sprung mass m_s [kg].
    pub ms: f64,
    /// Roll arm h, sprung CG above the roll axis [m].
    pub h: f64,
    /// Roll inertia of the sprung mass about the roll axis [kg m²].
    pub ixx: f64,
    /// Roll stiffness K_φ [N m/rad].
    pub k_phi: f64,
    /// Roll damping D_φ [N m s/rad].
    pub d_phi: f64,
    /// Front axle force per roll angle e1 [N/rad] (e1 < 0: roll understeer).
    pub e1: f64,
    /// Rear axle force per roll angle e2 [N/rad] (e2 > 0: roll understeer).
    pub e2: f64,
}

impl RollParams {
    /// Net roll stiffness K_φ − m_s g h [N m/rad]; positive for a car that does not tip.
    pub fn net_stiffness(&self) -> f64 {
        self.k_phi - self.ms * G * self.h
    }

    /// Steady-state roll gradient φ/a_y = m_s h/(K_φ − m_s g h) [rad/(m/s²)].
    pub fn roll_gradient(&self) -> f64 {
        self.ms * self.h / self.net_stiffness()
    }

    /// Undamped natural frequency of the roll mode alone, √((K_φ − m_s g h)/I_xx) / 2π [Hz].
    pub fn roll_frequency_hz(&self) -> f64 {
        (self.net_stiffness() / self.ixx).max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// Damping ratio of the roll mode alone, D_φ / (2 √((K_φ − m_s g h) I_xx)) [-].
    pub fn roll_damping_ratio(&self) -> f64 {
        self.d_phi / (2.0 * (self.net_stiffness().max(0.0) * self.ixx).sqrt())
    }
}

/// Where the held roll quantities come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GivenSource {
    /// The `[roll]` table of vehicle.toml.
    VehicleFile,
    /// The defaults [`DEFAULT_SPRUNG_SHARE`], [`DEFAULT_ROLL_ARM`], [`DEFAULT_ROLL_GYRATION`].
    Defaults,
}

/// m_s, h and I_xx: given, not fitted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RollGiven {
    /// Sprung mass [kg].
    pub ms: f64,
    /// Roll arm [m].
    pub h: f64,
    /// Roll inertia about the roll axis [kg m²].
    pub ixx: f64,
    /// Source.
    pub source: GivenSource,
}

/// Default sprung share of the mass (a passenger car's unsprung masses are 10-15%).
pub const DEFAULT_SPRUNG_SHARE: f64 = 0.9;
/// Default roll arm, CG height over the roll axis [m] (CG about 0.55 m, roll axis about
/// 0.1 m above the ground).
pub const DEFAULT_ROLL_ARM: f64 = 0.45;
/// Default radius of gyration of the sprung mass about its own longitudinal axis [m]
/// (I_xx,CG = m_s ρ²; about 0.35-0.4 of the track).
pub const DEFAULT_ROLL_GYRATION: f64 = 0.55;

impl RollGiven {
    /// The defaults for a car of mass `m` [kg]: m_s = 0.9 m, h = 0.45 m,
    /// I_xx = m_s (ρ² + h²) with ρ = 0.55 m.
    pub fn defaults(m: f64) -> Self {
        let ms = DEFAULT_SPRUNG_SHARE * m;
        RollGiven {
            ms,
            h: DEFAULT_ROLL_ARM,
            ixx: ms * (DEFAULT_ROLL_GYRATION.powi(2) + DEFAULT_ROLL_ARM.powi(2)),
            source: GivenSource::Defaults,
        }
    }
}

/// The single-track roll model: planar parameters, roll parameters, optional tyre lateral
/// stiffness k [N/m] (relaxation σ_i = C_i/k).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RollModel {
    /// Planar single-track parameters.
    pub p: Params,
    /// Roll parameters.
    pub roll: RollParams,
    /// Tyre lateral stiffness per axle [N/m]; `None`: no relaxation.
    pub k: Option<f64>,
}

impl RollModel {
    /// Understeer gradient with roll steer and camber, η − (φ/a_y)(e1/C1 − e2/C2)
    /// [rad/(m/s²)] (front-wheel angle).
    pub fn understeer_gradient(&self) -> f64 {
        let q = &self.roll;
        self.p.understeer_gradient() - q.roll_gradient() * (q.e1 / self.p.c1 - q.e2 / self.p.c2)
    }

    /// Steady-state yaw-velocity gain r/δ_s at speed `u` [1/s].
    pub fn yaw_gain(&self, u: f64) -> f64 {
        u / (self.p.is * (self.p.l() + self.understeer_gradient() * u * u))
    }

    /// The state-space system at speed `u` [m/s]: states (v, r, φ, φ̇) (and F1, F2 with
    /// relaxation), input δ_s, outputs (a_y, r, φ).
    pub fn state_space(&self, u: f64) -> StateSpace {
        let Params {
            m,
            a,
            b,
            c1,
            c2,
            izz,
            is,
        } = self.p;
        let q = self.roll;
        let mh = q.ms * q.h;
        let mass = Matrix3::new(m, 0.0, -mh, 0.0, izz, 0.0, -mh, 0.0, q.ixx);
        let minv = mass.try_inverse().unwrap_or_else(Matrix3::zeros);
        let relaxed = self.k.is_some();
        let n = if relaxed { 6 } else { 4 };
        // Axle forces as rows over the states and δ_s: F_i = Σ fx_i[j] x_j + fd_i δ_s.
        let mut fx = [vec![0.0; n], vec![0.0; n]];
        let mut fd = [0.0; 2];
        if relaxed {
            fx[0][4] = 1.0;
            fx[1][5] = 1.0;
        } else {
            // F1 = C1 (δ − (v + a r)/u) + e1 φ, F2 = −C2 (v − b r)/u + e2 φ.
            fx[0][..3].copy_from_slice(&[-c1 / u, -c1 * a / u, q.e1]);
            fx[1][..3].copy_from_slice(&[-c2 / u, c2 * b / u, q.e2]);
            fd[0] = c1 / is;
        }
        // Generalised forces f (rows over states) and their δ_s column.
        let mut f = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut fdel = [0.0; 3];
        for j in 0..n {
            f[0][j] = fx[0][j] + fx[1][j];
            f[1][j] = a * fx[0][j] - b * fx[1][j];
        }
        f[0][1] -= m * u;
        f[2][1] += mh * u;
        f[2][2] += mh * G - q.k_phi;
        f[2][3] -= q.d_phi;
        fdel[0] = fd[0] + fd[1];
        fdel[1] = a * fd[0] - b * fd[1];
        let mut am = DMatrix::zeros(n, n);
        let mut bm = DMatrix::zeros(n, 1);
        // Rows of v̇, ṙ, φ̈ (state 3) from M⁻¹ f; φ̇ is state 3's integral.
        for (row, state) in [(0, 0), (1, 1), (2, 3)] {
            for j in 0..n {
                am[(state, j)] = (0..3).map(|k| minv[(row, k)] * f[k][j]).sum();
            }
            bm[(state, 0)] = (0..3).map(|k| minv[(row, k)] * fdel[k]).sum();
        }
        am[(2, 3)] = 1.0;
        if let Some(k) = self.k {
            // Ḟ_i = (u k / C_i)(C_i α_i + e_i φ − F_i).
            for (i, (c, e)) in [(c1, q.e1), (c2, q.e2)].into_iter().enumerate() {
                let rate = u * k / c;
                let lever = if i == 0 { a } else { -b };
                am[(4 + i, 0)] = -rate * c / u;
                am[(4 + i, 1)] = -rate * c * lever / u;
                am[(4 + i, 2)] = rate * e;
                am[(4 + i, 4 + i)] = -rate;
            }
            bm[(4, 0)] = u * k / is;
        }
        let mut cm = DMatrix::zeros(3, n);
        let mut dm = DMatrix::zeros(3, 1);
        for j in 0..n {
            cm[(AY, j)] = (fx[0][j] + fx[1][j]) / m;
        }
        dm[(AY, 0)] = (fd[0] + fd[1]) / m;
        cm[(R, 1)] = 1.0;
        cm[(PHI, 2)] = 1.0;
        StateSpace::new(am, bm, cm, dm)
    }

    /// The frequency responses (a_y/δ_s, r/δ_s, φ/δ_s) at `f_hz` [Hz] and speed `u` [m/s] in
    /// closed form (the 3 × 3 complex system of the module docs, by Cramer's rule): what the
    /// FRF fits evaluate thousands of times. The same as [`RollModel::state_space`]'s
    /// (tested to 1e-10).
    pub fn frequency_response(&self, u: f64, f_hz: f64) -> [Complex64; 3] {
        let Params { m, a, b, is, .. } = self.p;
        let Closed {
            g: [g1, g2],
            e: [e1, e2],
            mm,
            ..
        } = self.closed(u, f_hz);
        let delta = 1.0 / is;
        let rhs = [g1 * delta, g1 * (a * delta), Complex64::from(0.0)];
        let [v, r, phi] = solve3(&mm, &rhs);
        let f1 = g1 * (delta - (v + r * a) / u) + e1 * phi;
        let f2 = -g2 * ((v - r * b) / u) + e2 * phi;
        [(f1 + f2) / m, r, phi]
    }
}

/// The closed form's intermediate quantities at one frequency: s = j2πf, the lag factors
/// L_i = 1/(1 + s C_i/(k u)) (1 without relaxation), g_i = L_i C_i, ε_i = L_i e_i and the
/// 3 × 3 matrix M of the module docs.
struct Closed {
    s: Complex64,
    l: [Complex64; 2],
    g: [Complex64; 2],
    e: [Complex64; 2],
    mm: [[Complex64; 3]; 3],
}

impl RollModel {
    /// [`Closed`] at speed `u` [m/s] and `f_hz` [Hz].
    fn closed(&self, u: f64, f_hz: f64) -> Closed {
        let Params {
            m,
            a,
            b,
            c1,
            c2,
            izz,
            ..
        } = self.p;
        let q = self.roll;
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        let (l1, l2) = match self.k {
            Some(k) => (
                1.0 / (1.0 + s * (c1 / (k * u))),
                1.0 / (1.0 + s * (c2 / (k * u))),
            ),
            None => (Complex64::from(1.0), Complex64::from(1.0)),
        };
        let (g1, g2) = (l1 * c1, l2 * c2);
        let (e1, e2) = (l1 * q.e1, l2 * q.e2);
        let mh = q.ms * q.h;
        let mm = [
            [
                s * m + (g1 + g2) / u,
                (g1 * a - g2 * b) / u + m * u,
                -(s * s) * mh - e1 - e2,
            ],
            [
                (g1 * a - g2 * b) / u,
                s * izz + (g1 * (a * a) + g2 * (b * b)) / u,
                -e1 * a + e2 * b,
            ],
            [
                -s * mh,
                Complex64::from(-mh * u),
                s * s * q.ixx + s * q.d_phi + q.net_stiffness(),
            ],
        ];
        Closed {
            s,
            l: [l1, l2],
            g: [g1, g2],
            e: [e1, e2],
            mm,
        }
    }
}

impl RollModel {
    /// Simulated (a_y, r, φ) of the steering-wheel input `delta_s` [rad] sampled every
    /// `dt` [s] at `speed` (the state-space system of [`RollModel::state_space`] at each
    /// speed, discretised exactly with a first-order hold of the input, from rest).
    pub fn simulate(
        &self,
        delta_s: &[f64],
        dt: f64,
        speed: &crate::lti::drive::Speed,
    ) -> [Vec<f64>; 3] {
        let mut y =
            crate::lti::drive::simulate_scheduled(|u| self.state_space(u), delta_s, dt, speed);
        let phi = y.remove(PHI);
        let r = y.remove(R);
        let ay = y.remove(AY);
        [ay, r, phi]
    }
}

/// Cramer's rule for a 3 × 3 complex system.
fn solve3(m: &[[Complex64; 3]; 3], r: &[Complex64; 3]) -> [Complex64; 3] {
    let det = |c: &[[Complex64; 3]; 3]| {
        c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1])
            - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0])
            + c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0])
    };
    let d = det(m);
    let mut out = [Complex64::from(0.0); 3];
    for (j, o) in out.iter_mut().enumerate() {
        let mut c = *m;
        for i in 0..3 {
            c[i][j] = r[i];
        }
        *o = det(&c) / d;
    }
    out
}

/// A parameter of [`RollModel`] that [`RollModel::frequency_response_jacobian`]
/// differentiates by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollParam {
    /// Yaw inertia I_zz [kg m²].
    Izz,
    /// Relaxation stiffness k [N/m] (the model must have relaxation).
    K,
    /// Roll stiffness K_φ [N m/rad].
    KPhi,
    /// Roll damping D_φ [N m s/rad].
    DPhi,
    /// Roll steer of the front axle e1 [N/rad].
    E1,
}

/// Tangent of the closed form's intermediate quantities with respect to one parameter:
/// g_i = L_i C_i, ε_i = L_i e_i, I_zz, K_φ − m_s g h and D_φ.
#[derive(Clone, Copy, Default)]
struct Tangent {
    g1: Complex64,
    g2: Complex64,
    e1: Complex64,
    e2: Complex64,
    izz: f64,
    net: f64,
    d_phi: f64,
}

impl RollModel {
    /// The frequency responses of [`RollModel::frequency_response`] and their derivatives
    /// with respect to each of `by`, in closed form: with M x = b the 3 × 3 system
    /// (x = (v, r, φ)), dx = M⁻¹(db − dM x), and d(a_y) from the tyre forces
    /// F_1 = g_1(δ − (v + a r)/u) + ε_1 φ, F_2 = −g_2 (v − b r)/u + ε_2 φ, where
    /// g_i = L_i C_i, ε_i = L_i e_i and L_i = 1/(1 + s C_i/(k u)) (1 without relaxation):
    /// dL_i/dk = L_i² s C_i/(k² u). Units as the responses per unit of each parameter.
    pub fn frequency_response_jacobian(
        &self,
        u: f64,
        f_hz: f64,
        by: &[RollParam],
    ) -> ([Complex64; 3], Vec<[Complex64; 3]>) {
        let Params {
            m,
            a,
            b,
            c1,
            c2,
            is,
            ..
        } = self.p;
        let q = self.roll;
        let Closed {
            s,
            l: [l1, l2],
            g: [g1, g2],
            e: [e1, e2],
            mm,
        } = self.closed(u, f_hz);
        let delta = 1.0 / is;
        let inv = inverse3(&mm);
        let mul = |v: &[Complex64; 3]| -> [Complex64; 3] {
            std::array::from_fn(|i| inv[i][0] * v[0] + inv[i][1] * v[1] + inv[i][2] * v[2])
        };
        let [v, r, phi] = mul(&[g1 * delta, g1 * (a * delta), Complex64::from(0.0)]);
        let f1 = g1 * (delta - (v + r * a) / u) + e1 * phi;
        let f2 = -g2 * ((v - r * b) / u) + e2 * phi;
        let h = [(f1 + f2) / m, r, phi];
        let jac = by
            .iter()
            .map(|w| {
                let t = match w {
                    RollParam::Izz => Tangent {
                        izz: 1.0,
                        ..Tangent::default()
                    },
                    RollParam::K => {
                        let k = self.k.unwrap_or(f64::INFINITY);
                        let (d1, d2) = (
                            l1 * l1 * s * (c1 / (k * k * u)),
                            l2 * l2 * s * (c2 / (k * k * u)),
                        );
                        Tangent {
                            g1: d1 * c1,
                            g2: d2 * c2,
                            e1: d1 * q.e1,
                            e2: d2 * q.e2,
                            ..Tangent::default()
                        }
                    }
                    RollParam::KPhi => Tangent {
                        net: 1.0,
                        ..Tangent::default()
                    },
                    RollParam::DPhi => Tangent {
                        d_phi: 1.0,
                        ..Tangent::default()
                    },
                    RollParam::E1 => Tangent {
                        e1: l1,
                        ..Tangent::default()
                    },
                };
                let dm = [
                    [(t.g1 + t.g2) / u, (t.g1 * a - t.g2 * b) / u, -t.e1 - t.e2],
                    [
                        (t.g1 * a - t.g2 * b) / u,
                        s * t.izz + (t.g1 * (a * a) + t.g2 * (b * b)) / u,
                        -t.e1 * a + t.e2 * b,
                    ],
                    [
                        Complex64::from(0.0),
                        Complex64::from(0.0),
                        s * t.d_phi + t.net,
                    ],
                ];
                let x = [v, r, phi];
                let db = [t.g1 * delta, t.g1 * (a * delta), Complex64::from(0.0)];
                let rhs: [Complex64; 3] = std::array::from_fn(|i| {
                    db[i] - (dm[i][0] * x[0] + dm[i][1] * x[1] + dm[i][2] * x[2])
                });
                let [dv, dr, dphi] = mul(&rhs);
                let df1 = t.g1 * (delta - (v + r * a) / u) - g1 * ((dv + dr * a) / u)
                    + t.e1 * phi
                    + e1 * dphi;
                let df2 =
                    -t.g2 * ((v - r * b) / u) - g2 * ((dv - dr * b) / u) + t.e2 * phi + e2 * dphi;
                [(df1 + df2) / m, dr, dphi]
            })
            .collect();
        (h, jac)
    }
}

/// Inverse of a 3 × 3 complex matrix by its adjugate.
fn inverse3(m: &[[Complex64; 3]; 3]) -> [[Complex64; 3]; 3] {
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    std::array::from_fn(|i| std::array::from_fn(|j| c(j, i) / det))
}
