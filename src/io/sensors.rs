//! `[sensors]` of vehicle.toml (optional): where the measuring instruments sit and how late
//! their channels arrive, so that the channels can be corrected to the vehicle's reference
//! point (the CG) in a frame parallel to the road ([`crate::signal::mounting`]).
//!
//! ```toml
//! [sensors]
//! imu_position_m = [-1.05, 0.0, 0.30]        # x, y, z [m] of the IMU (a_y, r, roll)
//! imu_body_fixed = true                      # false: a levelled (gyro-stabilised) platform
//! slip_sensor_position_m = [0.45, 0.0, 0.5]  # x, y, z [m] of the optical slip sensor (beta)
//! [sensors.delay_s]                          # [s], positive = the channel arrives late
//! delta_s = 0.020
//! [sensors.filter.ay]                        # a known Butterworth low-pass of a channel
//! order = 2
//! cutoff_hz = 30.0
//! ```
//!
//! Positions are in ISO 8855 axes (x forward, y left, z up), measured from the centre of the
//! front axle at ground level [m]: the CG of a case is at (−a, 0, h_cg), a from the axle
//! masses, h_cg from `[geometry]` `cg_height` (required when a position is given). A delay
//! d of a channel means the recorded x(t) = x_true(t − d). A filter is removed as its group
//! delay at zero frequency (see [`filter_delay`]); its magnitude droop is not corrected.
//!
//! Every key is optional; without the table the channels are taken as at the CG, in the
//! road frame and simultaneous. A position outside the car (more than
//! [`OVERHANG_M`] ahead of the front axle or behind the rear one, more than
//! [`SIDE_MARGIN_M`] beyond half the widest track, below the ground or above
//! [`plausible::SENSOR_HEIGHT`]) is refused with its key and range.

use crate::error::{Error, Result};
use crate::plausible;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Largest overhang of a road vehicle ahead of its front axle or behind its rear axle [m]
/// (passenger cars 0.7-1.2 m, vans and buses up to about 1.5 m at the front).
pub const OVERHANG_M: f64 = 1.5;
/// Margin beyond half the widest track a sensor may sit at [m] (the body's side and a
/// sensor bracket on it).
pub const SIDE_MARGIN_M: f64 = 0.5;
/// Half the width of the widest road vehicle [m] (2.55 m, the EU limit), when `[geometry]`
/// gives no track.
pub const HALF_WIDTH_M: f64 = 1.275;

/// The channels a delay or a filter may be given for, in the order of the data contract.
pub const DELAYED: [&str; 6] = ["delta_s", "ay", "r", "beta", "roll", "vx"];

/// `[sensors]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensorsTable {
    /// IMU position [m] (x, y, z from the front axle's centre at ground level).
    pub imu_position_m: Option<[f64; 3]>,
    /// The IMU's axes turn with the body (true, the default when a position is given) or
    /// are levelled to the road.
    pub imu_body_fixed: Option<bool>,
    /// Optical slip sensor position [m], same axes.
    pub slip_sensor_position_m: Option<[f64; 3]>,
    /// Per-channel delays [s].
    pub delay_s: Option<ChannelValues>,
    /// Per-channel known low-pass filters.
    #[serde(default)]
    pub filter: std::collections::BTreeMap<String, FilterSpec>,
}

/// One number per delayed channel (each optional).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct ChannelValues {
    pub delta_s: Option<f64>,
    pub ay: Option<f64>,
    pub r: Option<f64>,
    pub beta: Option<f64>,
    pub roll: Option<f64>,
    pub vx: Option<f64>,
}

impl ChannelValues {
    /// The values in the order of [`DELAYED`] (0 where not given).
    pub fn array(&self) -> [f64; 6] {
        [self.delta_s, self.ay, self.r, self.beta, self.roll, self.vx].map(|v| v.unwrap_or(0.0))
    }
}

/// A Butterworth low-pass of a channel: `order` 1-8, `cutoff_hz` [Hz].
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FilterSpec {
    /// Order n.
    pub order: u32,
    /// −3 dB frequency f_c [Hz].
    pub cutoff_hz: f64,
}

/// Group delay at zero frequency of an analogue Butterworth low-pass of order n and cut-off
/// f_c [s]: τ(0) = Σ_{k=1..n} sin((2k − 1)π/(2n)) / (2π f_c) (the poles p_k = ω_c e^{jθ_k}
/// on a circle, τ(0) = −Σ Re(1/p_k)); 1/(2π f_c) for n = 1, √2/(2π f_c) for n = 2. The
/// phase is −ω τ(0) + O(ω³), so removing τ(0) as a delay leaves a phase error of order
/// (f/f_c)³: below 0.3° for n = 2 at f = f_c/10.
pub fn filter_delay(f: &FilterSpec) -> f64 {
    let n = f.order as f64;
    let s: f64 = (1..=f.order)
        .map(|k| ((2.0 * k as f64 - 1.0) * std::f64::consts::PI / (2.0 * n)).sin())
        .sum();
    s / (2.0 * std::f64::consts::PI * f.cutoff_hz)
}

