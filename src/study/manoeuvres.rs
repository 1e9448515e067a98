//! Items 2j-2k: the measured steering drives the fitted single-track models (without and with
//! relaxation) through the J-turn and the double lane change, compared with the measured a_y
//! and r; and the comparison of the two manoeuvres with its reasons in numbers.
//!
//! Whether relaxation improves a manoeuvre, and whether the lane change is predicted less
//! well than the J-turn, are decided per case and output from the fit % values. The reasons
//! offered for a difference are the numbers that can cause it: the peak |a_y| against the
//! fitted linear range, the speed variation (the models run at one speed unless asked to
//! follow the measured one), and the frequency below which 90% of the steering power lies.
//!
//! The record is zeroed on its straight lead-in first ([`super::zeroing`]): the models start
//! at rest, so a steering-wheel zero, an accelerometer bias or a gyro bias left in the record
//! would be counted as model error (a steering zero of 0.3° alone moves a_y by some
//! 0.07 m/s² at 100 km/h). The zeros removed are part of the result; a record without a
//! lead-in of at least [`super::zeroing::LEAD_IN_MIN`] is compared as measured.

use super::dynamics::CaseModels;
use super::verdict::{
    LaneVsJturn, LaneVsJturnInputs, RelaxEffect, RelaxVerdict, FIT_DECIMALS, RESPONSE_TIME_DECIMALS,
};
use super::{Folder, InputFile, Test};
use crate::error::{Error, Result};
use crate::io::config::VehicleFile;
use crate::io::handling::HandlingData;
use crate::lti::drive::Speed;
use crate::model::single_track::simulate;
use crate::signal;
use crate::signal::compare::{self, Metrics};
use crate::signal::iso7401::Peak;
use crate::signal::iso7401::{self, ResponseTimes};
use serde::Serialize;

/// The J-turn's default speed [km/h] (the exercise's 100 km/h).
pub const JTURN_SPEED_KMH: f64 = 100.0;
/// Share of the steering power the steering-frequency number covers.
pub const STEER_POWER_SHARE: f64 = 0.9;
/// A constant simulation speed more than this far from the record's mean speed is warned
/// about [% of the mean]: the fitted models then predict a manoeuvre that was not driven.
pub const SPEED_MISMATCH_PERCENT: f64 = 10.0;

/// The parameters a simulation takes from its fit file, with their units in the names.
#[derive(Clone, Debug, Serialize)]
pub struct ParamsUsed {
    /// The fit file.
    pub fit_file: String,
    /// Izz of the model without relaxation ([yaw_inertia]) [kg m²].
    pub izz_no_relaxation_kg_m2: f64,
    /// Izz of the model with relaxation ([relaxation]) [kg m²].
    pub izz_relaxation_kg_m2: f64,
    /// Front axle cornering stiffness C1 [N/rad] (of `c_source`).
    pub c1_n_per_rad: f64,
    /// Rear axle cornering stiffness C2 [N/rad] (of `c_source`).
    pub c2_n_per_rad: f64,
    /// Where C1, C2 come from.
    pub c_source: crate::ident::frf_uncertainty::CSource,
    /// Tyre lateral stiffness per axle k ([relaxation]) [N/m].
    pub k_n_per_m: f64,
    /// Relaxation lengths σ1 = C1/k, σ2 = C2/k [m].
    pub sigma_m: [f64; 2],
}

impl ParamsUsed {
    /// What the models of `fit` hold.
    pub fn of(fit: &std::path::Path, m: &CaseModels) -> Self {
        let (s1, s2) = m.relaxed.relaxation_lengths(m.k);
        ParamsUsed {
            fit_file: fit.display().to_string(),
            izz_no_relaxation_kg_m2: m.rigid.izz,
            izz_relaxation_kg_m2: m.relaxed.izz,
            c1_n_per_rad: m.relaxed.c1,
            c2_n_per_rad: m.relaxed.c2,
            c_source: m.c_source,
            k_n_per_m: m.k,
            sigma_m: [s1, s2],
        }
    }
}

/// Which manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Manoeuvre {
    /// Item 2j.
    Jturn,
    /// Item 2k.
    LaneChange,
}

