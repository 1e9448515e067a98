//! The reference vehicle: a planar two-track with roll, nonlinear relaxed tyres.
//!
//! States (body axes, ISO 8855): X, Y [m] and ψ [rad] in the ground frame; forward and
//! lateral velocity u, v [m/s] at the CG; yaw velocity r [rad/s]; roll angle φ [rad] (positive
//! right side down, as in a left turn) and its rate; the lateral force of each tyre
//! (FL, FR, RL, RR) [N], which lags its steady-state value through relaxation.
//!
//! ```text
//!   m (u̇ − v r) = −(Fy_FL + Fy_FR) sin δ + Fx − F_res
//!   m (v̇ + u r) =  (Fy_FL + Fy_FR) cos δ + Fy_RL + Fy_RR
//!   Izz ṙ = a (Fy_FL + Fy_FR) cos δ − b (Fy_RL + Fy_RR) + (t_f/2) sin δ (Fy_FL − Fy_FR)
//!   Ixx φ̈ = m_s a_y h' + m_s g h' φ − K_φ φ − c_φ φ̇,  h' = h_cg − roll-axis height at the CG
//!   ΔFz_axle = (K_φi φ + c_φi φ̇ + m_i a_y h_rc,i) / t_i,   outer tyre +, inner −
//!   (σ(Fz)/V_x,wheel) dFy/dt + Fy = Fy_MF(α, Fz)
//! ```
//!
//! with α_FL = δ − atan((v + a r)/(u − r t_f/2)) and likewise per wheel, the longitudinal
//! load transfer m a_x h_cg / l, drag F_res = f_r m g + ½ ρ CdA u², and Fx the drive/brake force
//! of the speed controller (no longitudinal slip). Fixed-step classical Runge-Kutta; the step
//! is checked against half the step in a test.

use crate::error::{Error, Result};
use crate::io::config::{load_toml, VehicleCase};
use crate::model::single_track;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Gravity [m/s²]: the exercise's value (see [`crate::units`]).
pub use crate::units::G;

/// `[body]` of reference_vehicle.toml.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Body {
    pub izz_unloaded: f64,
    pub ixx_unloaded: f64,
    pub h_cg_unloaded: f64,
    pub track_front: f64,
    pub track_rear: f64,
    pub width: f64,
    pub roll_centre_front: f64,
    pub roll_centre_rear: f64,
    pub roll_stiffness_front: f64,
    pub roll_stiffness_rear: f64,
    pub roll_damping: f64,
    pub cd_a: f64,
    pub air_density: f64,
    pub rolling_resistance: f64,
}

/// `[payload]` of reference_vehicle.toml.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Payload {
    pub height: f64,
    pub own_yaw_inertia: f64,
    pub own_roll_inertia: f64,
}

/// `[tyre]` of reference_vehicle.toml (see the file for the formulas).
#[derive(Clone, Copy, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Tyre {
    pub fz0: f64,
    pub p_cy1: f64,
    pub p_cy2: f64,
    pub front_scale: f64,
    pub rear_scale: f64,
    pub shape_c: f64,
    pub curvature_e: f64,
    pub mu0: f64,
    pub mu_load: f64,
    pub lateral_stiffness: f64,
}

/// `[sensors]` of reference_vehicle.toml: noise and offsets of every channel, and the
/// mounting of [`super::sensors`] (every mounting key optional; with none given, or with
/// `recording = "ideal"`, the records are taken through ideal sensors).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Sensors {
    pub noise_ay: f64,
    pub noise_r: f64,
    pub noise_beta: f64,
    pub noise_delta_s: f64,
    pub noise_vx: f64,
    pub offset_ay: f64,
    pub offset_r: f64,
    pub offset_beta: f64,
    pub offset_delta_s: f64,
    /// Roll-angle noise (standard deviation) [rad]; 0 when omitted.
    #[serde(default)]
    pub noise_roll: f64,
    /// Roll-angle offset [rad]; 0 when omitted.
    #[serde(default)]
    pub offset_roll: f64,
    /// Through the mounted sensors (default) or ideal ones.
    #[serde(default)]
    pub recording: Recording,
    /// IMU position from the front axle's centre at ground level, body axes [m].
    #[serde(default)]
    pub imu_position_m: Option<[f64; 3]>,
    /// The IMU rolls with the body (else it is levelled to the road).
    #[serde(default)]
    pub imu_body_fixed: bool,
    /// Slip-sensor position from the front axle's centre at ground level [m].
    #[serde(default)]
    pub slip_sensor_position_m: Option<[f64; 3]>,
    /// Low-pass filter per channel (`[sensors.filter.<channel>]`).
    #[serde(default)]
    pub filter: BTreeMap<String, super::sensors::FilterSpec>,
    /// Delay per channel [s], positive = the channel arrives late.
    #[serde(default)]
    pub delay_s: BTreeMap<String, f64>,
    /// Quantisation step of the recorded δ_s (steering wheel) [rad]; 0 = none.
    #[serde(default)]
    pub quantisation_delta_s: f64,
}

