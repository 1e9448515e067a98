//! The measured channels of a handling record corrected to the CG and the road frame from
//! `[sensors]` of vehicle.toml ([`crate::io::sensors`], equations in
//! [`crate::signal::mounting`]), with what each correction changed at the record's largest
//! |a_y|; and, without the table, the effects left uncorrected that the data let size.
//!
//! Every record a fit or a simulation reads goes through [`apply`] (from
//! [`super::Folder::load`]). Without `[sensors]` it leaves the record untouched.
//!
//! The kinematic check: on steady samples (the runs of a steady-state file, else the
//! stretches of at least [`STEADY_MIN_S`] with |ṙ| below [`STEADY_YAW_ACCELERATION`] and
//! |a_y| above a third of its peak) a_y = u r
//! at the CG in the road frame (β̇ = 0). The least-squares ratio q = Σ a_y u r / Σ (u r)² is
//! compared with what the roll correction explains: a body-fixed accelerometer reads
//! a_y (1 + g K) (K the roll gradient φ/a_y), so q − 1 = g K; a record's own gradient
//! K_s = φ/a_s is taken over that reading, K_s = K/(1 + g K), so q − 1 = g K_s/(1 − g K_s). A departure from that beyond
//! [`KINEMATIC_TOLERANCE`] or three standard errors of q is warned about, with its size.
//!
//! The slip sensor's position from a steady circle read without `[sensors]` ([`slip_position`]):
//! on a steady circle of radius R = u/r (small angles) the CG's side slip is
//! β_CG = l2/R − α2, l2 the CG's distance ahead of the rear axle, and in the linear range the
//! rear axle carries m a_y l1/l, so α2 = m l1 a_y/(C2 l). A slip sensor x_s ahead of the CG
//! moves with the body's v + x_s r, so it reads β_s = β_CG + x_s r/u:
//!
//! ```text
//!   β_s = (l2 + x_s) · r/u − (m l1/(C2 l)) · a_y  [+ c_β]
//! ```
//!
//! fitted by least squares over the runs' means with |a_y| ≤ the cornering fit's linear range
//! ([`crate::ident::cornering::Options`]'s `ay_max`), with the sensor offset c_β when the runs
//! turn both ways (one way, r/u of a constant radius cannot be told from an offset). The
//! coefficient of r/u minus l2 (from vehicle.toml's axle loads) is x_s [m, + ahead], its 95%
//! interval the Student-t one of the fit. A body-fixed accelerometer's roll contamination
//! scales a_y and so only the second coefficient: x_s is unaffected.

use super::Test;
use crate::error::{Error, Result};
use crate::io::config::VehicleFile;
use crate::io::geometry::GeometryTable;
use crate::io::handling::MIN_SAMPLES;
use crate::io::sensors::{self, SensorsTable, DELAYED};
use crate::measurement::HandlingData;
use crate::signal::mounting::{self, Mounting, RollSource};
use crate::units::G;
use serde::Serialize;
use std::path::Path;

/// Steady samples have |ṙ| below this [rad/s²] (a J-turn's held part, a circle's runs).
pub const STEADY_YAW_ACCELERATION: f64 = 0.02;
/// Shortest stretch of calm samples counted as steady in a record without runs [s].
pub const STEADY_MIN_S: f64 = 0.5;
/// Smallest departure of a_y/(u r) from what the roll correction explains that is warned
/// about [-] (1%: speed-sensor scale errors and tyre-radius changes are a few tenths).
pub const KINEMATIC_TOLERANCE: f64 = 0.01;
/// Roll gradients of passenger cars [rad/(m/s²)] (2°/g to 6°/g), for the size of an
/// uncorrected roll contamination when neither a roll channel nor `[geometry]` gives one.
pub const TYPICAL_ROLL_GRADIENT: (f64, f64) = (0.00356, 0.01067);
/// The delay a sensitivity is stated for [s].
pub const DELAY_UNIT_S: f64 = 0.010;
/// The frequency a delay's phase lag is stated at [Hz] (the top of the yaw-dynamics band).
pub const DELAY_PHASE_AT_HZ: f64 = 2.0;

