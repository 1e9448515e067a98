//! Measured handling channels corrected to the vehicle's reference point (the CG) in a frame
//! parallel to the road, from where the sensors sit and how late their channels arrive.
//!
//! Axes ISO 8855 (x forward, y left, z up); ρ = (ρx, ρy, ρz) is a sensor's position relative
//! to the CG [m]; φ the body's roll angle [rad], positive right side down (a left turn,
//! a_y > 0, rolls the body to φ > 0); p = φ̇ the roll rate [rad/s]; r the yaw rate [rad/s];
//! u = vx the forward speed [m/s]; g [m/s²]. The corrections, in the order applied:
//!
//! 1. **Known delays.** A channel recorded d late holds x(t) = x_true(t − d), so
//!    x_true(t_k) = x(t_k + d). Each channel is read at t_k + d_c, by linear interpolation
//!    between its two neighbouring samples (exact when d_c is a whole number of samples;
//!    otherwise a gain of cos(π f/f_s) at worst, 0.44% at 3 Hz and 100 Hz). Only the samples
//!    k for which every channel's t_k + d_c lies inside the record are kept: the record is
//!    shortened by ⌈max(d, 0) f_s⌉ samples at the end and ⌈max(−d, 0) f_s⌉ at the start,
//!    never padded.
//! 2. **Roll angle.** From the record's roll channel; without one, quasi-static from a roll
//!    gradient K = φ/a_y: a body-fixed accelerometer reads a_s ≈ a_y (1 + g K), so
//!    φ = K a_s/(1 + g K). p and ṗ are its derivatives (below).
//! 3. **Lever arm of the IMU.** A point at ρ on the rigid body turning at ω = (p, 0, r)
//!    accelerates at a_P = a_CG + ω̇ × ρ + ω × (ω × ρ), whose y component is
//!    a_P,y = a_CG,y + ṙ ρx − ṗ ρz − (r² + p²) ρy, so
//!    `a_y,CG = a_y,s − ṙ ρx + ṗ ρz + (r² + p²) ρy`
//!    (pitch, its rate and the vertical acceleration taken as zero). Without a roll angle the
//!    p terms are left out.
//! 4. **Body-fixed accelerometer to the road frame.** The body's y axis is (0, cos φ, sin φ)
//!    in road axes and the specific force is (a_x, a_y, a_z + g), so the sensor reads
//!    a_y cos φ + (a_z + g) sin φ; with a_z = 0 (a flat road, the body's heave neglected),
//!    `a_y,road = (a_y,s − g sin φ)/cos φ`. sin and cos are kept whole (no small-angle
//!    expansion); the neglected a_z sin φ is of order ż̈ φ. A body-fixed yaw gyro reads
//!    r cos φ (the roll axis taken horizontal), so `r = r_s / cos φ`. A levelled IMU needs
//!    neither.
//! 5. **Slip sensor to the CG.** Its velocity is v_CG + ω × ρ_s: forward u − r ρy, lateral
//!    v + r ρx − p ρz; the optical sensor is fixed to the body, whose y axis is rolled by φ,
//!    so it reads tan β_s = (v + r ρx − p ρz) cos φ/(u − r ρy), and
//!    `β = atan{[tan β_s (u − r ρy)/cos φ − r ρx + p ρz] / u}` (φ = 0 without a roll angle;
//!    the body's vertical velocity at the sensor, p ρy, times sin φ is neglected). The
//!    tangents are kept: with β_s − β ≈ ρx/R = 0.05 rad on a 40 m circle, the small-angle
//!    form β_s − ρx r/u is 0.3% short of the shift, ±1.4·10⁻⁴ rad with the turn's sign,
//!    which moved the steady-state C1, C2 by −2%. Left uncorrected where u < [`MIN_SPEED`].
//!    vx is taken as measured at the CG.
//!
//! **Derivatives** ṙ, p, ṗ of the corrections are slopes at the centre of a least-squares
//! cubic through the 2M + 1 samples centred on each one, M = round([`CUBIC_HALF_WINDOW_S`]
//! f_s) ([`derivative_cubic`], zero phase). With d_j = x_{k+j} − x_{k−j} and
//! S_n = 2 Σ_{j=1..M} j^n: ẋ_k = f_s Σ_j c_j d_j, c_j = (S6 j − S4 j³)/(S2 S6 − S4²). Its gain
//! relative to jω is Σ_j 2 c_j sin(jωT)/ω: for M = 5 at 100 Hz 0.04% low at 2 Hz and 0.6% low
//! at 4 Hz, where the least-squares line used before (M = 3, [`derivative`]) is 1.8% and 7.2%
//! low. White noise σ on the channel gives σ f_s √(2 Σ c_j²) = 0.246 σ f_s on its derivative
//! (the line: 0.19 σ f_s). ṗ is the derivative of p. p and ṗ come from the roll angle
//! and take the wider window M = round([`ROLL_HALF_WINDOW_S`] f_s): ṗ is a second
//! derivative, whose white-noise gain falls as about M^-2.5 (1030 σ at M = 5, 460 σ at
//! M = 7, 190 σ at M = 10 for f_s = 100 Hz), while the gain of the two passes at 4 Hz,
//! where a random steer still drives roll, falls with it (0.988, 0.958, 0.855). Measured on
//! the bundled records (body-fixed IMU about 0.2 m below the CG, 0.05° of roll noise): with
//! M = 5 the noise in a_y, ρz ṗ, lowered the J-turn's model fits by 6-8 points; with M = 10
//! the in-band loss biased the unloaded car's noise-free k by +1.2%; M = 7 keeps k within
//! +0.33% / −0.12% (unloaded / loaded) and costs the J-turn fit about 2 points.
//! The first and last M samples hold the
//! value of the nearest full window: a shortened window's noise, which ṗ takes twice, would
//! otherwise put metres per second squared into a_y at the record's ends. The line's in-band
//! loss left 7% of the IMU's lever-arm terms in a_y at 4 Hz, a phase lead that the
//! frequency-response fit read as less tyre relaxation: the bundled unloaded car's k came
//! out +2.0% against its truth, −0.07% with the cubic (the loaded one +0.57%, −0.27%).
//!
//! [`derivative`] (the least-squares line, M = round([`SLOPE_HALF_WINDOW_S`] f_s)) has gain
//! 1 − (ωT)² Σj⁴/(6 Σj²) + … and noise σ/(T √(M(M+1)(2M+1)/3)) (19 σ f_s/100 for M = 3):
//! it smooths more and serves the steadiness test of [`crate::study::mounting`].

