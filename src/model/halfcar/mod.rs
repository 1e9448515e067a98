//! The half-car ride model (exercise part 1): the left half of a vehicle body with pitch, two
//! unsprung masses, linear springs, dampers and tyres, with gravity and optional preload.
//!
//! **Coordinates** (ISO 8855: x forward, z up; pitch θ positive nose DOWN, a rotation about
//! the y axis that points left). All displacements are measured from the geometry at t = 0:
//!
//! | state | meaning | unit |
//! |---|---|---|
//! | z_s | body CG vertical displacement, up | m |
//! | θ | body pitch angle, nose down | rad |
//! | z_u1, z_u2 | front / rear unsprung mass displacement, up | m |
//!
//! Body points above the axles: z_1 = z_s − a θ (front, a ahead of the CG) and
//! z_2 = z_s + b θ (rear, b behind). Road heights under the tyres: z_r1(t) = z_r(x(t)) and
//! z_r2(t) = z_r(x(t) − L). **Deflections are positive in compression**: suspension
//! d_si = z_ui − z_i, tyre d_ti = z_ri − z_ui. Forces, positive pushing the bodies apart:
//!
//! ```text
//!   F_si = P_si + k_si d_si + d_si ḋ_si          (spring + damper, suspension i)
//!   F_ti = P_ti + k_t d_ti                        (tyre; ≥ 0 when contact is unilateral)
//! ```
//!
//! with preloads P_s1 = m_s g b/L, P_s2 = m_s g a/L, P_ti = P_si + m_ui g (with preload) or
//! zero (without: the springs start at their free length and the car settles under gravity).
//!
//! **Equations of motion** (the exercise's item 1b):
//!
//! ```text
//!   m_s z̈_s  =  F_s1 + F_s2 − m_s g
//!   I_y θ̈    = −a F_s1 + b F_s2
//!   m_u1 z̈_u1 = F_t1 − F_s1 − m_u1 g
//!   m_u2 z̈_u2 = F_t2 − F_s2 − m_u2 g
//! ```
//!
//! As a linear state-space system x = (z_s, θ, z_u1, z_u2, ż_s, θ̇, ż_u1, ż_u2),
//! u = (z_r1, z_r2, 1): the third input carries gravity and the preloads, so that one exact
//! discretisation covers flat road, steps and measured roads. Built in one place,
//! [`HalfCar::state_space`], and used by every command.
//!
//! **Signal flow** (the block diagram of item 1c): [`SIGNAL_FLOW`], laid out like the car —
//! front on the left, rear on the right, body on top, road at the bottom.

pub mod drive;
pub mod modes;

use crate::lti::StateSpace;
use nalgebra::DMatrix;
use serde::Serialize;

/// The half-car of exercise part 1: `data/halfcar.toml`, section `[halfcar]`.
#[derive(Clone, Debug, serde::Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HalfCarParams {
    /// Wheelbase L [m].
    pub wheelbase: f64,
    /// Mass measured under the front left tyre (sprung + unsprung) [kg].
    pub corner_mass_front: f64,
    /// Mass measured under the rear left tyre (sprung + unsprung) [kg].
    pub corner_mass_rear: f64,
    /// Pitch moment of inertia of the (half) body I_y [kg m²].
    pub pitch_inertia: f64,
    /// Front unsprung mass m_a1 [kg].
    pub unsprung_mass_front: f64,
    /// Rear unsprung mass m_a2 [kg].
    pub unsprung_mass_rear: f64,
    /// Front suspension spring stiffness k_s1 [N/m].
    pub spring_front: f64,
    /// Rear suspension spring stiffness k_s2 [N/m].
    pub spring_rear: f64,
    /// Front suspension damping d_s1 [N s/m].
    pub damper_front: f64,
    /// Rear suspension damping d_s2 [N s/m].
    pub damper_rear: f64,
    /// Vertical tyre stiffness k_t [N/m], front and rear.
    pub tyre_stiffness: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
}