/// One correction applied to a record, sized where it matters most.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "correction", rename_all = "snake_case")]
pub enum Correction {
    /// A channel's known delay removed (the record shortened).
    Delay {
        /// The channel.
        channel: &'static str,
        /// Delay removed [s] (its `delay_s` plus its filter's group delay).
        delay_s: f64,
        /// Of it, the group delay of the channel's known filter [s] (0 without one).
        filter_s: f64,
        /// Samples dropped from the record's start and end, all channels.
        dropped: usize,
    },
    /// The IMU's lever arm to the CG, at the largest |a_y|.
    LeverArm {
        /// ρ of the IMU from the CG [m].
        rho_m: [f64; 3],
        /// Corrected − measured a_y there [m/s²].
        change: f64,
        /// Corrected a_y there [m/s²].
        ay: f64,
    },
    /// The body-fixed accelerometer's roll contamination removed, at the largest |a_y|.
    Roll {
        /// Corrected − measured a_y there [m/s²].
        change: f64,
        /// Corrected a_y there [m/s²].
        ay: f64,
        /// Roll angle there [rad].
        phi: f64,
        /// Roll gradient used, None when from the roll channel [rad/(m/s²)].
        gradient: Option<f64>,
    },
    /// A body-fixed accelerometer without a roll angle: not corrected.
    RollNotCorrected {
        /// Largest |a_y| [m/s²].
        ay: f64,
        /// The contamination g K a_y for [`TYPICAL_ROLL_GRADIENT`] [m/s²].
        typical: (f64, f64),
    },
    /// The slip sensor's position, at the largest |r|.
    SlipSensor {
        /// Its distance ahead of the CG [m].
        ahead_m: f64,
        /// Corrected − measured β there [rad].
        change: f64,
        /// r there [rad/s].
        r: f64,
    },
}

/// An effect left uncorrected (no `[sensors]` table), with its size.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "effect", rename_all = "snake_case")]
pub enum Uncorrected {
    /// A body-fixed accelerometer would read g sin φ more at the largest |a_y|.
    RollContamination {
        /// Largest |a_y| [m/s²].
        ay: f64,
        /// g sin φ there [m/s²], φ from the roll gradient (low, high: one value when K is
        /// known).
        size: (f64, f64),
        /// Where K came from.
        source: GradientSource,
    },
    /// The steady samples' a_y and u r disagree by more than roll explains.
    Kinematics(Kinematics),
    /// β is taken at the CG: a slip sensor 1 m ahead would read r/u more.
    SlipPosition {
        /// Largest |r/u| of the record [rad/m].
        per_metre: f64,
    },
    /// β is taken at the CG; the steady runs estimate where the slip sensor is.
    SlipEstimate(SlipEstimate),
    /// No delay is removed: `vdyn fit frf` estimates it; [`DELAY_UNIT_S`] would lag by
    /// `phase_deg` at [`DELAY_PHASE_AT_HZ`].
    Delay {
        /// 360° f d [deg].
        phase_deg: f64,
        /// What the case's fit file says (None: not looked up).
        fitted: Option<FittedDelay>,
    },
}

/// The delay of δ_s against a_y, r in the case's fit file (`[relaxation] delay_s`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum FittedDelay {
    /// No fit file of the case.
    NoFile {
        /// The fit file looked for.
        file: String,
    },
    /// The fit file does not read as TOML with a `[relaxation] delay_s` interval.
    Unreadable {
        /// The fit file.
        file: String,
        /// The parser's message.
        reason: String,
    },
    /// A fit file without `[relaxation]`.
    NotFitted {
        /// The fit file looked for.
        file: String,
    },
    /// The FRF fit found no delay.
    NoneFound {
        /// The fit file.
        file: String,
    },
    /// The FRF fit found one [s] (> 0: δ_s late), with its 95% interval.
    Found {
        /// The fit file.
        file: String,
        /// The delay.
        delay_s: crate::stats::Interval,
    },
}

/// The slip sensor's position estimated from a steady circle's runs (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SlipEstimate {
    /// x_s: distance of the slip sensor ahead of the CG [m].
    pub ahead_m: f64,
    /// Its 95% interval [m].
    pub ci95: [f64; 2],
    /// Runs used.
    pub runs: usize,
    /// The largest |a_y| of a run used [m/s²].
    pub ay_max: f64,
    /// Whether a β offset was fitted (runs in both directions).
    pub offset: bool,
}

impl SlipEstimate {
    /// The interval excludes the CG.
    pub fn off_cg(&self) -> bool {
        self.ci95[0] > 0.0 || self.ci95[1] < 0.0
    }
}