/// How the proving ground records: through the mounted sensors of `[sensors]`, or ideal
/// ones (every channel at the CG, road-parallel, unfiltered and at the sample instant).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Recording {
    /// The mounting of `[sensors]`.
    #[default]
    Mounted,
    /// Ideal sensors.
    Ideal,
}

/// Largest distance of a sensor ahead of the front axle or behind the rear axle [m]
/// (passenger-car overhangs are 0.7-1.2 m).
pub const SENSOR_OVERHANG_MAX: f64 = 1.5;
/// Highest sensor position above the ground [m].
pub const SENSOR_HEIGHT_MAX: f64 = 2.5;
/// Longest channel delay accepted [s].
pub const DELAY_MAX: f64 = 1.0;
/// Largest δ_s quantisation step accepted [rad] (1°; steering-angle sensors resolve 0.1°).
pub const QUANTISATION_MAX: f64 = 0.017453292519943295;

impl Sensors {
    /// Whether any mounting key is given.
    pub fn has_mounting(&self) -> bool {
        self.imu_position_m.is_some()
            || self.slip_sensor_position_m.is_some()
            || !self.filter.is_empty()
            || !self.delay_s.is_empty()
            || self.quantisation_delta_s > 0.0
            || self.imu_body_fixed
    }

    /// The mounting of a case with CG `a` behind the front axle and height `h_cg` [m]; None
    /// for ideal sensors (`recording = "ideal"`, `ideal` set, or no mounting key given). An
    /// omitted position is the CG.
    pub fn mounting(&self, a: f64, h_cg: f64, ideal: bool) -> Option<super::sensors::Mounting> {
        if ideal || self.recording == Recording::Ideal || !self.has_mounting() {
            return None;
        }
        let at =
            |p: Option<[f64; 3]>| p.map_or([0.0; 3], |p| super::sensors::lever_arm(p, a, h_cg));
        Some(super::sensors::Mounting {
            imu: at(self.imu_position_m),
            imu_body_fixed: self.imu_body_fixed,
            slip: at(self.slip_sensor_position_m),
            filters: self.filter.clone(),
            delays: self.delay_s.clone(),
            quantisation_delta_s: self.quantisation_delta_s,
        })
    }