/// The signal-flow diagram of the model (item 1c): front left, rear right, body on top.
pub const SIGNAL_FLOW: &str = r#"                ┌────────────── body: m_s z̈_s = ΣF_s − m_s g,  I_y θ̈ = −a F_s1 + b F_s2 ──────────────┐
                │   z_1 = z_s − aθ  ▲ F_s1                                  F_s2 ▲  z_2 = z_s + bθ     │
                └──────────┬────────┼───────────────────────────────────────────┼────────┬───────────┘
                           ▼        │                                           │        ▼
       d_s1 = z_u1 − z_1 ─► [k_s1, d_s1] ─► F_s1                F_s2 ◄─ [k_s2, d_s2] ◄─ d_s2 = z_u2 − z_2
                           ▲        │                                           │        ▲
       ┌───────────────────┴────────▼──────┐                 ┌──────────────────▼────────┴───────────┐
       │ front wheel: m_u1 z̈_u1 = F_t1 − F_s1 − m_u1 g │   │ rear wheel: m_u2 z̈_u2 = F_t2 − F_s2 − m_u2 g │
       └───────────────────▲───────────────┘                 └──────────────────▲────────────────────┘
             F_t1 = k_t (z_r1 − z_u1) [≥ 0]                        F_t2 = k_t (z_r2 − z_u2) [≥ 0]
                           ▲                                                    ▲
                 road z_r(x(t)) ───────────── delay L/V ──────────────► z_r(x(t) − L)"#;

/// Number of states.
pub const NX: usize = 8;

/// Output channels of [`HalfCar::state_space`], in order.
pub const OUTPUTS: [&str; 16] = [
    "body CG acceleration [m/s²]",
    "pitch acceleration [rad/s²]",
    "front unsprung acceleration [m/s²]",
    "rear unsprung acceleration [m/s²]",
    "front body (sprung) acceleration [m/s²]",
    "rear body (sprung) acceleration [m/s²]",
    "front suspension deflection [m]",
    "rear suspension deflection [m]",
    "front tyre deflection [m]",
    "rear tyre deflection [m]",
    "front tyre force [N]",
    "rear tyre force [N]",
    "body CG position [m]",
    "pitch angle [rad]",
    "front suspension force [N]",
    "rear suspension force [N]",
];

/// Output indices.
#[allow(missing_docs)]
pub mod out {
    pub const ACC_CG: usize = 0;
    pub const ACC_PITCH: usize = 1;
    pub const ACC_U1: usize = 2;
    pub const ACC_U2: usize = 3;
    pub const ACC_S1: usize = 4;
    pub const ACC_S2: usize = 5;
    pub const DEF_S1: usize = 6;
    pub const DEF_S2: usize = 7;
    pub const DEF_T1: usize = 8;
    pub const DEF_T2: usize = 9;
    pub const FT1: usize = 10;
    pub const FT2: usize = 11;
    pub const Z_CG: usize = 12;
    pub const PITCH: usize = 13;
    pub const FS1: usize = 14;
    pub const FS2: usize = 15;
}

/// Derived quantities of item 1a.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Static {
    /// Sprung mass of the half vehicle m_s [kg].
    pub m_s: f64,
    /// CG to front axle a [m].
    pub a: f64,
    /// CG to rear axle b [m].
    pub b: f64,
    /// Sprung mass carried by the front / rear suspension [kg].
    pub sprung_front: f64,
    /// Rear.
    pub sprung_rear: f64,
    /// Static suspension (spring) forces = spring preloads, front / rear [N].
    pub spring_preload_front: f64,
    /// Rear.
    pub spring_preload_rear: f64,
    /// Static tyre forces = tyre preloads, front / rear [N].
    pub tyre_preload_front: f64,
    /// Rear.
    pub tyre_preload_rear: f64,
    /// Static spring deflections without preload [m].
    pub spring_deflection_front: f64,
    /// Rear.
    pub spring_deflection_rear: f64,
    /// Static tyre deflections without preload [m].
    pub tyre_deflection_front: f64,
    /// Rear.
    pub tyre_deflection_rear: f64,
    /// Settled CG displacement without preload [m] (negative: down).
    pub z_cg: f64,
    /// Settled pitch angle without preload [rad] (nose down positive).
    pub pitch: f64,
}

/// The half car with its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct HalfCar {
    /// Parameters.
    pub p: HalfCarParams,
    /// Springs and tyres carry their static loads at t = 0.
    pub preload: bool,
}

