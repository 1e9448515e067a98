//! The proving ground's mounted sensors: what an IMU, an optical slip sensor and the car's
//! steering-angle sensor record of the reference vehicle's motion when they are not at the
//! CG, not levelled, filtered, late and quantised. Pure functions of the simulated motion.
//!
//! Axes and signs (ISO 8855): x forward, y left, z up. The yaw frame is road-parallel and
//! turns with the car at r; the body frame is the yaw frame rolled by φ about its x axis, φ
//! positive right side down (outward in a left turn, as [`super::vehicle`] integrates it).
//! The reference vehicle has no pitch and no heave, so the body's angular velocity in yaw-
//! frame components is exactly ω = (φ̇, 0, r), and its inertial angular acceleration is
//! α = (φ̈, r φ̇, ṙ).
//!
//! **Positions.** Sensor positions are given from the centre of the front axle at ground
//! level, body axes, in m. The lever arm from a case's CG is ρ = (x + a, y, z − h_cg), a the
//! CG behind the front axle; in the yaw frame it is ρ' = R_x(φ) ρ:
//! ρ'_x = ρ_x, ρ'_y = ρ_y cos φ − ρ_z sin φ, ρ'_z = ρ_y sin φ + ρ_z cos φ.
//!
//! **Accelerometer** at ρ (exact rigid-body kinematics, no small-angle approximation):
//!
//! ```text
//!   a_P = a_CG + α × ρ' + ω × (ω × ρ'),   a_CG = (u̇ − v r, v̇ + u r, 0)   [yaw frame]
//!   a_P,y = a_y + ṙ ρ'_x − φ̈ ρ'_z − (φ̇² + r²) ρ'_y
//!   a_P,z = φ̈ ρ'_y − r φ̇ ρ'_x + r φ̇ ρ'_x − φ̇² ρ'_z = φ̈ ρ'_y − φ̇² ρ'_z
//!   f = a_P + (0, 0, g)                                   (specific force)
//!   body-fixed:  a_y,s = f_y cos φ + f_z sin φ            (≈ a_y cos φ + g sin φ + …)
//!   levelled:    a_y,s = a_P,y
//! ```
//!
//! **Gyro**: body-fixed r_s = ω · z_body = r cos φ; levelled r_s = r.
//!
//! **Slip sensor** (optical, body-fixed, e.g. a Correvit on the bumper) at ρ_s: the ground
//! velocity of its point, v_P = (u, v, 0) + ω × ρ'_s = (u − r ρ'_y, v + r ρ'_x − φ̇ ρ'_z,
//! φ̇ ρ'_y), in its own (body) axes v_b = (v_P,x, v_P,y cos φ + v_P,z sin φ); it records
//! β_s = atan2(v_b,y, v_b,x) and the speed channel vx = v_b,x. At the CG of a car that does
//! not roll this is the CG's β.
//!
//! **Roll**: the IMU's attitude φ (independent of its position).
//!
//! **Filters**: a per-channel Butterworth low-pass of order n and cut-off f_c, the bilinear
//! transform of the analogue prototype with the cut-off pre-warped, applied causally at the
//! simulation's internal step h (500 Hz for the standard 5 sub-steps) before sampling, as
//! the sensor's analogue anti-alias filter acts before its converter. Its magnitude is
//! |H(e^{jωh})| = 1/√(1 + (tan(ωh/2)/tan(ω_c h/2))^{2n}): −3 dB at f_c exactly, within
//! 0.1% of the analogue filter's below f_c/5 for h = 2 ms and f_c ≤ 30 Hz. Each section
//! starts in its steady state of the first input value (the record starts steady).
//!
//! **Delays**: positive d = the channel arrives late: recorded x(t) = x_f(t − d), x_f the
//! filtered channel, linearly interpolated on the internal step (exact when d is a
//! multiple of h); before the record's start the first value is held.
//!
//! **Quantisation** of δ_s, the steering-WHEEL angle in vdyn (δ_s = i_s δ): the recorded
//! value, noise and offset included, rounded to the nearest multiple of the step.