    /// The mounting keys inside their ranges: a one-line error naming the key otherwise.
    /// Positions within the car (`width` [m]; the x range is checked per case by
    /// [`Sensors::check_length`]), delays from 0 to [`DELAY_MAX`], filters of order 1 to
    /// [`super::sensors::FILTER_ORDER_MAX`] with a cut-off below the internal step's
    /// Nyquist frequency `nyquist` [Hz], channels among [`super::sensors::CHANNELS`].
    pub fn validate_mounting(&self, path: &Path, width: f64, nyquist: f64) -> Result<()> {
        let bad = |key: String, what: String| {
            Error::file(
                path,
                format!("{key} = {what}"),
                "correct the value in this file",
            )
        };
        for (key, p) in [
            ("sensors.imu_position_m", self.imu_position_m),
            (
                "sensors.slip_sensor_position_m",
                self.slip_sensor_position_m,
            ),
        ] {
            let Some(p) = p else { continue };
            if !p.iter().all(|v| v.is_finite()) {
                return Err(bad(
                    key.into(),
                    format!("{p:?}: every coordinate must be finite"),
                ));
            }
            if p[1].abs() > width / 2.0 {
                return Err(bad(
                    key.into(),
                    format!(
                        "{p:?}: y = {} m lies outside the car (|y| at most half the width, {} m)",
                        p[1],
                        width / 2.0
                    ),
                ));
            }
            if !(0.0..=SENSOR_HEIGHT_MAX).contains(&p[2]) {
                return Err(bad(key.into(), format!("{p:?}: z = {} m lies outside the car (0 to {SENSOR_HEIGHT_MAX} m above the ground)", p[2])));
            }
        }
        let known = |c: &str| super::sensors::CHANNELS.contains(&c);
        let list = super::sensors::CHANNELS.join(", ");
        for (c, d) in &self.delay_s {
            if !known(c) {
                return Err(bad(
                    format!("sensors.delay_s.{c}"),
                    format!("{d}: no such channel (one of {list})"),
                ));
            }
            if !(d.is_finite() && (0.0..=DELAY_MAX).contains(d)) {
                return Err(bad(format!("sensors.delay_s.{c}"), format!("{d} s is outside its range (0 to {DELAY_MAX} s; positive = the channel arrives late)")));
            }
        }
        for (c, f) in &self.filter {
            let key = format!("sensors.filter.{c}");
            if !known(c) {
                return Err(bad(key, format!("no such channel (one of {list})")));
            }
            if !(1..=super::sensors::FILTER_ORDER_MAX).contains(&f.order) {
                return Err(bad(
                    format!("{key}.order"),
                    format!(
                        "{} is outside its range (1 to {})",
                        f.order,
                        super::sensors::FILTER_ORDER_MAX
                    ),
                ));
            }
            if !(f.cutoff_hz.is_finite() && f.cutoff_hz > 0.0 && f.cutoff_hz < nyquist) {
                return Err(bad(format!("{key}.cutoff_hz"), format!("{} Hz is outside its range (above 0 and below {nyquist} Hz, the Nyquist frequency of the proving ground's internal step)", f.cutoff_hz)));
            }
        }
        let q = self.quantisation_delta_s;
        if !(q.is_finite() && (0.0..=QUANTISATION_MAX).contains(&q)) {
            return Err(bad("sensors.quantisation_delta_s".into(), format!("{q} rad is outside its range (0 to {QUANTISATION_MAX} rad, 1° at the steering wheel)")));
        }
        Ok(())
    }

    /// The sensors' x positions within the car of wheelbase `l` [m]: at most
    /// [`SENSOR_OVERHANG_MAX`] ahead of the front axle or behind the rear axle.
    pub fn check_length(&self, path: &Path, l: f64) -> Result<()> {
        for (key, p) in [
            ("sensors.imu_position_m", self.imu_position_m),
            (
                "sensors.slip_sensor_position_m",
                self.slip_sensor_position_m,
            ),
        ] {
            let Some(p) = p else { continue };
            if !(-(l + SENSOR_OVERHANG_MAX)..=SENSOR_OVERHANG_MAX).contains(&p[0]) {
                return Err(Error::file(
                    path,
                    format!("{key} = {p:?}: x = {} m lies outside the car (x from the front axle, forward positive: {} to {SENSOR_OVERHANG_MAX} m for the wheelbase of {l} m)", p[0], -(l + SENSOR_OVERHANG_MAX)),
                    "correct the value in this file",
                ));
            }
        }
        Ok(())
    }
}

/// reference_vehicle.toml.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFile {
    /// Body and suspension.
    pub body: Body,
    /// Payload of the loaded case.
    pub payload: Payload,
    /// Tyres.
    pub tyre: Tyre,
    /// Sensors.
    pub sensors: Sensors,
    /// The test driver's steering (optional; defaults below).
    #[serde(default)]
    pub driver: DriverParams,
    /// Tyre sets per case (optional): factors on `[tyre]` front_scale and rear_scale, as
    /// written by `vdyn synth --campaign`. A case without an entry has the `[tyre]` tyres.
    #[serde(default)]
    pub variants: BTreeMap<String, TyreSet>,
}

/// One tyre set of a test campaign: factors on the front and rear cornering-stiffness scale.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TyreSet {
    /// Factor on `[tyre]` front_scale [-].
    pub front: f64,
    /// Factor on `[tyre]` rear_scale [-].
    pub rear: f64,
}

/// `[driver]` of reference_vehicle.toml: how the path-following driver's steering command
/// reaches the wheel ([`super::driver`]).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DriverParams {
    /// First-order steering lag [s].
    pub steering_lag: f64,
    /// Steering-wheel rate limit [deg/s].
    pub steering_rate_limit_deg_s: f64,
}