impl HalfCar {
    /// A half car.
    pub fn new(p: HalfCarParams, preload: bool) -> Self {
        HalfCar { p, preload }
    }

    /// Item 1a: sprung mass, CG location, preloads and static deflections.
    pub fn statics(&self) -> Static {
        let p = &self.p;
        let g = p.gravity;
        let sf = p.corner_mass_front - p.unsprung_mass_front;
        let sr = p.corner_mass_rear - p.unsprung_mass_rear;
        let m_s = sf + sr;
        let a = p.wheelbase * sr / m_s;
        let b = p.wheelbase * sf / m_s;
        let fs1 = m_s * g * b / p.wheelbase;
        let fs2 = m_s * g * a / p.wheelbase;
        let ft1 = fs1 + p.unsprung_mass_front * g;
        let ft2 = fs2 + p.unsprung_mass_rear * g;
        let dt1 = ft1 / p.tyre_stiffness;
        let dt2 = ft2 / p.tyre_stiffness;
        let ds1 = fs1 / p.spring_front;
        let ds2 = fs2 / p.spring_rear;
        let z1 = -(dt1 + ds1);
        let z2 = -(dt2 + ds2);
        Static {
            m_s,
            a,
            b,
            sprung_front: sf,
            sprung_rear: sr,
            spring_preload_front: fs1,
            spring_preload_rear: fs2,
            tyre_preload_front: ft1,
            tyre_preload_rear: ft2,
            spring_deflection_front: ds1,
            spring_deflection_rear: ds2,
            tyre_deflection_front: dt1,
            tyre_deflection_rear: dt2,
            z_cg: (b * z1 + a * z2) / p.wheelbase,
            pitch: (z2 - z1) / p.wheelbase,
        }
    }