use std::collections::BTreeMap;

// Gravity [m/s²].
use super::vehicle::G;

/// The recorded channels a filter or delay can name.
pub const CHANNELS: [&str; 6] = ["vx", "ay", "r", "delta_s", "beta", "roll"];

/// The true motion at every internal step of a simulation (the fine grid the sensors see).
#[derive(Clone, Debug, Default)]
pub struct Fine {
    /// Internal step [s] (0 until the first sample).
    pub h: f64,
    /// Internal steps per recorded sample.
    pub per_sample: usize,
    /// Forward and lateral velocity of the CG in the yaw frame [m/s].
    pub u: Vec<f64>,
    /// Lateral velocity [m/s].
    pub v: Vec<f64>,
    /// Yaw velocity [rad/s].
    pub r: Vec<f64>,
    /// Yaw acceleration [rad/s²].
    pub r_dot: Vec<f64>,
    /// Lateral acceleration of the CG, v̇ + u r [m/s²].
    pub ay: Vec<f64>,
    /// Roll angle [rad].
    pub phi: Vec<f64>,
    /// Roll rate [rad/s].
    pub phi_dot: Vec<f64>,
    /// Roll acceleration [rad/s²].
    pub phi_ddot: Vec<f64>,
    /// Steering-wheel angle [rad].
    pub delta_s: Vec<f64>,
}

/// The motion at one instant, as the sensor transforms need it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Motion {
    /// CG forward velocity [m/s].
    pub u: f64,
    /// CG lateral velocity [m/s].
    pub v: f64,
    /// Yaw velocity [rad/s].
    pub r: f64,
    /// Yaw acceleration [rad/s²].
    pub r_dot: f64,
    /// CG lateral acceleration [m/s²].
    pub ay: f64,
    /// Roll angle [rad].
    pub phi: f64,
    /// Roll rate [rad/s].
    pub phi_dot: f64,
    /// Roll acceleration [rad/s²].
    pub phi_ddot: f64,
}

impl Fine {
    /// Drops every point from sample `n` on.
    pub fn truncate(&mut self, n: usize) {
        let k = n * self.per_sample;
        for c in [
            &mut self.u,
            &mut self.v,
            &mut self.r,
            &mut self.r_dot,
            &mut self.ay,
            &mut self.phi,
            &mut self.phi_dot,
            &mut self.phi_ddot,
            &mut self.delta_s,
        ] {
            c.truncate(k);
        }
    }

    /// Appends one point.
    pub fn push(&mut self, m: Motion, delta_s: f64) {
        self.u.push(m.u);
        self.v.push(m.v);
        self.r.push(m.r);
        self.r_dot.push(m.r_dot);
        self.ay.push(m.ay);
        self.phi.push(m.phi);
        self.phi_dot.push(m.phi_dot);
        self.phi_ddot.push(m.phi_ddot);
        self.delta_s.push(delta_s);
    }

    /// The motion at point `i`.
    pub fn at(&self, i: usize) -> Motion {
        Motion {
            u: self.u[i],
            v: self.v[i],
            r: self.r[i],
            r_dot: self.r_dot[i],
            ay: self.ay[i],
            phi: self.phi[i],
            phi_dot: self.phi_dot[i],
            phi_ddot: self.phi_ddot[i],
        }
    }
}

/// A Butterworth low-pass of one channel.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct FilterSpec {
    /// Order n (1 to [`FILTER_ORDER_MAX`]).
    pub order: usize,
    /// Cut-off frequency f_c [Hz] (−3 dB).
    pub cutoff_hz: f64,
}

/// Highest filter order accepted.
pub const FILTER_ORDER_MAX: usize = 8;