impl Manoeuvre {
    fn test(self) -> Test {
        match self {
            Manoeuvre::Jturn => Test::Jturn,
            Manoeuvre::LaneChange => Test::LaneChange,
        }
    }
    /// "J-turn" or "double lane change".
    pub fn title(self) -> &'static str {
        match self {
            Manoeuvre::Jturn => "J-turn",
            Manoeuvre::LaneChange => "double lane change",
        }
    }
}

/// The speed the models run at.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedChoice {
    /// The manoeuvre's default: 100 km/h for the J-turn, the measured mean for the lane
    /// change (as the exercise asks).
    Default,
    /// A constant speed [km/h].
    Kmh(f64),
    /// The mean of the measured vx.
    Measured,
    /// The measured vx, sample by sample.
    Varying,
}

/// The speed a manoeuvre's models actually ran at (worded in [`super::wording`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunSpeed {
    /// A constant speed that was given (or the J-turn's default) [km/h].
    Constant {
        /// [km/h].
        kmh: f64,
    },
    /// The mean of the measured vx, held constant [km/h].
    MeasuredMean {
        /// [km/h].
        kmh: f64,
    },
    /// The measured vx, sample by sample.
    MeasuredVarying,
}

/// summary.json keeps the speed as the sentence the report prints.
impl Serialize for RunSpeed {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Metrics of one model.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ModelMetrics {
    /// a_y [m/s²].
    pub ay: Metrics,
    /// r [rad/s].
    pub r: Metrics,
}

/// Response times of a record (J-turn).
#[derive(Clone, Debug, Serialize)]
pub struct ResponseRow {
    /// "measured", "no relaxation" or "relaxation".
    pub source: String,
    /// Of a_y.
    pub ay: ResponseTimes,
    /// Of r.
    pub r: ResponseTimes,
    /// 95% intervals of the a_y and r response times [s] (None: no response time).
    pub response_time_ci95: [Option<[f64; 2]>; 2],
    /// 95% intervals of the a_y and r peaks (None: no overshoot, or not in every draw).
    pub peak_ci95: [Option<PeakInterval>; 2],
    /// Of a model: how many of the [`RESPONSE_DRAWS`] draws overshoot, for a_y and r.
    pub overshooting_draws: Option<[usize; 2]>,
    /// How they were obtained.
    pub interval: ResponseInterval,
}

/// The 95% interval of an ISO 7401 peak: its peak response time and its overshoot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PeakInterval {
    /// Peak response time [s].
    pub time_s: [f64; 2],
    /// Overshoot over the steady state [%].
    pub overshoot_percent: [f64; 2],
}

/// How the interval of an ISO 7401 response time was obtained. A peak's interval is got
/// the same way: a measured peak's from the noise (the samples within 1.96·√2·σ_y of the
/// peak's height around it, and 1.96·σ_y·√(1 + 1/n_last) over the rise for the overshoot), a
/// model's from the same draws (only when every draw overshoots).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ResponseInterval {
    /// A measured response time: the sensor noise moves the 90% crossing by σ_y/|ẏ| (σ_y
    /// the output's scatter over its last second about the steady state, ẏ the slope at the
    /// crossing, first order), and the 50% steering instant and the 90% crossing each lie
    /// somewhere within one sampling period (uniform, variance dt²/12 each): half-width
    /// 1.96·√(σ_t² + dt²/6).
    NoiseAndSampling,
    /// A model's response time: the 2.5% and 97.5% percentiles over [`RESPONSE_DRAWS`]
    /// simulations at draws of C1, C2, Izz, k ([`CaseModels::drawn`]); a model's response
    /// time has no noise, but it moves in steps of the sampling period, which the
    /// percentiles keep.
    Parameters,
}

/// Draws of the parameters behind a model's response-time interval (each a J-turn
/// simulation): the 2.5% and 97.5% quantiles of 200 draws scatter by about 9% of the
/// half-width, below the sampling period's step on these records.
pub const RESPONSE_DRAWS: usize = 200;