impl Default for DriverParams {
    fn default() -> Self {
        DriverParams {
            steering_lag: super::driver::STEERING_LAG,
            steering_rate_limit_deg_s: super::driver::STEERING_RATE_LIMIT.to_degrees(),
        }
    }
}

/// Shortest relaxation length at the nominal load fz0 the proving ground accepts [m]: with
/// it, the integrator splits a step at most [`SPLIT_MAX`] times down to a wheel load of
/// about 100 N; passenger-car tyres have 0.1-0.6 m.
pub const SIGMA_MIN: f64 = 0.02;

impl ReferenceFile {
    /// Reads reference_vehicle.toml and checks that every parameter is finite and physical.
    pub fn load(path: &Path) -> Result<Self> {
        let rf: Self = load_toml(path)?;
        rf.validate(path)?;
        Ok(rf)
    }

    /// Every parameter finite and inside its physical range; a one-line error naming the
    /// key otherwise.
    fn validate(&self, path: &Path) -> Result<()> {
        // A physical range: lower bound, upper bound, lower bound included.
        type Range = (f64, f64, bool);
        let inf = f64::INFINITY;
        let positive: Range = (0.0, inf, false);
        let non_negative: Range = (0.0, inf, true);
        let finite: Range = (-inf, inf, true);
        let (b, p, t, s, d) = (
            &self.body,
            &self.payload,
            &self.tyre,
            &self.sensors,
            &self.driver,
        );
        let checks: [(&str, f64, Range); 40] = [
            ("body.izz_unloaded", b.izz_unloaded, positive),
            ("body.ixx_unloaded", b.ixx_unloaded, positive),
            ("body.h_cg_unloaded", b.h_cg_unloaded, (0.0, 3.0, false)),
            ("body.track_front", b.track_front, (0.0, 5.0, false)),
            ("body.track_rear", b.track_rear, (0.0, 5.0, false)),
            ("body.width", b.width, (0.0, 5.0, false)),
            (
                "body.roll_centre_front",
                b.roll_centre_front,
                (-1.0, 3.0, true),
            ),
            (
                "body.roll_centre_rear",
                b.roll_centre_rear,
                (-1.0, 3.0, true),
            ),
            (
                "body.roll_stiffness_front",
                b.roll_stiffness_front,
                non_negative,
            ),
            (
                "body.roll_stiffness_rear",
                b.roll_stiffness_rear,
                non_negative,
            ),
            ("body.roll_damping", b.roll_damping, non_negative),
            ("body.cd_a", b.cd_a, (0.0, 20.0, true)),
            ("body.air_density", b.air_density, (0.0, 2.0, true)),
            (
                "body.rolling_resistance",
                b.rolling_resistance,
                (0.0, 0.1, true),
            ),
            ("payload.height", p.height, (0.0, 3.0, true)),
            ("payload.own_yaw_inertia", p.own_yaw_inertia, non_negative),
            ("payload.own_roll_inertia", p.own_roll_inertia, non_negative),
            ("tyre.fz0", t.fz0, positive),
            ("tyre.p_cy1", t.p_cy1, positive),
            ("tyre.p_cy2", t.p_cy2, positive),
            ("tyre.front_scale", t.front_scale, positive),
            ("tyre.rear_scale", t.rear_scale, positive),
            ("tyre.shape_c", t.shape_c, (0.0, 2.0, false)),
            ("tyre.curvature_e", t.curvature_e, (-inf, 1.0, true)),
            ("tyre.mu0", t.mu0, (0.0, 3.0, false)),
            ("tyre.mu_load", t.mu_load, (0.0, 0.5, true)),
            ("tyre.lateral_stiffness", t.lateral_stiffness, positive),
            ("sensors.noise_ay", s.noise_ay, non_negative),
            ("sensors.noise_r", s.noise_r, non_negative),
            ("sensors.noise_beta", s.noise_beta, non_negative),
            ("sensors.noise_delta_s", s.noise_delta_s, non_negative),
            ("sensors.noise_vx", s.noise_vx, non_negative),
            ("sensors.offset_ay", s.offset_ay, finite),
            ("sensors.offset_r", s.offset_r, finite),
            ("sensors.offset_beta", s.offset_beta, finite),
            ("sensors.offset_delta_s", s.offset_delta_s, finite),
            ("sensors.noise_roll", s.noise_roll, (0.0, 0.05, true)),
            ("sensors.offset_roll", s.offset_roll, (-0.1, 0.1, true)),
            ("driver.steering_lag", d.steering_lag, (0.0, 1.0, true)),
            (
                "driver.steering_rate_limit_deg_s",
                d.steering_rate_limit_deg_s,
                positive,
            ),
        ];
        let bad = |key: &str, what: String| {
            Error::file(
                path,
                format!("{key} = {what}"),
                "correct the value in this file",
            )
        };
        for (key, v, (lo, hi, closed)) in checks {
            let above = if closed { v >= lo } else { v > lo };
            if !(v.is_finite() && above && v <= hi) {
                let low = if closed { "at least" } else { "above" };
                let range = match (lo.is_finite(), hi.is_finite()) {
                    (false, false) => "finite".to_string(),
                    (false, true) => format!("at most {hi}"),
                    (true, false) => format!("{low} {lo}"),
                    (true, true) if closed => format!("{lo} to {hi}"),
                    (true, true) => format!("{low} {lo} and at most {hi}"),
                };
                return Err(bad(
                    key,
                    format!("{v} is outside its physical range ({range})"),
                ));
            }
        }
        let nyquist = super::manoeuvres::FS * super::manoeuvres::SUBSTEPS as f64 / 2.0;
        s.validate_mounting(path, b.width, nyquist)?;
        for (case, set) in &self.variants {
            for (side, v) in [("front", set.front), ("rear", set.rear)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(
                        &format!("variants.{case}.{side}"),
                        format!("{v}: a tyre-set factor must be positive"),
                    ));
                }
            }
        }
        let sigma =
            t.cornering_stiffness(t.fz0, t.front_scale.min(t.rear_scale)) / t.lateral_stiffness;
        if sigma < SIGMA_MIN {
            return Err(bad(
                "tyre.lateral_stiffness",
                format!(
                    "{} gives a relaxation length of {sigma:.4} m at fz0, below the {SIGMA_MIN} m the proving ground integrates (passenger-car tyres: 0.1-0.6 m)",
                    t.lateral_stiffness
                ),
            ));
        }
        Ok(())
    }
}