    /// The state-space model: inputs (z_r1, z_r2, 1), outputs [`OUTPUTS`].
    pub fn state_space(&self) -> StateSpace {
        let p = &self.p;
        let st = self.statics();
        let (a, b, g) = (st.a, st.b, p.gravity);
        let (ms, iy, m1, m2) = (
            st.m_s,
            p.pitch_inertia,
            p.unsprung_mass_front,
            p.unsprung_mass_rear,
        );
        let (k1, k2, c1, c2, kt) = (
            p.spring_front,
            p.spring_rear,
            p.damper_front,
            p.damper_rear,
            p.tyre_stiffness,
        );
        let (ps1, ps2, pt1, pt2) = if self.preload {
            (
                st.spring_preload_front,
                st.spring_preload_rear,
                st.tyre_preload_front,
                st.tyre_preload_rear,
            )
        } else {
            (0.0, 0.0, 0.0, 0.0)
        };
        // Force rows as functions of (x, u): F = fx·x + fu·u.
        // d_s1 = z_u1 − z_s + a θ, ḋ_s1 likewise with velocities.
        let mut fs1 = [0.0; 11];
        fs1[0] = -k1;
        fs1[1] = k1 * a;
        fs1[2] = k1;
        fs1[4] = -c1;
        fs1[5] = c1 * a;
        fs1[6] = c1;
        fs1[10] = ps1;
        let mut fs2 = [0.0; 11];
        fs2[0] = -k2;
        fs2[1] = -k2 * b;
        fs2[3] = k2;
        fs2[4] = -c2;
        fs2[5] = -c2 * b;
        fs2[7] = c2;
        fs2[10] = ps2;
        let mut ft1 = [0.0; 11];
        ft1[2] = -kt;
        ft1[8] = kt;
        ft1[10] = pt1;
        let mut ft2 = [0.0; 11];
        ft2[3] = -kt;
        ft2[9] = kt;
        ft2[10] = pt2;
        let row = |f: &dyn Fn(usize) -> f64| -> [f64; 11] {
            let mut r = [0.0; 11];
            for (i, v) in r.iter_mut().enumerate() {
                *v = f(i);
            }
            r
        };
        // Gravity acts through the constant third input.
        let grav = |i: usize| if i == 10 { -g } else { 0.0 };
        let zs_dd = row(&|i| (fs1[i] + fs2[i]) / ms + grav(i));
        let th_dd = row(&|i| (-a * fs1[i] + b * fs2[i]) / iy);
        let u1_dd = row(&|i| (ft1[i] - fs1[i]) / m1 + grav(i));
        let u2_dd = row(&|i| (ft2[i] - fs2[i]) / m2 + grav(i));
        let mut am = DMatrix::zeros(NX, NX);
        let mut bm = DMatrix::zeros(NX, 3);
        for i in 0..4 {
            am[(i, i + 4)] = 1.0;
        }
        for (r, acc) in [zs_dd, th_dd, u1_dd, u2_dd].iter().enumerate() {
            for j in 0..NX {
                am[(4 + r, j)] = acc[j];
            }
            for j in 0..3 {
                bm[(4 + r, j)] = acc[8 + j];
            }
        }
        // Outputs.
        let no = OUTPUTS.len();
        let mut cm = DMatrix::zeros(no, NX);
        let mut dm = DMatrix::zeros(no, 3);
        let mut set = |o: usize, r: &[f64; 11]| {
            for j in 0..NX {
                cm[(o, j)] = r[j];
            }
            for j in 0..3 {
                dm[(o, j)] = r[8 + j];
            }
        };
        set(out::ACC_CG, &zs_dd);
        set(out::ACC_PITCH, &th_dd);
        set(out::ACC_U1, &u1_dd);
        set(out::ACC_U2, &u2_dd);
        set(out::ACC_S1, &row(&|i| zs_dd[i] - a * th_dd[i]));
        set(out::ACC_S2, &row(&|i| zs_dd[i] + b * th_dd[i]));
        let mut ds1 = [0.0; 11];
        ds1[0] = -1.0;
        ds1[1] = a;
        ds1[2] = 1.0;
        set(out::DEF_S1, &ds1);
        let mut ds2 = [0.0; 11];
        ds2[0] = -1.0;
        ds2[1] = -b;
        ds2[3] = 1.0;
        set(out::DEF_S2, &ds2);
        let mut dt1 = [0.0; 11];
        dt1[2] = -1.0;
        dt1[8] = 1.0;
        set(out::DEF_T1, &dt1);
        let mut dt2 = [0.0; 11];
        dt2[3] = -1.0;
        dt2[9] = 1.0;
        set(out::DEF_T2, &dt2);
        set(out::FT1, &ft1);
        set(out::FT2, &ft2);
        let mut zc = [0.0; 11];
        zc[0] = 1.0;
        set(out::Z_CG, &zc);
        let mut th = [0.0; 11];
        th[1] = 1.0;
        set(out::PITCH, &th);
        set(out::FS1, &fs1);
        set(out::FS2, &fs2);
        StateSpace::new(am, bm, cm, dm)
    }

    /// The nonlinear derivative with unilateral tyre contact (F_t ≥ 0): states as above,
    /// road heights `zr` = (z_r1, z_r2). Returns (ẋ, tyre forces).
    pub fn deriv_unilateral(
        &self,
        ss: &StateSpace,
        x: &[f64],
        zr: [f64; 2],
    ) -> (Vec<f64>, [f64; 2]) {
        // Linear tyre forces from the output rows, clipped at zero; the difference to the
        // linear force enters the unsprung-mass equations.
        let u = [zr[0], zr[1], 1.0];
        let lin = |o: usize| {
            (0..NX).map(|j| ss.c[(o, j)] * x[j]).sum::<f64>()
                + (0..3).map(|j| ss.d[(o, j)] * u[j]).sum::<f64>()
        };
        let f1 = lin(out::FT1);
        let f2 = lin(out::FT2);
        let mut dx: Vec<f64> = (0..NX)
            .map(|i| {
                (0..NX).map(|j| ss.a[(i, j)] * x[j]).sum::<f64>()
                    + (0..3).map(|j| ss.b[(i, j)] * u[j]).sum::<f64>()
            })
            .collect();
        let c1 = f1.max(0.0);
        let c2 = f2.max(0.0);
        dx[6] += (c1 - f1) / self.p.unsprung_mass_front;
        dx[7] += (c2 - f2) / self.p.unsprung_mass_rear;
        (dx, [c1, c2])
    }
}