use crate::measurement::HandlingData;

/// Half-width of the least-squares line's window of [`derivative`] [s].
pub const SLOPE_HALF_WINDOW_S: f64 = 0.03;
/// Half-width of the least-squares cubic's window of [`derivative_cubic`] [s].
pub const CUBIC_HALF_WINDOW_S: f64 = 0.05;
/// Half-width of the cubic's window for the roll channel's p and ṗ [s] (module doc).
pub const ROLL_HALF_WINDOW_S: f64 = 0.07;
/// Below this forward speed [m/s] β is not corrected (r/u is undefined at rest).
pub const MIN_SPEED: f64 = 1.0;

/// A sensor's mounting relative to the CG.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mounting {
    /// The IMU (a_y, r, and roll when the roll channel is the IMU's): ρ [m] and whether its
    /// axes turn with the body.
    pub imu: Option<([f64; 3], bool)>,
    /// The slip sensor's ρ [m].
    pub slip: Option<[f64; 3]>,
    /// Delays to remove [s] of delta_s, ay, r, beta, roll, vx (positive: late).
    pub delays: [f64; 6],
    /// The roll gradient φ/a_y [rad/(m/s²)] to use without a roll channel.
    pub roll_gradient: Option<f64>,
    /// Gravity [m/s²].
    pub g: f64,
}

/// Where the roll angle of the corrections came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RollSource {
    /// The record's roll channel.
    Channel,
    /// Quasi-static from this roll gradient [rad/(m/s²)].
    Gradient(f64),
    /// None: a body-fixed accelerometer's roll is not corrected.
    Unknown,
    /// No correction needs it (a levelled IMU or none).
    NotNeeded,
}