impl Tyre {
    /// Cornering stiffness of one tyre at load `fz` [N/rad]; `scale` front or rear:
    /// scale · p_cy1 · fz0 · sin(2 atan(x)), x = fz / (p_cy2 fz0), evaluated as the equal
    /// 2x / (1 + x²) (no trigonometric call; it peaks at fz = p_cy2 fz0).
    pub fn cornering_stiffness(&self, fz: f64, scale: f64) -> f64 {
        if fz <= 0.0 {
            return 0.0;
        }
        let x = fz / (self.p_cy2 * self.fz0);
        scale * self.p_cy1 * self.fz0 * (2.0 * x / (1.0 + x * x))
    }

    /// Friction coefficient at load `fz`.
    pub fn mu(&self, fz: f64) -> f64 {
        self.mu0 * (1.0 - self.mu_load * (fz - self.fz0) / self.fz0)
    }

    /// Steady-state lateral force [N] at slip angle `alpha` [rad] and load `fz` [N].
    pub fn force(&self, alpha: f64, fz: f64, scale: f64) -> f64 {
        self.force_with(alpha, fz, self.cornering_stiffness(fz, scale))
    }

    /// [`Tyre::force`] with the cornering stiffness at this load, `cs` [N/rad], given.
    fn force_with(&self, alpha: f64, fz: f64, cs: f64) -> f64 {
        if fz <= 0.0 {
            return 0.0;
        }
        let c = self.shape_c;
        let d = self.mu(fz) * fz;
        let b = cs / (c * d);
        let ba = b * alpha;
        d * (c * (ba - self.curvature_e * (ba - ba.atan())).atan()).sin()
    }

    /// Relaxation length at load `fz` [m].
    pub fn relaxation_length(&self, fz: f64, scale: f64) -> f64 {
        self.relaxation_length_with(self.cornering_stiffness(fz, scale))
    }

    /// [`Tyre::relaxation_length`] for the cornering stiffness `cs` [N/rad] at the load:
    /// σ = cs / lateral stiffness, at least 1 mm.
    fn relaxation_length_with(&self, cs: f64) -> f64 {
        (cs / self.lateral_stiffness).max(1e-3)
    }
}