impl SensorsTable {
    /// The delay to remove of each channel of [`DELAYED`]: its `delay_s` plus the group
    /// delay of its filter [s].
    pub fn delays(&self) -> [f64; 6] {
        let mut d = self.delay_s.unwrap_or_default().array();
        for (i, c) in DELAYED.iter().enumerate() {
            if let Some(f) = self.filter.get(*c) {
                d[i] += filter_delay(f);
            }
        }
        d
    }

    /// Every key against its range; `wheelbase` [m] and `half_track` [m] (half the widest
    /// track, None when unknown) bound the positions.
    pub fn validate(&self, path: &Path, wheelbase: f64, half_track: Option<f64>) -> Result<()> {
        let src = path.display().to_string();
        let side = half_track.map_or(HALF_WIDTH_M, |t| t + SIDE_MARGIN_M);
        let x_range = (-(wheelbase + OVERHANG_M), OVERHANG_M);
        for (key, p) in [
            ("imu_position_m", self.imu_position_m),
            ("slip_sensor_position_m", self.slip_sensor_position_m),
        ] {
            let Some([x, y, z]) = p else { continue };
            let bounds = [
                ("x", x, x_range, format!("from {OVERHANG_M} m ahead of the front axle to {OVERHANG_M} m behind the rear axle of the {wheelbase} m wheelbase")),
                ("y", y, (-side, side), format!("within {side} m of the centre line")),
                ("z", z, (plausible::SENSOR_HEIGHT.min, plausible::SENSOR_HEIGHT.max), "above the ground, below the roof".to_string()),
            ];
            for (axis, v, (lo, hi), why) in bounds {
                if !(v.is_finite() && v >= lo && v <= hi) {
                    return Err(Error::file(
                        path,
                        format!("sensors.{key} {axis} = {v} m is outside the car, [{lo:.3}, {hi:.3}] m ({why})"),
                        "give the position in m from the centre of the front axle at ground level, x forward, y left, z up",
                    ));
                }
            }
        }
        if self.imu_body_fixed.is_some() && self.imu_position_m.is_none() {
            return Err(Error::file(
                path,
                "sensors.imu_body_fixed is given without sensors.imu_position_m",
                "add imu_position_m = [x, y, z] (m from the centre of the front axle at ground level)",
            ));
        }
        let d = self.delay_s.unwrap_or_default();
        for (c, v) in DELAYED
            .iter()
            .zip([d.delta_s, d.ay, d.r, d.beta, d.roll, d.vx])
        {
            if let Some(v) = v {
                plausible::CHANNEL_DELAY.check(&src, &format!("sensors.delay_s.{c}"), v)?;
            }
        }
        for (c, f) in &self.filter {
            if !DELAYED.contains(&c.as_str()) {
                return Err(Error::file(
                    path,
                    format!("sensors.filter.{c}: unknown channel"),
                    format!("use one of {}", DELAYED.join(", ")),
                ));
            }
            if !(1..=8).contains(&f.order) {
                return Err(Error::file(
                    path,
                    format!("sensors.filter.{c}.order = {} is outside [1, 8]", f.order),
                    "give the Butterworth filter's order (2 for a usual anti-alias filter)",
                ));
            }
            plausible::FILTER_CUTOFF.check(
                &src,
                &format!("sensors.filter.{c}.cutoff_hz"),
                f.cutoff_hz,
            )?;
        }
        Ok(())
    }
}

/// A roll channel's size against what a car rolls: |φ| above [`plausible::ROLL_ANGLE`] or a
/// steady roll gradient φ/a_y (least squares through zero over the samples with |a_y| above
/// a fifth of its peak) above [`plausible::ROLL_GRADIENT`] is a roll angle in degrees
/// (57.3 times too large), refused naming the file, the key and its range.
pub fn check_roll_channel(path: &Path, roll: &[f64], ay: &[f64]) -> Result<()> {
    let src = path.display().to_string();
    let todo = "convert roll to radians, or set [channels] roll = { name = \"roll\", scale = 0.017453292519943295 }";
    let peak = roll.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    plausible::ROLL_ANGLE.check_or(&src, "roll (peak |φ|)", peak, todo)?;
    if let Some(k) = roll_gradient(roll, ay) {
        plausible::ROLL_GRADIENT.check_or(&src, "roll / ay (roll gradient)", k.abs(), todo)?;
    }
    Ok(())
}

/// φ/a_y by least squares through zero over the samples with |a_y| above a fifth of its
/// peak [rad/(m/s²)]; None without at least 10 such samples.
pub fn roll_gradient(roll: &[f64], ay: &[f64]) -> Option<f64> {
    let peak = ay.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (mut num, mut den, mut k) = (0.0, 0.0, 0usize);
    for (p, a) in roll.iter().zip(ay) {
        if a.abs() > 0.2 * peak && peak > 0.0 {
            num += p * a;
            den += a * a;
            k += 1;
        }
    }
    (k >= 10 && den > 0.0).then(|| num / den)
}