/// What the corrections changed, at the sample of the largest corrected |a_y| (for a_y) and
/// at the largest |r| (for β).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    /// Samples dropped at the start and at the end by the delays.
    pub trimmed: (usize, usize),
    /// The roll angle used.
    pub roll: RollSource,
    /// Corrected a_y there [m/s²].
    pub ay: f64,
    /// The roll angle there [rad] (0 when unknown).
    pub phi: f64,
    /// Correction of a_y by the lever arm there [m/s²] (corrected − measured).
    pub lever: f64,
    /// Correction of a_y by the road-frame rotation there [m/s²].
    pub frame: f64,
    /// At the largest |r|: r [rad/s], u [m/s] and the correction of β [rad].
    pub beta: Option<(f64, f64, f64)>,
}

/// The samples `first..end` of a record of `n` samples at step `dt` [s] for which every
/// channel delayed by `delays` [s] can be read at t_k + d inside the record.
pub fn kept(n: usize, dt: f64, delays: &[f64]) -> (usize, usize) {
    let eps = 1e-9;
    let lo = delays.iter().fold(0.0f64, |m, d| m.max(-d / dt));
    let hi = delays.iter().fold(0.0f64, |m, d| m.max(d / dt));
    let first = (lo - eps).ceil().max(0.0) as usize;
    let drop = (hi - eps).ceil().max(0.0) as usize;
    (first.min(n), n.saturating_sub(drop).max(first.min(n)))
}

/// x read at t_k + d for k in `first..end` (linear interpolation; see the module doc).
pub fn shift(x: &[f64], d: f64, dt: f64, first: usize, end: usize) -> Vec<f64> {
    let mut y = x.to_vec();
    shift_in_place(&mut y, d, dt, first, end);
    y
}

/// [`shift`] written over `x` itself, which keeps `end - first` samples: sample k − first
/// is written from samples i ≥ k − first, not yet overwritten, whenever the kept range
/// holds (i − (k − first) = ⌊first + d/dt⌋ for every k); otherwise through a copy.
fn shift_in_place(x: &mut Vec<f64>, d: f64, dt: f64, first: usize, end: usize) {
    let s = d / dt;
    let index = |k: usize| {
        let pos = k as f64 + s;
        let i = (pos + 1e-9).floor().max(0.0) as usize;
        (i, pos - i as f64)
    };
    let read = |x: &[f64], k: usize| {
        let (i, f) = index(k);
        if f.abs() < 1e-9 || i + 1 >= x.len() {
            x[i.min(x.len() - 1)]
        } else {
            x[i] + (x[i + 1] - x[i]) * f
        }
    };
    if (first as f64 + s + 1e-9).floor() < 0.0 {
        let y: Vec<f64> = (first..end).map(|k| read(x, k)).collect();
        *x = y;
        return;
    }
    for k in first..end {
        x[k - first] = read(x, k);
    }
    x.truncate(end - first);
}

/// dx/dt of `x` sampled at `fs` [Hz] by the least-squares slope of the module doc.
pub fn derivative(x: &[f64], fs: f64) -> Vec<f64> {
    (0..x.len()).map(|k| derivative_at(x, fs, k)).collect()
}

/// Sample `k` of [`derivative`], computed alone (for a pass that does not store the
/// derivative).
pub fn derivative_at(x: &[f64], fs: f64, k: usize) -> f64 {
    line_at(x.len(), |j| x[j], fs, k)
}

/// [`derivative_at`] of the record x_j = `x(j)`, j < `n`.
fn line_at(n: usize, x: impl Fn(usize) -> f64, fs: f64, k: usize) -> f64 {
    let m = line_half_width(fs);
    let w = m.min(k).min(n - 1 - k);
    if w == 0 {
        return match (k, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x(1) - x(0)) * fs,
            _ => (x(k) - x(k - 1)) * fs,
        };
    }
    let (mut num, mut den) = (0.0, 0.0);
    for j in 1..=w {
        num += j as f64 * (x(k + j) - x(k - j));
        den += 2.0 * (j * j) as f64;
    }
    num / den * fs
}

/// M of [`derivative`] at `fs` [Hz].
fn line_half_width(fs: f64) -> usize {
    ((SLOPE_HALF_WINDOW_S * fs).round() as usize).max(1)
}