/// The reference vehicle for one load case.
#[derive(Clone, Debug)]
pub struct Vehicle {
    /// Case name.
    pub case: String,
    /// Mass [kg].
    pub m: f64,
    /// CG to front axle [m].
    pub a: f64,
    /// CG to rear axle [m].
    pub b: f64,
    /// Yaw inertia [kg m²].
    pub izz: f64,
    /// Roll inertia [kg m²].
    pub ixx: f64,
    /// CG height [m].
    pub h_cg: f64,
    /// Steering ratio.
    pub is: f64,
    /// Body parameters.
    pub body: Body,
    /// Tyres.
    pub tyre: Tyre,
    /// The test driver's steering.
    pub driver: DriverParams,
}

/// Number of states.
pub const NX: usize = 12;
/// State vector.
pub type State = [f64; NX];
/// State indices.
pub mod ix {
    #![allow(missing_docs)]
    pub const X: usize = 0;
    pub const Y: usize = 1;
    pub const PSI: usize = 2;
    pub const U: usize = 3;
    pub const V: usize = 4;
    pub const R: usize = 5;
    pub const PHI: usize = 6;
    pub const PHID: usize = 7;
    pub const FY: usize = 8;
}

/// Driver and controller commands.
#[derive(Clone, Copy, Debug, Default)]
pub struct Input {
    /// Steering-wheel angle [rad].
    pub delta_s: f64,
    /// Drive (+) or brake (−) force at the wheels [N].
    pub fx: f64,
}

/// Derived quantities at a state.
#[derive(Clone, Copy, Debug)]
pub struct Outputs {
    /// Lateral acceleration at the CG, v̇ + u r [m/s²].
    pub ay: f64,
    /// Longitudinal acceleration u̇ − v r [m/s²].
    pub ax: f64,
    /// Tyre loads FL, FR, RL, RR [N].
    pub fz: [f64; 4],
    /// Largest rate u/σ of the tyres' relaxation [1/s]: the stiffest eigenvalue of the
    /// equations, which bounds the explicit integrator's step.
    pub relaxation_rate: f64,
}

impl Vehicle {
    /// Builds the reference vehicle of a case. The unloaded case takes the body values as
    /// they are; any heavier case adds the payload (the axle-mass difference to `unloaded`).
    pub fn new(rf: &ReferenceFile, case: &VehicleCase, unloaded: &VehicleCase) -> Self {
        let m = case.mass();
        let a = case.a();
        let b = case.b();
        let mu = unloaded.mass();
        let au = unloaded.a();
        let mp = m - mu;
        let (izz, ixx, h_cg) = if mp.abs() < 1e-9 {
            (
                rf.body.izz_unloaded,
                rf.body.ixx_unloaded,
                rf.body.h_cg_unloaded,
            )
        } else {
            // Payload position behind the front axle from the axle-mass differences.
            let xp = case.wheelbase * (case.rear_axle_mass - unloaded.rear_axle_mass) / mp;
            let izz = rf.body.izz_unloaded
                + mu * (a - au).powi(2)
                + mp * (xp - a).powi(2)
                + rf.payload.own_yaw_inertia;
            let h = (mu * rf.body.h_cg_unloaded + mp * rf.payload.height) / m;
            let ixx = rf.body.ixx_unloaded
                + mu * (h - rf.body.h_cg_unloaded).powi(2)
                + mp * (rf.payload.height - h).powi(2)
                + rf.payload.own_roll_inertia;
            (izz, ixx, h)
        };
        Vehicle {
            case: case.case.clone(),
            m,
            a,
            b,
            izz,
            ixx,
            h_cg,
            is: case.steering_ratio,
            body: rf.body.clone(),
            tyre: match rf.variants.get(&case.case) {
                Some(t) => Tyre {
                    front_scale: rf.tyre.front_scale * t.front,
                    rear_scale: rf.tyre.rear_scale * t.rear,
                    ..rf.tyre
                },
                None => rf.tyre,
            },
            driver: rf.driver,
        }
    }

    /// Wheelbase [m].
    pub fn l(&self) -> f64 {
        self.a + self.b
    }

    /// Static tyre loads (front, rear), per tyre [N].
    pub fn static_loads(&self) -> (f64, f64) {
        (
            self.m * G * self.b / self.l() / 2.0,
            self.m * G * self.a / self.l() / 2.0,
        )
    }