/// The 95% interval of the measured response time `rt` of `y` (found by the definitions of
/// [`iso7401::response_times`]), [`ResponseInterval::NoiseAndSampling`]; None without one.
fn measured_interval(t: &[f64], delta_s: &[f64], y: &[f64], rt: Option<f64>) -> Option<[f64; 2]> {
    let rt = rt?;
    let n = t.len().min(delta_s.len()).min(y.len());
    if n < 3 {
        return None;
    }
    let dt = t[1] - t[0];
    let last = ((1.0 / dt).round() as usize).clamp(1, n);
    let ds = delta_s[n - last..n].iter().sum::<f64>() / last as f64;
    let ys = y[n - last..n].iter().sum::<f64>() / last as f64;
    let d0 = delta_s[0];
    let k50 = (0..n).find(|&k| (delta_s[k] - d0).abs() >= 0.5 * (ds - d0).abs())?;
    let k90 = k50 + (rt / dt).round() as usize;
    if k90 < 1 || k90 + 1 >= n {
        return None;
    }
    let sigma = (y[n - last..n].iter().map(|v| (v - ys).powi(2)).sum::<f64>() / last as f64).sqrt();
    let slope = ((y[k90 + 1] - y[k90 - 1]) / (2.0 * dt)).abs();
    // y(t) − 0.1·y0 − 0.9·ys crosses zero: noise variance σ²(1 + 0.01 + 0.81/last).
    let sigma_t = sigma * (1.01 + 0.81 / last as f64).sqrt() / slope;
    let half = 1.959_963_984_540_054 * (sigma_t * sigma_t + dt * dt / 6.0).sqrt();
    half.is_finite()
        .then_some([(rt - half).max(0.0), rt + half])
}

/// The 95% interval of the measured peak `peak` of `y` by the noise (see [`ResponseInterval`]):
/// a parabola y ≈ c0 + c1 τ + c2 τ² fitted by least squares to the samples around the
/// highest one, out to where the response has fallen by a quarter of its overshoot (at least
/// 3 σ_y and 3 samples a side), gives the peak time τ* = −c1/(2 c2) and its variance by the
/// delta method with σ_y² (XᵀX)⁻¹ (σ_y the scatter over the last second), clipped to the
/// window (a flat top gives the window itself) and widened to hold the highest sample; never narrower
/// than ±dt: a step response's peak is not symmetric, and the vertex of the parabola over that
/// window sits up to about one sampling period off it (8 ms at 100 Hz for ζ = 0.5, 1 Hz,
/// tested); the overshoot's
/// half-width is 1.96·σ_y·√(1 + 1/n_last) over the rise.
pub fn measured_peak_interval(
    t: &[f64],
    delta_s: &[f64],
    y: &[f64],
    peak: Option<Peak>,
) -> Option<PeakInterval> {
    let Some(Peak::At { time_s, .. }) = peak else {
        return None;
    };
    let n = t.len().min(delta_s.len()).min(y.len());
    let dt = t[1] - t[0];
    let last = ((1.0 / dt).round() as usize).clamp(1, n);
    let mean = |x: &[f64]| x[n - last..n].iter().sum::<f64>() / last as f64;
    let (ds, ys, d0, y0) = (mean(delta_s), mean(y), delta_s[0], y[0]);
    let k50 = (0..n).find(|&k| (delta_s[k] - d0).abs() >= 0.5 * (ds - d0).abs())?;
    let kp = (k50 + (time_s / dt).round() as usize).min(n - 1);
    let sigma = (y[n - last..n].iter().map(|v| (v - ys).powi(2)).sum::<f64>() / last as f64).sqrt();
    let rise = (ys - y0).abs();
    let height = |k: usize| (y[k] - y0).abs();
    let over = height(kp) - rise;
    let drop = (0.25 * over).max(3.0 * sigma);
    let reach = |step: isize| {
        let mut m = 0usize;
        loop {
            let k = kp as isize + step * (m as isize + 1);
            if k <= k50 as isize
                || k >= n as isize
                || (m >= 3 && height(k as usize) < height(kp) - drop)
            {
                return m;
            }
            m += 1;
        }
    };
    let (lo, hi) = (kp - reach(-1), kp + reach(1));
    // Normal equations of the parabola in τ = t − t[kp].
    let mut xtx = nalgebra::Matrix3::<f64>::zeros();
    let mut xty = nalgebra::Vector3::<f64>::zeros();
    for k in lo..=hi {
        let tau = t[k] - t[kp];
        let x = nalgebra::Vector3::new(1.0, tau, tau * tau);
        xtx += x * x.transpose();
        xty += x * height(k);
    }
    // The peak lies among the samples of the window; the parabola narrows that where it
    // has a clear maximum (c2 < 0), and the interval always holds the highest sample.
    let window = [t[lo] - t[k50], t[hi] - t[k50]];
    let z = 1.959_963_984_540_054;
    let vertex = xtx.try_inverse().and_then(|inv| {
        let c = inv * xty;
        let (c1, c2) = (c[1], c[2]);
        // ∂τ*/∂c = (0, −1/(2 c2), c1/(2 c2²)).
        let g = nalgebra::Vector3::new(0.0, -1.0 / (2.0 * c2), c1 / (2.0 * c2 * c2));
        let sd = sigma * (g.transpose() * inv * g)[(0, 0)].sqrt();
        let tp = t[kp] - t[k50] - c1 / (2.0 * c2);
        let half = (z * sd).max(dt);
        (c2 < 0.0 && tp.is_finite() && half.is_finite()).then_some([tp - half, tp + half])
    });
    let time = match vertex {
        Some(v) => [v[0].max(window[0]), v[1].min(window[1])],
        None => window,
    };
    let half = 100.0 * z * sigma * (1.0 + 1.0 / last as f64).sqrt() / rise;
    let over = 100.0 * over / rise;
    (rise > 0.0 && half.is_finite()).then_some(PeakInterval {
        time_s: [time[0].min(time_s), time[1].max(time_s)],
        overshoot_percent: [(over - half).max(0.0), over + half],
    })
}