/// dx/dt of `x` sampled at `fs` [Hz] by the least-squares cubic of the module doc: the
/// first and last M samples take the value of the nearest full window; a record shorter
/// than 2M + 1 samples takes [`derivative`].
pub fn derivative_cubic(x: &[f64], fs: f64) -> Vec<f64> {
    derivative_cubic_over(x, fs, CUBIC_HALF_WINDOW_S)
}

/// [`derivative_cubic`] over a window of half-width `half_window_s` [s].
pub fn derivative_cubic_over(x: &[f64], fs: f64, half_window_s: f64) -> Vec<f64> {
    let s = Slope::new(x.len(), fs, half_window_s);
    (0..x.len()).map(|k| s.at(x, k)).collect()
}

/// The derivative of [`derivative_cubic_over`] for a record of a given length, one sample at
/// a time (so that a pass over a long record need not store it).
struct Slope {
    fs: f64,
    /// The cubic's c_j f_s, j = 1..M; `None` for a record shorter than 2M + 1 samples, which
    /// takes [`derivative`].
    c: Option<Vec<f64>>,
}

impl Slope {
    fn new(n: usize, fs: f64, half_window_s: f64) -> Self {
        let m = ((half_window_s * fs).round() as usize).max(2);
        if n < 2 * m + 1 {
            return Slope { fs, c: None };
        }
        let (mut s2, mut s4, mut s6) = (0.0, 0.0, 0.0);
        for j in 1..=m {
            let j = j as f64;
            s2 += 2.0 * j * j;
            s4 += 2.0 * j.powi(4);
            s6 += 2.0 * j.powi(6);
        }
        let det = s2 * s6 - s4 * s4;
        let c = (1..=m)
            .map(|j| (s6 * j as f64 - s4 * (j as f64).powi(3)) / det * fs)
            .collect();
        Slope { fs, c: Some(c) }
    }

    /// The derivative at sample `k` of `x`.
    fn at(&self, x: &[f64], k: usize) -> f64 {
        self.at_fn(x.len(), |j| x[j], k)
    }

    /// The derivative at sample `k` of the record x_j = `x(j)`, j < `n`.
    fn at_fn(&self, n: usize, x: impl Fn(usize) -> f64, k: usize) -> f64 {
        let Some(c) = &self.c else {
            return line_at(n, x, self.fs, k);
        };
        let m = c.len();
        let k = k.clamp(m, n - 1 - m);
        c.iter()
            .enumerate()
            .map(|(i, cj)| cj * (x(k + i + 1) - x(k - i - 1)))
            .sum()
    }

    /// How many samples behind k the derivative at k or after still reads, at most.
    fn reach(&self) -> usize {
        match &self.c {
            Some(c) => 2 * c.len(),
            None => line_half_width(self.fs),
        }
    }
}