    /// The effective linear single-track parameters: axle cornering stiffnesses from the tyre
    /// model at the static loads, the true mass, geometry and yaw inertia.
    pub fn linear_params(&self) -> single_track::Params {
        let (ff, fr) = self.static_loads();
        single_track::Params {
            m: self.m,
            a: self.a,
            b: self.b,
            c1: 2.0 * self.tyre.cornering_stiffness(ff, self.tyre.front_scale),
            c2: 2.0 * self.tyre.cornering_stiffness(fr, self.tyre.rear_scale),
            izz: self.izz,
            is: self.is,
        }
    }

    /// Relaxation lengths at the static loads (front, rear) [m].
    pub fn relaxation_lengths(&self) -> (f64, f64) {
        let (ff, fr) = self.static_loads();
        (
            self.tyre.relaxation_length(ff, self.tyre.front_scale),
            self.tyre.relaxation_length(fr, self.tyre.rear_scale),
        )
    }

    /// The roll parameters in the single-track roll model's terms ([`super::RollTruth`]).
    pub fn roll_truth(&self) -> super::RollTruth {
        let h = self.roll_arm();
        let k_phi = self.body.roll_stiffness_front + self.body.roll_stiffness_rear;
        super::RollTruth {
            ms: self.m,
            h,
            ixx: self.ixx + self.m * h * h,
            ixx_cg: self.ixx,
            k_phi,
            d_phi: self.body.roll_damping,
            e1: 0.0,
            e2: 0.0,
            roll_gradient: self.m * h / (k_phi - self.m * G * h),
        }
    }

    /// Sprung-mass roll arm h' = h_cg − roll-axis height under the CG [m].
    pub fn roll_arm(&self) -> f64 {
        let hra =
            (self.body.roll_centre_front * self.b + self.body.roll_centre_rear * self.a) / self.l();
        self.h_cg - hra
    }

    /// A straight-running equilibrium at speed `u`, at the origin heading along +X.
    pub fn initial_state(&self, u: f64) -> State {
        let mut x = [0.0; NX];
        x[ix::U] = u;
        x
    }

    /// Tyre loads given the accelerations and roll state.
    fn loads(&self, x: &State, ay: f64, ax: f64) -> [f64; 4] {
        let (ff, fr) = self.static_loads();
        let kt = self.body.roll_stiffness_front + self.body.roll_stiffness_rear;
        let cf = self.body.roll_damping * self.body.roll_stiffness_front / kt;
        let cr = self.body.roll_damping * self.body.roll_stiffness_rear / kt;
        let l = self.l();
        let dlong = self.m * ax * self.h_cg / l / 2.0;
        let dyf = (self.body.roll_stiffness_front * x[ix::PHI]
            + cf * x[ix::PHID]
            + self.m * self.b / l * ay * self.body.roll_centre_front)
            / self.body.track_front;
        let dyr = (self.body.roll_stiffness_rear * x[ix::PHI]
            + cr * x[ix::PHID]
            + self.m * self.a / l * ay * self.body.roll_centre_rear)
            / self.body.track_rear;
        [
            (ff - dlong - dyf).max(0.0),
            (ff - dlong + dyf).max(0.0),
            (fr + dlong - dyr).max(0.0),
            (fr + dlong + dyr).max(0.0),
        ]
    }