/// The response-time and peak intervals of a model (`relax`: with relaxation) of `models`,
/// by simulations at [`RESPONSE_DRAWS`] draws of the parameters.
type ModelIntervals = (
    [Option<[f64; 2]>; 2],
    [Option<PeakInterval>; 2],
    Option<[usize; 2]>,
);

/// See [`ModelIntervals`].
fn model_intervals(
    models: &CaseModels,
    relax: bool,
    d: &HandlingData,
    sp: &Speed,
) -> ModelIntervals {
    let draws = super::derived::standard_normals::<4>(RESPONSE_DRAWS, super::eigen::SEED);
    let (mut ay, mut r) = (Vec::new(), Vec::new());
    let mut peaks: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
    for z in &draws {
        let m = models.drawn(&z[..]);
        let model = if relax {
            m.relaxed_model()
        } else {
            m.rigid_model()
        };
        let (a, y) = simulate(&model, &d.delta_s, d.dt(), sp);
        for (i, (out, rt)) in [(&a, &mut ay), (&y, &mut r)].into_iter().enumerate() {
            let times = iso7401::response_times(&d.t, &d.delta_s, out);
            if let Some(v) = times.response_time {
                rt.push(v);
            }
            if let Some(Peak::At {
                time_s,
                overshoot_percent,
            }) = times.peak
            {
                peaks[i].push((time_s, overshoot_percent));
            }
        }
    }
    // A draw without a response time (never reaching 90%) leaves the interval open, and a
    // draw without overshoot the peak's.
    let band =
        |v: &mut Vec<f64>| (v.len() == draws.len()).then(|| super::derived::percentiles95(v));
    let peak = |p: &[(f64, f64)]| {
        (p.len() == draws.len()).then(|| PeakInterval {
            time_s: super::derived::percentiles95(&mut p.iter().map(|x| x.0).collect::<Vec<_>>()),
            overshoot_percent: super::derived::percentiles95(
                &mut p.iter().map(|x| x.1).collect::<Vec<_>>(),
            ),
        })
    };
    (
        [band(&mut ay), band(&mut r)],
        [peak(&peaks[0]), peak(&peaks[1])],
        Some([peaks[0].len(), peaks[1].len()]),
    )
}