/// The mounting of one case: lever arms from its CG and the channels' filters and delays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mounting {
    /// IMU lever arm ρ from the CG, body axes [m].
    pub imu: [f64; 3],
    /// The IMU rolls with the body (else it is levelled to the road).
    pub imu_body_fixed: bool,
    /// Slip-sensor lever arm from the CG, body axes [m].
    pub slip: [f64; 3],
    /// Low-pass filter per channel.
    pub filters: BTreeMap<String, FilterSpec>,
    /// Delay per channel [s], positive = late.
    pub delays: BTreeMap<String, f64>,
    /// Quantisation step of δ_s [rad] (0: none).
    pub quantisation_delta_s: f64,
}

/// The lever arm from the CG of a position measured from the front axle's centre at ground
/// level: (x + a, y, z − h_cg).
pub fn lever_arm(position: [f64; 3], a: f64, h_cg: f64) -> [f64; 3] {
    [position[0] + a, position[1], position[2] - h_cg]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// ρ' = R_x(φ) ρ: a body-axes vector in the yaw frame.
fn rolled(rho: [f64; 3], phi: f64) -> [f64; 3] {
    let (s, c) = phi.sin_cos();
    [rho[0], rho[1] * c - rho[2] * s, rho[1] * s + rho[2] * c]
}

/// The lateral accelerometer reading at lever arm `rho` (module doc).
pub fn accelerometer_y(m: &Motion, rho: [f64; 3], body_fixed: bool) -> f64 {
    let rp = rolled(rho, m.phi);
    let w = [m.phi_dot, 0.0, m.r];
    let alpha = [m.phi_ddot, m.r * m.phi_dot, m.r_dot];
    let t1 = cross(alpha, rp);
    let t2 = cross(w, cross(w, rp));
    let ay = m.ay + t1[1] + t2[1];
    if !body_fixed {
        return ay;
    }
    let fz = G + t1[2] + t2[2];
    let (s, c) = m.phi.sin_cos();
    ay * c + fz * s
}

/// The yaw-rate gyro's reading (module doc).
pub fn gyro_r(m: &Motion, body_fixed: bool) -> f64 {
    if body_fixed {
        m.r * m.phi.cos()
    } else {
        m.r
    }
}

/// The slip sensor's speed and side-slip reading at lever arm `rho` (module doc).
pub fn slip_sensor(m: &Motion, rho: [f64; 3]) -> (f64, f64) {
    let rp = rolled(rho, m.phi);
    let w = [m.phi_dot, 0.0, m.r];
    let rel = cross(w, rp);
    let vp = [m.u + rel[0], m.v + rel[1], rel[2]];
    let (s, c) = m.phi.sin_cos();
    let vby = vp[1] * c + vp[2] * s;
    (vp[0], vby.atan2(vp[0]))
}

/// A cascade of second-order (and one first-order) sections, direct form II transposed.
#[derive(Clone, Debug)]
pub struct Butterworth {
    /// Per section (b0, b1, b2, a1, a2), a0 = 1.
    pub sections: Vec<[f64; 5]>,
}

impl Butterworth {
    /// The digital Butterworth low-pass of `order` and cut-off `fc` [Hz] at step `h` [s]
    /// (bilinear transform, pre-warped cut-off). `fc` must lie below 1/(2h).
    pub fn new(order: usize, fc: f64, h: f64) -> Self {
        let k = 2.0 / h;
        let wa = k * (std::f64::consts::PI * fc * h).tan();
        let mut sections = Vec::new();
        for i in 0..order / 2 {
            // Pole pair of the prototype: s² + 2ζ s + 1, ζ = sin((2i+1)π/(2n)).
            let zeta = ((2 * i + 1) as f64 * std::f64::consts::PI / (2 * order) as f64).sin();
            let a0 = k * k + 2.0 * zeta * wa * k + wa * wa;
            let b = wa * wa / a0;
            sections.push([
                b,
                2.0 * b,
                b,
                2.0 * (wa * wa - k * k) / a0,
                (k * k - 2.0 * zeta * wa * k + wa * wa) / a0,
            ]);
        }
        if order % 2 == 1 {
            let a0 = k + wa;
            sections.push([wa / a0, wa / a0, 0.0, (wa - k) / a0, 0.0]);
        }
        Butterworth { sections }
    }

    /// Filters `x` causally, each section starting in its steady state of x[0].
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        let Some(&x0) = x.first() else {
            return y;
        };
        for &[b0, b1, b2, a1, a2] in &self.sections {
            let mut s2 = (b2 - a2) * x0;
            let mut s1 = (b1 - a1) * x0 + s2;
            for v in y.iter_mut() {
                let xin = *v;
                let out = b0 * xin + s1;
                s1 = b1 * xin - a1 * out + s2;
                s2 = b2 * xin - a2 * out;
                *v = out;
            }
        }
        y
    }

    /// The complex gain at frequency `f` [Hz] for step `h` (for tests and documentation).
    pub fn gain(&self, f: f64, h: f64) -> num_complex::Complex64 {
        let z1 = num_complex::Complex64::from_polar(1.0, -2.0 * std::f64::consts::PI * f * h);
        self.sections
            .iter()
            .map(|&[b0, b1, b2, a1, a2]| {
                (b0 + b1 * z1 + b2 * z1 * z1) / (1.0 + a1 * z1 + a2 * z1 * z1)
            })
            .product()
    }
}