/// Fewest runs in the linear range for [`slip_position`] beyond its parameters.
pub const SLIP_MIN_DOF: usize = 2;

/// The slip sensor's position x_s from the runs of steady circle `d` (module doc), `l2` the
/// CG's distance ahead of the rear axle [m]. None without runs or β, or with too few runs
/// in the linear range.
pub fn slip_position(d: &HandlingData, l2: f64) -> Option<SlipEstimate> {
    d.run.as_ref()?;
    let ay_max = crate::ident::cornering::Options::default().ay_max;
    let runs: Vec<_> = crate::ident::cornering::run_means(d)
        .ok()?
        .into_iter()
        .filter(|m| m.ay.abs() <= ay_max && m.vx >= mounting::MIN_SPEED && m.r != 0.0)
        .collect();
    let left = runs.iter().filter(|m| m.r > 0.0).count();
    let offset = left >= 2 && runs.len() - left >= 2;
    let p = if offset { 3 } else { 2 };
    let n = runs.len();
    if n < p + SLIP_MIN_DOF {
        return None;
    }
    let x = nalgebra::DMatrix::from_fn(n, p, |i, j| match j {
        0 => runs[i].r / runs[i].vx,
        1 => -runs[i].ay,
        _ => 1.0,
    });
    let y = nalgebra::DVector::from_iterator(n, runs.iter().map(|m| m.beta));
    let xtx = x.transpose() * &x;
    let inv = xtx.try_inverse()?;
    let coef = &inv * x.transpose() * &y;
    let resid = &y - &x * &coef;
    let dof = n - p;
    let s2 = resid.norm_squared() / dof as f64;
    let half = crate::stats::t_quantile_975(dof) * (s2 * inv[(0, 0)]).sqrt();
    let ahead_m = coef[0] - l2;
    Some(SlipEstimate {
        ahead_m,
        ci95: [ahead_m - half, ahead_m + half],
        runs: n,
        ay_max: runs.iter().fold(0.0f64, |m, r| m.max(r.ay.abs())),
        offset,
    })
}

/// Where a roll gradient came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GradientSource {
    /// The record's own roll channel.
    RollChannel,
    /// `[geometry]`'s roll stiffnesses and roll centres.
    Geometry,
    /// Passenger cars' range ([`TYPICAL_ROLL_GRADIENT`]).
    Typical,
}

/// The kinematic check of the module doc.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Kinematics {
    /// (q − 1) [%]: how much a_y reads above u r on the steady samples.
    pub percent: f64,
    /// Its standard error [%].
    pub se_percent: f64,
    /// g K [%]: what an uncorrected body-fixed accelerometer adds, when K is known (None for
    /// a corrected record, which should agree with u r).
    pub explained_percent: Option<f64>,
    /// Largest |a_y| of the steady samples [m/s²].
    pub ay: f64,
    /// Steady samples used.
    pub samples: usize,
}

impl Kinematics {
    fn tolerance(&self) -> f64 {
        (100.0 * KINEMATIC_TOLERANCE).max(3.0 * self.se_percent)
    }

    /// a_y and u r disagree beyond the tolerance by more than roll explains (neither a
    /// levelled or corrected accelerometer, 0, nor a body-fixed one, g K, fits).
    pub fn disagrees(&self) -> bool {
        let off = self.explained_percent.map_or(self.percent.abs(), |e| {
            self.percent.abs().min((self.percent - e).abs())
        });
        off > self.tolerance()
    }

    /// The disagreement is a body-fixed accelerometer's roll contamination (uncorrected).
    pub fn roll_explains(&self) -> bool {
        self.percent.abs() > self.tolerance()
            && self
                .explained_percent
                .is_some_and(|e| (self.percent - e).abs() <= self.tolerance())
    }
}

/// The mounting of one record.
#[derive(Clone, Debug, Serialize)]
pub struct RecordMounting {
    /// Which test (None for a file whose name is not one of the test programme's).
    pub test: Option<Test>,
    /// The corrections applied (empty without `[sensors]`).
    pub corrections: Vec<Correction>,
    /// Without `[sensors]`: the effects left uncorrected, sized.
    pub uncorrected: Vec<Uncorrected>,
    /// The kinematic check on the record as the fits read it, when it has steady samples.
    pub kinematics: Option<Kinematics>,
}