    /// State derivative and outputs. The tyre loads depend on the accelerations, which depend
    /// on the tyre forces (states) only, so they are computed without iteration from the
    /// relaxed forces.
    pub fn deriv(&self, x: &State, inp: Input) -> (State, Outputs) {
        let u = x[ix::U].max(0.5);
        let v = x[ix::V];
        let r = x[ix::R];
        let psi = x[ix::PSI];
        let delta = inp.delta_s / self.is;
        let fy = [x[ix::FY], x[ix::FY + 1], x[ix::FY + 2], x[ix::FY + 3]];
        let (sd, cd) = delta.sin_cos();
        let fyf = fy[0] + fy[1];
        let fyr = fy[2] + fy[3];
        let res = self.body.rolling_resistance * self.m * G
            + 0.5 * self.body.air_density * self.body.cd_a * u * u;
        let fx_body = -fyf * sd + inp.fx - res;
        let fy_body = fyf * cd + fyr;
        let ax = fx_body / self.m;
        let ay = fy_body / self.m;
        let tf = self.body.track_front;
        let tr = self.body.track_rear;
        let mz = self.a * fyf * cd - self.b * fyr + 0.5 * tf * sd * (fy[0] - fy[1]);
        let fz = self.loads(x, ay, ax);
        // Wheel-centre velocities in body axes.
        let vxw = [
            u - r * tf / 2.0,
            u + r * tf / 2.0,
            u - r * tr / 2.0,
            u + r * tr / 2.0,
        ];
        let vyf = v + self.a * r;
        let vyr = v - self.b * r;
        let alpha = [
            delta - (vyf / vxw[0]).atan(),
            delta - (vyf / vxw[1]).atan(),
            -(vyr / vxw[2]).atan(),
            -(vyr / vxw[3]).atan(),
        ];
        let mut dx = [0.0; NX];
        dx[ix::X] = u * psi.cos() - v * psi.sin();
        dx[ix::Y] = u * psi.sin() + v * psi.cos();
        dx[ix::PSI] = r;
        dx[ix::U] = ax + v * r;
        dx[ix::V] = ay - u * r;
        dx[ix::R] = mz / self.izz;
        let hp = self.roll_arm();
        let kphi = self.body.roll_stiffness_front + self.body.roll_stiffness_rear;
        dx[ix::PHI] = x[ix::PHID];
        dx[ix::PHID] = (self.m * ay * hp + self.m * G * hp * x[ix::PHI]
            - kphi * x[ix::PHI]
            - self.body.roll_damping * x[ix::PHID])
            / self.ixx;
        let mut relaxation_rate = 0.0f64;
        for i in 0..4 {
            let scale = if i < 2 {
                self.tyre.front_scale
            } else {
                self.tyre.rear_scale
            };
            let cs = self.tyre.cornering_stiffness(fz[i], scale);
            let fss = self.tyre.force_with(alpha[i], fz[i], cs);
            // The relaxation length at the load, or at 100 N on a nearly unloaded wheel.
            let sigma = if fz[i] >= 100.0 {
                self.tyre.relaxation_length_with(cs)
            } else {
                self.tyre.relaxation_length(100.0, scale)
            };
            let rate = vxw[i].abs().max(0.5) / sigma;
            relaxation_rate = relaxation_rate.max(rate);
            dx[ix::FY + i] = rate * (fss - fy[i]);
        }
        (
            dx,
            Outputs {
                ay,
                ax,
                fz,
                relaxation_rate,
            },
        )
    }

    /// One step of length `h` with the input held: classical Runge-Kutta, split into
    /// equal sub-steps where the tyres' relaxation is stiff (h·u/σ above
    /// [`RELAXATION_STEP_MAX`], as on a nearly unloaded wheel, whose relaxation length
    /// shrinks with its load), so that the explicit scheme stays stable and accurate; at
    /// most [`SPLIT_MAX`] sub-steps.
    pub fn step(&self, x: &State, inp: Input, h: f64) -> State {
        let (k1, out) = self.deriv(x, inp);
        let q = h * out.relaxation_rate;
        if q <= RELAXATION_STEP_MAX {
            return self.rk4(x, &k1, inp, h);
        }
        let n = ((q / RELAXATION_STEP_MAX).ceil() as usize).min(SPLIT_MAX);
        let hs = h / n as f64;
        let mut y = *x;
        for _ in 0..n {
            let (k, _) = self.deriv(&y, inp);
            y = self.rk4(&y, &k, inp, hs);
        }
        y
    }

    /// One classical Runge-Kutta step from `x` with its derivative `k1`.
    fn rk4(&self, x: &State, k1: &State, inp: Input, h: f64) -> State {
        let add = |x: &State, k: &State, s: f64| {
            let mut o = *x;
            for i in 0..NX {
                o[i] += s * k[i];
            }
            o
        };
        let (k2, _) = self.deriv(&add(x, k1, h / 2.0), inp);
        let (k3, _) = self.deriv(&add(x, &k2, h / 2.0), inp);
        let (k4, _) = self.deriv(&add(x, &k3, h), inp);
        let mut o = *x;
        for i in 0..NX {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        o
    }
}

/// Largest h·u/σ of a Runge-Kutta step (its stability bound on the real axis is 2.79; the
/// margin keeps the tyre lag accurate).
pub const RELAXATION_STEP_MAX: f64 = 1.0;
/// Most sub-steps one integration step is split into.
pub const SPLIT_MAX: usize = 256;