/// Does relaxation improve an output's fit?
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RelaxationEffect {
    /// Fit % change of a_y [points].
    pub ay_fit_change: f64,
    /// Fit % change of r [points].
    pub r_fit_change: f64,
    /// |model − measured| response time of a_y, without and with relaxation [s] (J-turn).
    pub ay_response_time_error_s: Option<[f64; 2]>,
    /// The same for r [s].
    pub r_response_time_error_s: Option<[f64; 2]>,
    /// The a_y and r fits, rigid → relaxation, at 0.1 point.
    pub fit: [RelaxEffect; 2],
    /// The a_y and r response-time errors, rigid → relaxation, at 1 ms (J-turn).
    pub response_time_error: [Option<RelaxEffect>; 2],
    /// Whether relaxation improves the prediction, from [`Self::fit`].
    pub verdict: RelaxVerdict,
}

impl RelaxationEffect {
    /// The changes from the rigid to the relaxation model and their verdicts.
    pub fn of(
        rigid: &ModelMetrics,
        relaxed: &ModelMetrics,
        rt_error: [Option<[f64; 2]>; 2],
    ) -> Self {
        let fit = [
            RelaxEffect::of(rigid.ay.fit_percent, relaxed.ay.fit_percent, FIT_DECIMALS),
            RelaxEffect::of(rigid.r.fit_percent, relaxed.r.fit_percent, FIT_DECIMALS),
        ];
        let rt =
            |e: Option<[f64; 2]>| e.map(|[a, b]| RelaxEffect::of(a, b, RESPONSE_TIME_DECIMALS));
        RelaxationEffect {
            ay_fit_change: relaxed.ay.fit_percent - rigid.ay.fit_percent,
            r_fit_change: relaxed.r.fit_percent - rigid.r.fit_percent,
            ay_response_time_error_s: rt_error[0],
            r_response_time_error_s: rt_error[1],
            fit,
            response_time_error: [rt(rt_error[0]), rt(rt_error[1])],
            verdict: RelaxVerdict::of(fit[0], fit[1]),
        }
    }
}

/// One manoeuvre of one case.
#[derive(Clone, Debug, Serialize)]
pub struct ManoeuvreStudy {
    /// Case.
    pub case: String,
    /// Which manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// The measurement file.
    pub input: InputFile,
    /// The C1, C2 the models hold.
    pub c_source: crate::ident::frf_uncertainty::CSource,
    /// The speed the models ran at.
    pub speed: RunSpeed,
    /// The speed choice.
    pub speed_choice: SpeedChoice,
    /// Mean measured speed [m/s].
    pub speed_mean: f64,
    /// Smallest measured speed [m/s].
    pub speed_min: f64,
    /// Largest measured speed [m/s].
    pub speed_max: f64,
    /// (max − min)/mean of the measured speed [%].
    pub speed_variation_percent: f64,
    /// The 2-state model.
    pub rigid: ModelMetrics,
    /// The relaxation model.
    pub relaxed: ModelMetrics,
    /// ISO 7401 response times (J-turn).
    pub response_times: Vec<ResponseRow>,
    /// Relaxation against none.
    pub relaxation_effect: RelaxationEffect,
    /// Peak |a_y| measured [m/s²].
    pub peak_ay: f64,
    /// Upper end of the fitted linear range [m/s²].
    pub linear_range: f64,
    /// Frequency below which 90% of the steering power lies [Hz].
    pub steer_f90_hz: f64,
    /// The sensor zeros removed on the straight lead-in (None: no lead-in, compared as
    /// measured).
    pub zeros: Option<super::zeroing::Zeros>,
    /// A constant speed far from the record's ([`SPEED_MISMATCH_PERCENT`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<super::Warning>,
    /// The measurement, zeroed on its lead-in.
    #[serde(skip)]
    pub data: HandlingData,
    /// Simulated a_y, r without and a_y, r with relaxation.
    #[serde(skip)]
    pub sims: [Vec<f64>; 4],
}