/// A `[geometry]` key of case `case`, the case's over the table's.
fn geometry_key(
    vf: &VehicleFile,
    case: &str,
    key: fn(&GeometryTable) -> Option<f64>,
) -> Option<f64> {
    let c = vf
        .cases
        .get(case)
        .and_then(|c| c.geometry.as_ref())
        .and_then(key);
    c.or_else(|| vf.geometry.as_ref().and_then(key))
}

/// The roll gradient φ/a_y [rad/(m/s²)] of case `case` from `[geometry]`'s roll stiffnesses
/// and roll centres (all of the mass sprung, as [`crate::ident::small_signal::TwoTrack`]):
/// m h'/(K_f + K_r − m g h'), h' = h − (rc_f b + rc_r a)/l. None without them.
pub fn geometry_roll_gradient(vf: &VehicleFile, vpath: &Path, case: &str) -> Option<f64> {
    let veh = vf.case(vpath, case).ok()?;
    let h = geometry_key(vf, case, |g| g.cg_height)?;
    let kf = geometry_key(vf, case, |g| g.roll_stiffness_front)?;
    let kr = geometry_key(vf, case, |g| g.roll_stiffness_rear)?;
    let rf = geometry_key(vf, case, |g| g.roll_centre_front)?;
    let rr = geometry_key(vf, case, |g| g.roll_centre_rear)?;
    let (a, b, m) = (veh.a(), veh.b(), veh.mass());
    let arm = h - (rf * b + rr * a) / (a + b);
    let net = kf + kr - m * G * arm;
    (net > 0.0).then(|| m * arm / net)
}

/// The [`Mounting`] of case `case` from `[sensors]`: positions relative to its CG
/// (x + a, y, z − h_cg), delays, and the roll gradient of `[geometry]`. None without the
/// table; an error when a position is given and the case has no `cg_height`.
pub fn mounting_of(vf: &VehicleFile, vpath: &Path, case: &str) -> Result<Option<Mounting>> {
    let Some(s) = &vf.sensors else {
        return Ok(None);
    };
    let veh = vf.case(vpath, case)?;
    let a = veh.a();
    let h = geometry_key(vf, case, |g| g.cg_height);
    let rel = |p: [f64; 3], key: &str| -> Result<[f64; 3]> {
        let h = h.ok_or_else(|| {
            Error::file(
                vpath,
                format!("sensors.{key} is given but case '{case}' has no CG height: the lever arm's height is unknown"),
                "add cg_height (m) to [geometry] or [cases.<name>.geometry]",
            )
        })?;
        Ok([p[0] + a, p[1], p[2] - h])
    };
    let imu = match s.imu_position_m {
        Some(p) => Some((rel(p, "imu_position_m")?, s.imu_body_fixed.unwrap_or(true))),
        None => None,
    };
    let slip = match s.slip_sensor_position_m {
        Some(p) => Some(rel(p, "slip_sensor_position_m")?),
        None => None,
    };
    Ok(Some(Mounting {
        imu,
        slip,
        delays: s.delays(),
        roll_gradient: geometry_roll_gradient(vf, vpath, case),
        g: G,
    }))
}