/// `x` on a grid of step `h` delayed by `d` ≥ 0 s: y(t) = x(t − d), linear between points,
/// the first value held before the start.
pub fn delay(x: &[f64], d: f64, h: f64) -> Vec<f64> {
    let q = d / h;
    let mut n = q.floor();
    let mut frac = q - n;
    // A delay that is a whole number of steps up to rounding is taken as exactly that.
    if frac > 1.0 - 1e-9 {
        n += 1.0;
        frac = 0.0;
    } else if frac < 1e-9 {
        frac = 0.0;
    }
    let n = n as usize;
    let at = |i: isize| x[i.max(0) as usize];
    (0..x.len() as isize)
        .map(|k| {
            let i = k - n as isize;
            if frac == 0.0 {
                at(i)
            } else {
                (1.0 - frac) * at(i) + frac * at(i - 1)
            }
        })
        .collect()
}

/// `x` rounded to the nearest multiple of `q` (unchanged when q = 0).
pub fn quantise(x: &[f64], q: f64) -> Vec<f64> {
    if q <= 0.0 {
        return x.to_vec();
    }
    x.iter().map(|v| (v / q).round() * q).collect()
}

/// The true (noise-free) recorded channels at the sample instants, in [`CHANNELS`] order
/// (vx, ay, r, delta_s, beta, roll), through the mounting `m`: sensor transforms on the
/// fine grid, then each channel's filter and delay, then every `per_sample`-th point.
pub fn record(fine: &Fine, m: &Mounting) -> [Vec<f64>; 6] {
    let n = fine.u.len();
    let mut vx = Vec::with_capacity(n);
    let mut ay = Vec::with_capacity(n);
    let mut r = Vec::with_capacity(n);
    let mut beta = Vec::with_capacity(n);
    for i in 0..n {
        let mo = fine.at(i);
        let (u, b) = slip_sensor(&mo, m.slip);
        vx.push(u);
        beta.push(b);
        ay.push(accelerometer_y(&mo, m.imu, m.imu_body_fixed));
        r.push(gyro_r(&mo, m.imu_body_fixed));
    }
    let chans = [vx, ay, r, fine.delta_s.clone(), beta, fine.phi.clone()];
    let mut out: [Vec<f64>; 6] = Default::default();
    for (k, (name, c)) in CHANNELS.iter().zip(chans).enumerate() {
        let f = match m.filters.get(*name) {
            Some(s) => Butterworth::new(s.order, s.cutoff_hz, fine.h).apply(&c),
            None => c,
        };
        let d = match m.delays.get(*name) {
            Some(&d) if d > 0.0 => delay(&f, d, fine.h),
            _ => f,
        };
        out[k] = d.into_iter().step_by(fine.per_sample.max(1)).collect();
    }
    out
}