/// Corrects `d` in place (module doc, steps 1-5) and says by how much.
///
/// One pass over the record, which stores no channel-long vector but p: a_y, r and β are
/// overwritten sample by sample, r some [`Slope::reach`] samples late, as ṙ at the samples
/// still to come reads the measured r; ṗ and ṙ are evaluated where they are used.
pub fn correct(d: &mut HandlingData, m: &Mounting) -> Effects {
    let (first, end) = remove_delays(d, &m.delays);
    let body_fixed = m.imu.is_some_and(|(_, b)| b);
    // The quasi-static φ/a_s = K/(1 + g K) when the roll angle comes from a gradient.
    let (gradient, roll) = match (&d.roll, m.roll_gradient) {
        (Some(_), _) => (None, RollSource::Channel),
        (None, Some(k)) if body_fixed => (Some((k, 1.0 + m.g * k)), RollSource::Gradient(k)),
        (None, _) if body_fixed => (None, RollSource::Unknown),
        _ => (None, RollSource::NotNeeded),
    };
    let n = d.ay.len();
    let fs = d.fs;
    let HandlingData {
        ay,
        r,
        beta,
        roll: roll_channel,
        vx,
        ..
    } = d;
    // φ at sample j, read from a_y before a_y is corrected at j.
    let phi_at = |ay: &[f64], j: usize| -> Option<f64> {
        match (roll_channel.as_deref(), gradient) {
            (Some(x), _) => Some(x[j]),
            (None, Some((k, s))) => Some(k * ay[j] / s),
            _ => None,
        }
    };
    let roll_slope = Slope::new(n, fs, ROLL_HALF_WINDOW_S);
    let has_phi = roll_channel.is_some() || gradient.is_some();
    let p: Option<Vec<f64>> = has_phi.then(|| {
        (0..n)
            .map(|k| roll_slope.at_fn(n, |j| phi_at(ay, j).unwrap_or(0.0), k))
            .collect()
    });
    let r_slope = Slope::new(n, fs, CUBIC_HALF_WINDOW_S);
    let lag = r_slope.reach() + 1;
    let mut late_r: std::collections::VecDeque<(usize, f64)> = Default::default();
    // At the largest corrected |a_y| (the last of equals): k, φ, lever, frame.
    let mut at_peak: Option<(usize, f64, f64, f64)> = None;
    let mut beta_peak: Option<(f64, f64, f64)> = None;
    for k in 0..n {
        while let Some(&(j, v)) = late_r.front() {
            if j + lag > k {
                break;
            }
            r[j] = v;
            late_r.pop_front();
        }
        let (pk, p_dot) = p
            .as_ref()
            .map_or((0.0, 0.0), |p| (p[k], roll_slope.at(p, k)));
        let phi = phi_at(ay, k);
        let mut lever = 0.0;
        if let Some((rho, _)) = m.imu {
            let rk = r[k];
            let r_dot = r_slope.at(r, k);
            lever = -r_dot * rho[0] + p_dot * rho[2] + (rk * rk + pk * pk) * rho[1];
            ay[k] += lever;
        }
        let mut frame = 0.0;
        let mut rk = r[k];
        if let (true, Some(phi)) = (body_fixed, phi) {
            let (s, c) = phi.sin_cos();
            let a = (ay[k] - m.g * s) / c;
            frame = a - ay[k];
            ay[k] = a;
            rk /= c;
            late_r.push_back((k, rk));
        }
        if at_peak.is_none_or(|(j, ..)| ay[k].abs().total_cmp(&ay[j].abs()).is_ge()) {
            at_peak = Some((k, phi.unwrap_or(0.0), lever, frame));
        }
        if let (Some(rho), Some(b)) = (m.slip, beta.as_mut()) {
            let u = vx[k];
            if u < MIN_SPEED {
                continue;
            }
            let cos_phi = phi.map_or(1.0, f64::cos);
            let v = b[k].tan() * (u - rk * rho[1]) / cos_phi - rk * rho[0] + pk * rho[2];
            let new = (v / u).atan();
            if beta_peak.is_none_or(|(rb, _, _)| rk.abs() > rb.abs()) {
                beta_peak = Some((rk, u, new - b[k]));
            }
            b[k] = new;
        }
    }
    for (j, v) in late_r {
        r[j] = v;
    }
    let (k, phi, lever, frame) = at_peak.unwrap_or((0, 0.0, 0.0, 0.0));
    Effects {
        trimmed: (first, end),
        roll,
        ay: ay.get(k).copied().unwrap_or(0.0),
        phi,
        lever,
        frame,
        beta: beta_peak,
    }
}

/// Step 1 on every channel of `d`, in place; returns the samples dropped at the start and
/// the end.
fn remove_delays(d: &mut HandlingData, delays: &[f64; 6]) -> (usize, usize) {
    let n = d.t.len();
    if delays.iter().all(|x| *x == 0.0) || n == 0 {
        return (0, 0);
    }
    let dt = 1.0 / d.fs;
    let (first, end) = kept(n, dt, delays);
    let sh = |x: &mut Vec<f64>, delay: f64| shift_in_place(x, delay, dt, first, end);
    sh(&mut d.delta_s, delays[0]);
    sh(&mut d.ay, delays[1]);
    sh(&mut d.r, delays[2]);
    if let Some(b) = d.beta.as_mut() {
        sh(b, delays[3]);
    }
    if let Some(x) = d.roll.as_mut() {
        sh(x, delays[4]);
    }
    sh(&mut d.vx, delays[5]);
    d.t.truncate(end);
    d.t.drain(..first);
    if let Some(x) = d.run.as_mut() {
        x.truncate(end);
        x.drain(..first);
    }
    (first, n - end)
}