/// Runs one manoeuvre with the fitted models.
pub fn study(
    models: &CaseModels,
    which: Manoeuvre,
    mut d: HandlingData,
    input: InputFile,
    speed: SpeedChoice,
) -> Result<ManoeuvreStudy> {
    let zeros = super::zeroing::zero_on_lead_in(&mut d);
    let mean = signal::mean(&d.vx);
    let (sp, desc) = match speed {
        SpeedChoice::Default if which == Manoeuvre::Jturn => (
            Speed::Constant(crate::units::kmh_to_ms(JTURN_SPEED_KMH)),
            RunSpeed::Constant {
                kmh: JTURN_SPEED_KMH,
            },
        ),
        SpeedChoice::Default | SpeedChoice::Measured => (
            Speed::Constant(mean),
            RunSpeed::MeasuredMean {
                kmh: crate::units::ms_to_kmh(mean),
            },
        ),
        SpeedChoice::Varying => {
            if d.vx.iter().any(|v| *v <= 0.5) {
                return Err(Error::file(
                    &d.path,
                    "vx falls to zero: the model cannot be scheduled on it",
                    "use a constant --speed",
                ));
            }
            (Speed::Varying(d.vx.clone()), RunSpeed::MeasuredVarying)
        }
        SpeedChoice::Kmh(v) => {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(
                    "--speed",
                    format!("{v} km/h: the single-track model needs forward motion"),
                    "give a positive speed",
                ));
            }
            (
                Speed::Constant(crate::units::kmh_to_ms(v)),
                RunSpeed::Constant { kmh: v },
            )
        }
    };
    let mut warnings = Vec::new();
    if let Speed::Constant(v) = sp {
        if (v - mean).abs() > SPEED_MISMATCH_PERCENT / 100.0 * mean {
            warnings.push(super::Warning::SpeedFarFromRecord {
                speed_kmh: v * 3.6,
                measured_kmh: mean * 3.6,
                limit_percent: SPEED_MISMATCH_PERCENT,
            });
        }
    }
    // A linear single-track model is unstable above its critical speed √(−l/η) (η < 0): its
    // response grows without bound, which the fit % alone would not say.
    let top = match &sp {
        Speed::Constant(v) => *v,
        Speed::Varying(v) => v.iter().copied().fold(0.0, f64::max),
    };
    for (model, p) in [
        ("model without relaxation", &models.rigid),
        ("relaxation model", &models.relaxed),
    ] {
        if let Some(crit) = p.characteristic_speed() {
            if p.understeer_gradient() < 0.0 && top > crit {
                warnings.push(super::Warning::UnstableModel {
                    model,
                    speed_kmh: crate::units::ms_to_kmh(top),
                    critical_kmh: crate::units::ms_to_kmh(crit),
                });
            }
        }
    }
    let dt = d.dt();
    let (ay1, r1) = simulate(&models.rigid_model(), &d.delta_s, dt, &sp);
    let (ay2, r2) = simulate(&models.relaxed_model(), &d.delta_s, dt, &sp);
    let mut rt = Vec::new();
    if which == Manoeuvre::Jturn {
        for (name, a, r, relax) in [
            ("measured", &d.ay, &d.r, None),
            ("no relaxation", &ay1, &r1, Some(false)),
            ("relaxation", &ay2, &r2, Some(true)),
        ] {
            let ay = iso7401::response_times(&d.t, &d.delta_s, a);
            let rr = iso7401::response_times(&d.t, &d.delta_s, r);
            let ((ci, peak_ci, overshooting), interval) = match relax {
                None => (
                    (
                        [
                            measured_interval(&d.t, &d.delta_s, a, ay.response_time),
                            measured_interval(&d.t, &d.delta_s, r, rr.response_time),
                        ],
                        [
                            measured_peak_interval(&d.t, &d.delta_s, a, ay.peak),
                            measured_peak_interval(&d.t, &d.delta_s, r, rr.peak),
                        ],
                        None,
                    ),
                    ResponseInterval::NoiseAndSampling,
                ),
                Some(x) => (
                    model_intervals(models, x, &d, &sp),
                    ResponseInterval::Parameters,
                ),
            };
            rt.push(ResponseRow {
                source: name.into(),
                ay,
                r: rr,
                response_time_ci95: ci,
                peak_ci95: peak_ci,
                overshooting_draws: overshooting,
                interval,
            });
        }
    }
    let (vmin, vmax) =
        d.vx.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
    let rigid = ModelMetrics {
        ay: compare::metrics(&d.ay, &ay1, dt),
        r: compare::metrics(&d.r, &r1, dt),
    };
    let relaxed = ModelMetrics {
        ay: compare::metrics(&d.ay, &ay2, dt),
        r: compare::metrics(&d.r, &r2, dt),
    };
    let rt_err = |pick: fn(&ResponseRow) -> ResponseTimes| -> Option<[f64; 2]> {
        let m = pick(rt.first()?).response_time?;
        let a = pick(rt.get(1)?).response_time?;
        let b = pick(rt.get(2)?).response_time?;
        Some([(a - m).abs(), (b - m).abs()])
    };
    let relaxation_effect =
        RelaxationEffect::of(&rigid, &relaxed, [rt_err(|x| x.ay), rt_err(|x| x.r)]);
    Ok(ManoeuvreStudy {
        case: models.case.clone(),
        manoeuvre: which,
        c_source: models.c_source,
        input,
        speed: desc,
        speed_choice: speed,
        speed_mean: mean,
        speed_min: vmin,
        speed_max: vmax,
        speed_variation_percent: 100.0 * (vmax - vmin) / mean,
        rigid,
        relaxed,
        response_times: rt,
        relaxation_effect,
        peak_ay: d.ay.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        linear_range: models.linear_range,
        steer_f90_hz: compare::power_frequency(&d.delta_s, d.fs, STEER_POWER_SHARE),
        zeros,
        warnings,
        data: d,
        sims: [ay1, r1, ay2, r2],
    })
}