/// Corrects record `d` of case `case` to the CG and the road frame when vehicle.toml (at
/// `vpath`) has `[sensors]`, and lists the corrections. A roll channel in degrees, or a
/// record the delays shorten below [`MIN_SAMPLES`], is an error naming the file.
pub fn apply(
    vf: &VehicleFile,
    vpath: &Path,
    case: &str,
    d: &mut HandlingData,
) -> Result<Vec<Correction>> {
    let Some(m) = mounting_of(vf, vpath, case)? else {
        return Ok(Vec::new());
    };
    if let Some(roll) = &d.roll {
        sensors::check_roll_channel(&d.path, roll, &d.ay)?;
    }
    let e = mounting::correct(d, &m);
    if d.t.len() < MIN_SAMPLES {
        return Err(Error::file(
            &d.path,
            format!(
                "removing the [sensors] delays leaves {} samples (at least {MIN_SAMPLES} needed)",
                d.t.len()
            ),
            "check sensors.delay_s of vehicle.toml (seconds) or use a longer record",
        ));
    }
    let mut out = Vec::new();
    let dropped = e.trimmed.0 + e.trimmed.1;
    for (channel, delay_s) in DELAYED.iter().zip(m.delays) {
        let present = match *channel {
            "beta" => d.beta.is_some(),
            "roll" => d.roll.is_some(),
            _ => true,
        };
        if delay_s != 0.0 && present {
            let filter_s = vf
                .sensors
                .as_ref()
                .and_then(|s| s.filter.get(*channel))
                .map_or(0.0, sensors::filter_delay);
            out.push(Correction::Delay {
                channel,
                delay_s,
                filter_s,
                dropped,
            });
        }
    }
    if let Some((rho_m, _)) = m.imu {
        out.push(Correction::LeverArm {
            rho_m,
            change: e.lever,
            ay: e.ay,
        });
    }
    match e.roll {
        RollSource::Channel | RollSource::Gradient(_) if m.imu.is_some_and(|(_, b)| b) => {
            out.push(Correction::Roll {
                change: e.frame,
                ay: e.ay,
                phi: e.phi,
                gradient: match e.roll {
                    RollSource::Gradient(k) => Some(k),
                    _ => None,
                },
            })
        }
        RollSource::Unknown => {
            let ay = e.ay.abs();
            let (lo, hi) = TYPICAL_ROLL_GRADIENT;
            out.push(Correction::RollNotCorrected {
                ay,
                typical: (G * lo * ay, G * hi * ay),
            });
        }
        _ => {}
    }
    if let (Some(rho), Some((r, _, change))) = (m.slip, e.beta) {
        out.push(Correction::SlipSensor {
            ahead_m: rho[0],
            change,
            r,
        });
    }
    Ok(out)
}

/// The kinematic check of the module doc on `d`, with `explained` = g K [-] (None when the
/// record is corrected); None with fewer than half a second of steady samples.
pub fn kinematics(d: &HandlingData, explained: Option<f64>) -> Option<Kinematics> {
    let peak = d.ay.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let calm = |k: usize| match &d.run {
        Some(run) => run[k] >= 1.0,
        None => {
            mounting::derivative_at(&d.r, d.fs, k).abs() < STEADY_YAW_ACCELERATION
                && d.ay[k].abs() > peak / 3.0
        }
    };
    // Without runs, only stretches calm for STEADY_MIN_S are steady: a multisine passes
    // the thresholds for a few samples at a time while β still changes.
    let min_len = if d.run.is_some() {
        1
    } else {
        ((STEADY_MIN_S * d.fs).round() as usize).max(1)
    };
    // The steady stretches as index ranges (few), so that a long record is not copied.
    let mut stretches: Vec<std::ops::Range<usize>> = Vec::new();
    let mut start = 0;
    for k in 0..=d.ay.len() {
        if k == d.ay.len() || !calm(k) {
            if k - start >= min_len {
                stretches.push(start..k);
            }
            start = k + 1;
        }
    }
    let steady = || stretches.iter().flat_map(|s| s.clone());
    let (mut num, mut den, mut count) = (0.0, 0.0, 0usize);
    for k in steady() {
        let ur = d.vx[k] * d.r[k];
        num += d.ay[k] * ur;
        den += ur * ur;
        count += 1;
    }
    if (count as f64) < 0.5 * d.fs || count < 10 || den <= 0.0 {
        return None;
    }
    let q = num / den;
    let (mut ss, mut ay) = (0.0, 0.0f64);
    for k in steady() {
        ss += (d.ay[k] - q * d.vx[k] * d.r[k]).powi(2);
        ay = ay.max(d.ay[k].abs());
    }
    let se = (ss / (count as f64 - 1.0) / den).sqrt();
    Some(Kinematics {
        percent: 100.0 * (q - 1.0),
        se_percent: 100.0 * se,
        explained_percent: explained.map(|e| 100.0 * e),
        ay,
        samples: count,
    })
}

/// The roll gradient of an uncorrected record: its roll channel's, else `[geometry]`'s
/// (`geometry`), else None.
fn uncorrected_gradient(d: &HandlingData, geometry: Option<f64>) -> Option<(f64, GradientSource)> {
    let own = d
        .roll
        .as_ref()
        .and_then(|x| sensors::roll_gradient(x, &d.ay));
    own.map(|k| (k, GradientSource::RollChannel))
        .or(geometry.map(|k| (k, GradientSource::Geometry)))
}

/// What is known of the car beyond a record, for [`uncorrected`].
#[derive(Clone, Debug, Default)]
pub struct Known {
    /// The roll gradient of `[geometry]` [rad/(m/s²)].
    pub geometry_gradient: Option<f64>,
    /// The CG's distance ahead of the rear axle l2 [m] (from the case's axle loads).
    pub l2: Option<f64>,
    /// The case's fit file's delay (None: not looked up).
    pub fitted_delay: Option<FittedDelay>,
}