/// Reads the manoeuvre's file and runs [`study`].
pub fn run(
    folder: &Folder,
    vf: &VehicleFile,
    models: &CaseModels,
    which: Manoeuvre,
    speed: SpeedChoice,
) -> Result<ManoeuvreStudy> {
    let t = which.test();
    let path = folder.test_path(t, &models.case);
    let d = folder.load(vf, t, &models.case)?;
    study(models, which, d, InputFile::of(&path)?, speed)
}

/// The J-turn against the lane change of one case.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// Case.
    pub case: String,
    /// Fit % a_y, r: J-turn, 2-state.
    pub jturn_rigid: [f64; 2],
    /// J-turn, relaxation.
    pub jturn_relaxed: [f64; 2],
    /// Lane change, 2-state.
    pub lane_rigid: [f64; 2],
    /// Lane change, relaxation.
    pub lane_relaxed: [f64; 2],
    /// Peak |a_y| of the J-turn and the lane change [m/s²].
    pub peak_ay: [f64; 2],
    /// Upper end of the fitted linear range [m/s²].
    pub linear_range: f64,
    /// Speed variation of the J-turn and the lane change [%].
    pub speed_variation_percent: [f64; 2],
    /// 90% steering-power frequency of the J-turn and the lane change [Hz].
    pub steer_f90_hz: [f64; 2],
    /// In how many (model, output) pairs the lane change is predicted worse, and why.
    pub verdict: LaneVsJturn,
}

/// Compares the J-turn and the lane change of a case.
pub fn compare(j: &ManoeuvreStudy, l: &ManoeuvreStudy) -> Comparison {
    let f = |m: &ModelMetrics| [m.ay.fit_percent, m.r.fit_percent];
    let verdict = LaneVsJturn::of(&LaneVsJturnInputs {
        jturn_fits: [f(&j.rigid), f(&j.relaxed)],
        lane_fits: [f(&l.rigid), f(&l.relaxed)],
        peak_ay: [j.peak_ay, l.peak_ay],
        linear_range: l.linear_range,
        speed_variation_percent: [j.speed_variation_percent, l.speed_variation_percent],
        steer_f90_hz: [j.steer_f90_hz, l.steer_f90_hz],
    });
    Comparison {
        case: j.case.clone(),
        jturn_rigid: f(&j.rigid),
        jturn_relaxed: f(&j.relaxed),
        lane_rigid: f(&l.rigid),
        lane_relaxed: f(&l.relaxed),
        peak_ay: [j.peak_ay, l.peak_ay],
        linear_range: l.linear_range,
        speed_variation_percent: [j.speed_variation_percent, l.speed_variation_percent],
        steer_f90_hz: [j.steer_f90_hz, l.steer_f90_hz],
        verdict,
    }
}