/// The effects left uncorrected in a record read without `[sensors]`, sized from the data,
/// and its kinematic check (explained by roll when a gradient is known: the IMU may be
/// body-fixed).
pub fn uncorrected(d: &HandlingData, known: Known) -> (Vec<Uncorrected>, Option<Kinematics>) {
    let geometry_gradient = known.geometry_gradient;
    let ay = d.ay.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let k = uncorrected_gradient(d, geometry_gradient);
    // g sin φ at the largest measured |a_y| = a_s, as a fraction of a_s: the record's own
    // gradient is φ over a_s itself; a gradient K over the true a_y (geometry, typical
    // cars) gives φ = K a_s/(1 + g K). Against u r (the true a_y) the body-fixed reading is
    // 1 + g K high, i.e. g K_s/(1 − g K_s) for the record's own K_s.
    let share = |k: f64, s: GradientSource| match s {
        GradientSource::RollChannel => G * k,
        _ => G * k / (1.0 + G * k),
    };
    let (lo, hi, source) = match k {
        Some((k, s)) => (share(k, s), share(k, s), s),
        None => (
            share(TYPICAL_ROLL_GRADIENT.0, GradientSource::Typical),
            share(TYPICAL_ROLL_GRADIENT.1, GradientSource::Typical),
            GradientSource::Typical,
        ),
    };
    let mut out = vec![Uncorrected::RollContamination {
        ay,
        size: (lo * ay, hi * ay),
        source,
    }];
    let kin = kinematics(d, k.map(|(k, s)| share(k, s) / (1.0 - share(k, s))));
    if let Some(kin) = kin.filter(|k| k.disagrees() || k.roll_explains()) {
        out.push(Uncorrected::Kinematics(kin));
    }
    let estimate = known.l2.and_then(|l2| slip_position(d, l2));
    if let Some(e) = estimate {
        out.push(Uncorrected::SlipEstimate(e));
    } else if d.beta.is_some() {
        let per_metre =
            d.r.iter()
                .zip(&d.vx)
                .filter(|(_, u)| **u >= mounting::MIN_SPEED)
                .fold(0.0f64, |m, (r, u)| m.max((r / u).abs()));
        out.push(Uncorrected::SlipPosition { per_metre });
    }
    out.push(Uncorrected::Delay {
        phase_deg: 360.0 * DELAY_PHASE_AT_HZ * DELAY_UNIT_S,
        fitted: known.fitted_delay,
    });
    (out, kin)
}

/// The mounting of one record as the fits read it: corrected with `[sensors]`, or its
/// uncorrected effects without.
pub fn record(
    vf: &VehicleFile,
    vpath: &Path,
    case: &str,
    test: Option<Test>,
    mut d: HandlingData,
    fitted_delay: Option<FittedDelay>,
) -> Result<RecordMounting> {
    if vf.sensors.is_some() {
        let corrections = apply(vf, vpath, case, &mut d)?;
        Ok(RecordMounting {
            test,
            corrections,
            uncorrected: Vec::new(),
            kinematics: kinematics(&d, None),
        })
    } else {
        let known = Known {
            geometry_gradient: geometry_roll_gradient(vf, vpath, case),
            l2: Some(vf.case(vpath, case)?.b()),
            fitted_delay,
        };
        let (uncorrected, kinematics) = uncorrected(&d, known);
        Ok(RecordMounting {
            test,
            corrections: Vec::new(),
            uncorrected,
            kinematics,
        })
    }
}

/// The uncorrected effects of a record of no known case (no `[geometry]` gradient).
pub fn record_uncorrected(d: &HandlingData) -> RecordMounting {
    let (uncorrected, kinematics) = uncorrected(d, Known::default());
    RecordMounting {
        test: None,
        corrections: Vec::new(),
        uncorrected,
        kinematics,
    }
}

/// The handling tests of a case, in the order the report lists their records.
pub const TESTS: [Test; 4] = [
    Test::SteadyState,
    Test::PseudoRandom,
    Test::Jturn,
    Test::LaneChange,
];

/// The mounting of every handling record of one case, as the report shows it.
#[derive(Clone, Debug, Serialize)]
pub struct CaseMounting {
    /// The `[sensors]` table in use (none: the records are read as they are).
    pub in_use: InUse,
    /// One per test of [`TESTS`], in that order.
    pub records: Vec<RecordMounting>,
}

impl CaseMounting {
    /// Whether the records were corrected from `[sensors]`.
    pub fn corrected(&self) -> bool {
        self.in_use.0.is_some()
    }
}

/// The mounting of case `case`'s records in `folder`: each read as recorded and passed
/// through [`record`] (the same correction [`super::Folder::load`] applies).
pub fn case(folder: &super::Folder, vf: &VehicleFile, case: &str) -> Result<CaseMounting> {
    let vpath = folder.vehicle_path();
    let records = TESTS
        .iter()
        .map(|&t| {
            record(
                vf,
                &vpath,
                case,
                Some(t),
                folder.load_raw(vf, t, case)?,
                None,
            )
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(CaseMounting {
        in_use: InUse(vf.sensors.clone()),
        records,
    })
}

/// The `[sensors]` mounting in use, as `vdyn inspect` and the report state it.
#[derive(Clone, Debug, Serialize)]
pub struct InUse(pub Option<SensorsTable>);

fn position(p: [f64; 3]) -> String {
    format!("x {:+.3} m, y {:+.3} m, z {:.3} m", p[0], p[1], p[2])
}

impl std::fmt::Display for InUse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Some(s) = &self.0 else {
            return write!(
                f,
                "none: channels taken as at the CG, road frame, simultaneous"
            );
        };
        let mut parts = Vec::new();
        if let Some(p) = s.imu_position_m {
            let how = if s.imu_body_fixed.unwrap_or(true) {
                "body-fixed"
            } else {
                "levelled"
            };
            parts.push(format!("IMU {how} at {}", position(p)));
        }
        if let Some(p) = s.slip_sensor_position_m {
            parts.push(format!("slip sensor at {}", position(p)));
        }
        for (c, d) in DELAYED.iter().zip(s.delays()) {
            if d != 0.0 {
                parts.push(format!("{c} {:.1} ms late", 1e3 * d));
            }
        }
        if parts.is_empty() {
            return write!(f, "[sensors] table with nothing to correct");
        }
        write!(
            f,
            "{} (positions from the front axle's centre at ground level)",
            parts.join("; ")
        )
    }
}

impl std::fmt::Display for Correction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pct = |c: f64, a: f64| {
            if a.abs() > 0.0 {
                100.0 * c / a.abs()
            } else {
                0.0
            }
        };
        match self {
            Correction::Delay { channel, delay_s, filter_s, dropped } => {
                let of = match (*filter_s > 0.0, (delay_s - filter_s).abs() > 1e-12) {
                    (true, true) => format!(" ({:.1} ms of it the filter's group delay)", 1e3 * filter_s),
                    (true, false) => " (the filter's group delay)".to_string(),
                    _ => String::new(),
                };
                write!(f, "{channel}: {:.1} ms delay removed{of}, {dropped} samples dropped", 1e3 * delay_s)
            }
            Correction::LeverArm { rho_m, change, ay } => write!(
                f,
                "a_y: lever arm (IMU {:+.2} m, {:+.2} m, {:+.2} m from the CG) {change:+.3} m/s² ({:+.1}%) at {:.2} m/s²",
                rho_m[0], rho_m[1], rho_m[2], pct(*change, *ay), ay.abs()
            ),
            Correction::Roll { change, ay, phi, gradient } => {
                let from = match gradient {
                    Some(k) => format!("roll from the gradient {:.2}°/g", k.to_degrees() * G),
                    None => "roll channel".to_string(),
                };
                write!(f, "a_y: roll contamination {change:+.3} m/s² ({:+.1}%) at {:.2} m/s² (φ = {:.2}°, {from})", pct(*change, *ay), ay.abs(), phi.to_degrees())
            }
            Correction::RollNotCorrected { ay, typical } => write!(
                f,
                "a_y: body-fixed IMU but no roll channel and no roll gradient in [geometry]: roll not corrected; at {ay:.2} m/s² it reads {:.2} to {:.2} m/s² high on a car of 2-6°/g",
                typical.0, typical.1
            ),
            Correction::SlipSensor { ahead_m, change, r } => write!(
                f,
                "β: slip sensor {:.2} m {} the CG, {change:+.4} rad at r = {r:.3} rad/s",
                ahead_m.abs(),
                if *ahead_m >= 0.0 { "ahead of" } else { "behind" }
            ),
        }
    }
}

impl std::fmt::Display for Uncorrected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Uncorrected::RollContamination { ay, size, source } => {
                let from = match source {
                    GradientSource::RollChannel => "the record's roll gradient",
                    GradientSource::Geometry => "the roll gradient of [geometry]",
                    GradientSource::Typical => "a car of 2-6°/g",
                };
                let pct = |v: f64| 100.0 * v / ay.max(f64::MIN_POSITIVE);
                if size.0 == size.1 {
                    write!(f, "a_y not corrected for roll: if the IMU is body-fixed it reads {:.2} m/s² ({:.1}%) high at {ay:.2} m/s² ({from})", size.0, pct(size.0))
                } else {
                    write!(f, "a_y not corrected for roll: if the IMU is body-fixed it reads {:.2} to {:.2} m/s² high at {ay:.2} m/s² ({from})", size.0, size.1)
                }
            }
            Uncorrected::Kinematics(k) => write!(f, "{k}"),
            Uncorrected::SlipPosition { per_metre } => write!(
                f,
                "β taken as at the CG: a slip sensor 1 m ahead of it reads {per_metre:.4} rad more at this record's largest r/u"
            ),
            Uncorrected::SlipEstimate(e) => {
                // No "-0.00": a value that rounds to zero is printed as +0.00.
                let z = |v: f64| if v.abs() < 0.005 { 0.0 } else { v };
                let how = format!(
                    "{:+.2} [{:+.2}, {:+.2}] m",
                    z(e.ahead_m),
                    z(e.ci95[0]),
                    z(e.ci95[1])
                );
                if e.off_cg() {
                    write!(f, "β reads as a slip sensor {how} ahead of the CG (from the runs' kinematic slip angle at low a_y: {} runs up to {:.1} m/s²); give [sensors] slip_sensor_position_m", e.runs, e.ay_max)
                } else {
                    write!(f, "β consistent with a slip sensor at the CG ({how} ahead of it, from {} runs up to {:.1} m/s²)", e.runs, e.ay_max)
                }
            }
            Uncorrected::Delay { phase_deg, fitted } => {
                write!(f, "no channel delay removed: a delay of δ_s against the responses is estimated by `vdyn fit frf --relaxation` (its delay test)")?;
                match fitted {
                    Some(FittedDelay::NoFile { file }) => write!(f, "; there is no fit file {file} yet")?,
                    Some(FittedDelay::Unreadable { file, reason }) => write!(f, "; {file} does not read ({reason})")?,
                    Some(FittedDelay::NotFitted { file }) => write!(f, "; {file} holds no relaxation fit yet")?,
                    Some(FittedDelay::NoneFound { file }) => write!(f, "; the relaxation fit in {file} found none")?,
                    Some(FittedDelay::Found { file, delay_s }) => write!(
                        f,
                        "; the relaxation fit in {file} found δ_s {:.1} ms late [{:.1}, {:.1}] (95%)",
                        1e3 * delay_s.value, 1e3 * delay_s.ci95[0], 1e3 * delay_s.ci95[1]
                    )?,
                    None => {}
                }
                write!(
                    f,
                    "; for scale, each {:.0} ms of delay lags the responses {phase_deg:.1}° at {DELAY_PHASE_AT_HZ} Hz",
                    1e3 * DELAY_UNIT_S
                )
            }
        }
    }
}

impl std::fmt::Display for Kinematics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "steady a_y reads {:+.2} ± {:.2}% against u·r (at up to {:.2} m/s², {} samples)",
            self.percent, self.se_percent, self.ay, self.samples
        )?;
        match (self.roll_explains(), self.disagrees(), self.explained_percent) {
            (true, _, Some(e)) => write!(f, ": as a body-fixed IMU's roll contamination would ({e:+.2}%); give its [sensors] imu_position_m and imu_body_fixed = true"),
            (_, true, Some(e)) => write!(f, ": more than the roll correction explains (0 or {e:+.2}%): check the speed's scale, the IMU's alignment or its lever arm"),
            (_, true, None) => write!(f, ": the corrected channels disagree beyond {:.1}%: check [sensors] and the speed's scale", self.tolerance()),
            _ => write!(f, ": they agree"),
        }
    }
}
