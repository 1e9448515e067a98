//! Part 1 of the study: the half-car ride model (items 1a-1h) and the damper optimisation.
//!
//! Each function takes the half-car parameters (and a road) and returns a typed result with
//! every number a table or sentence quotes, and the simulated records for the figures
//! (skipped in JSON). Units: SI, speeds of the results in m/s unless the name says km/h.

use super::verdict::{CrestFactor, DamperLimit, DamperSetting, Notch};
use super::Warning;
use crate::error::{Error, Result};
use crate::ident::damper::{self, DamperOptimum};
use crate::io::road::Road;
use crate::model::halfcar::drive::{self, LiftOff, StepTest, Trace};
use crate::model::halfcar::modes::{self, HalfCarMode};
use crate::model::halfcar::{out, HalfCar, HalfCarParams, Static};
use crate::plausible;
use crate::signal::road::{self as sroad, TrackAnalysis};
use crate::signal::{self, iso2631, Welch};
use serde::Serialize;

/// Output step of the flat-road, step and road rides [s] (the exercise's 1 ms).
pub const OUTPUT_STEP: f64 = 1e-3;
/// Welch segment of the acceleration spectra [samples] (4.096 s at 1 ms).
pub const SPECTRA_SEGMENT: usize = 4096;
/// Highest frequency of the spectra figure and of the wheelbase-filter marks [Hz].
pub const SPECTRA_F_MAX: f64 = 30.0;
/// A tyre force that changes by more than this share of k_t·height within one output step
/// marks the step's arrival at that tyre (the other axle's motion changes it gradually).
pub const ARRIVAL_JUMP_SHARE: f64 = 0.25;

/// Item 1a: sprung mass, CG and the static loads.
#[derive(Clone, Debug, Serialize)]
pub struct StaticsStudy {
    /// The parameters of halfcar.toml.
    pub params: HalfCarParams,
    /// The derived statics.
    pub statics: Static,
}

/// Item 1a.
pub fn statics(p: &HalfCarParams) -> StaticsStudy {
    StaticsStudy {
        params: p.clone(),
        statics: HalfCar::new(p.clone(), true).statics(),
    }
}

/// Settled values at the end of a flat-road run.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Settled {
    /// Front spring deflection [m] (compression +).
    pub spring_deflection_front: f64,
    /// Rear spring deflection [m].
    pub spring_deflection_rear: f64,
    /// Front tyre deflection [m].
    pub tyre_deflection_front: f64,
    /// Rear tyre deflection [m].
    pub tyre_deflection_rear: f64,
    /// CG displacement [m] (up +).
    pub z_cg: f64,
    /// Pitch angle [rad] (nose down +).
    pub pitch: f64,
    /// Front tyre force [N].
    pub tyre_force_front: f64,
    /// Rear tyre force [N].
    pub tyre_force_rear: f64,
}

/// Item 1d: the flat road.
#[derive(Clone, Debug, Serialize)]
pub struct FlatStudy {
    /// Springs and tyres preloaded (start in equilibrium).
    pub preload: bool,
    /// Duration [s].
    pub duration: f64,
    /// Largest |acceleration| of body and wheels over the run [m/s², rad/s²].
    pub max_acceleration: f64,
    /// Values at the end of the run.
    pub settled: Settled,
    /// The hand calculation (static deflection = load / stiffness).
    pub hand: Static,
    /// Largest |settled − hand| over the deflections and the CG [m].
    pub hand_difference: f64,
    /// The parameters used.
    pub params: HalfCarParams,
    /// The record.
    #[serde(skip)]
    pub trace: Trace,
}

/// Item 1d: `duration` s on a flat road from the undeflected geometry.
pub fn flat(p: &HalfCarParams, preload: bool, duration: f64) -> Result<FlatStudy> {
    plausible::DURATION.check_option("--duration", duration)?;
    plausible::work_size("--duration", duration, OUTPUT_STEP)?;
    let car = HalfCar::new(p.clone(), preload);
    let tr = drive::flat(&car, duration, OUTPUT_STEP);
    let s = car.statics();
    let last = |o: usize| *tr.ch(o).last().unwrap_or(&f64::NAN);
    let max_acceleration = [out::ACC_CG, out::ACC_PITCH, out::ACC_U1, out::ACC_U2]
        .iter()
        .map(|o| tr.ch(*o).iter().fold(0.0f64, |m, v| m.max(v.abs())))
        .fold(0.0, f64::max);
    let settled = Settled {
        spring_deflection_front: last(out::DEF_S1),
        spring_deflection_rear: last(out::DEF_S2),
        tyre_deflection_front: last(out::DEF_T1),
        tyre_deflection_rear: last(out::DEF_T2),
        z_cg: last(out::Z_CG),
        pitch: last(out::PITCH),
        tyre_force_front: last(out::FT1),
        tyre_force_rear: last(out::FT2),
    };
    let hand_difference = [
        settled.spring_deflection_front - s.spring_deflection_front,
        settled.spring_deflection_rear - s.spring_deflection_rear,
        settled.tyre_deflection_front - s.tyre_deflection_front,
        settled.tyre_deflection_rear - s.tyre_deflection_rear,
        settled.z_cg - s.z_cg,
    ]
    .iter()
    .fold(0.0f64, |m, v| m.max(v.abs()));
    Ok(FlatStudy {
        preload,
        duration,
        max_acceleration,
        settled,
        hand: s,
        hand_difference,
        params: p.clone(),
        trace: tr,
    })
}

/// Options of the step test (item 1e).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct StepOptions {
    /// Step height [m].
    pub height: f64,
    /// Distance to the step [m].
    pub at: f64,
    /// Forward speed [km/h] (km/h as every speed vdyn takes; the step test itself runs in SI).
    pub speed_kmh: f64,
    /// Unilateral tyre contact (F_t ≥ 0); false runs the linear model.
    pub unilateral: bool,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            height: 0.1,
            at: 20.0,
            speed_kmh: 36.0,
            unilateral: true,
        }
    }
}

/// Item 1e: the road step.
#[derive(Clone, Debug, Serialize)]
pub struct StepStudy {
    /// The options.
    pub options: StepOptions,
    /// When the step reaches the front and rear tyre by geometry [s].
    pub arrival_expected_s: [f64; 2],
    /// When the front tyre force first jumps [s].
    pub front_first_change_s: Option<f64>,
    /// When the rear tyre force first jumps [s].
    pub rear_first_change_s: Option<f64>,
    /// True when the front tyre reacts before the rear one.
    pub front_first: bool,
    /// Peak front tyre force [N].
    pub peak_tyre_force_front: f64,
    /// Peak rear tyre force [N].
    pub peak_tyre_force_rear: f64,
    /// Intervals of lost tyre contact.
    pub lift_off: Vec<LiftOff>,
    /// Wheelbase [m].
    pub wheelbase: f64,
    /// The record.
    #[serde(skip)]
    pub trace: Trace,
    /// The linear model's record (unilateral runs only), for comparison.
    #[serde(skip)]
    pub linear: Option<Trace>,
}

/// Item 1e: a road step, front axle first.
pub fn step(p: &HalfCarParams, o: StepOptions) -> Result<StepStudy> {
    plausible::SPEED_KMH.check_option("--speed", o.speed_kmh)?;
    plausible::ROAD_LENGTH.check_option("--at", o.at)?;
    // A step up or down: its height's magnitude is bounded.
    plausible::STEP_HEIGHT.check_option("|--height|", o.height.abs())?;
    let speed = crate::units::kmh_to_ms(o.speed_kmh);
    let car = HalfCar::new(p.clone(), true);
    let s = StepTest {
        height: o.height,
        at: o.at,
        speed,
        duration: (o.at + p.wheelbase) / speed + 2.0,
        dt: OUTPUT_STEP,
    };
    plausible::work_size("--speed/--at", s.duration, OUTPUT_STEP)?;
    let (tr, lift) = drive::step(&car, &s, o.unilateral, 10);
    let linear = o.unilateral.then(|| drive::step(&car, &s, false, 1).0);
    let jump = ARRIVAL_JUMP_SHARE * p.tyre_stiffness * o.height.abs();
    let first_change = |ch: usize| {
        let f = tr.ch(ch);
        (1..f.len())
            .find(|&k| (f[k] - f[k - 1]).abs() > jump)
            .map(|k| tr.t[k])
    };
    let peak = |ch: usize| tr.ch(ch).iter().fold(0.0f64, |m, v| m.max(*v));
    let (ff, rf) = (first_change(out::FT1), first_change(out::FT2));
    Ok(StepStudy {
        options: o,
        arrival_expected_s: [s.arrival(0, p.wheelbase), s.arrival(1, p.wheelbase)],
        front_first_change_s: ff,
        rear_first_change_s: rf,
        front_first: matches!((ff, rf), (Some(a), Some(b)) if a < b)
            || (ff.is_some() && rf.is_none()),
        peak_tyre_force_front: peak(out::FT1),
        peak_tyre_force_rear: peak(out::FT2),
        lift_off: lift,
        wheelbase: p.wheelbase,
        trace: tr,
        linear,
    })
}

/// Item 1f: the road spectrum.
#[derive(Clone, Debug, Serialize)]
pub struct RoadPsdStudy {
    /// The road file.
    pub file: String,
    /// Length of the profile [m].
    pub length_m: f64,
    /// Sample spacing [m].
    pub spacing_m: f64,
    /// Both tracks.
    pub tracks: Vec<TrackAnalysis>,
    /// Band of the slope fit [cycles/m].
    pub band_cycles_per_m: (f64, f64),
    /// Half-width around −2 within which a slope "shows" it when its own interval is
    /// narrower.
    pub slope_tolerance: f64,
    /// Per track: does the −2 slope hold within its interval (or the tolerance)?
    pub minus_two_slope: Vec<super::verdict::Waviness>,
    /// True when both tracks fall in the same ISO 8608 class.
    pub same_class: bool,
}

/// Item 1f.
pub fn road_psd(road: &Road, file: &str) -> Result<RoadPsdStudy> {
    let tracks = vec![
        sroad::analyse("left", &road.left, road.dx)?,
        sroad::analyse("right", &road.right, road.dx)?,
    ];
    Ok(RoadPsdStudy {
        file: file.into(),
        length_m: road.x[road.x.len() - 1] - road.x[0],
        spacing_m: road.dx,
        minus_two_slope: tracks
            .iter()
            .map(|t| super::verdict::Waviness::of(t.slope.slope, t.slope.slope_ci95))
            .collect(),
        same_class: tracks.windows(2).all(|w| w[0].class == w[1].class),
        tracks,
        band_cycles_per_m: sroad::BAND,
        slope_tolerance: super::verdict::WAVINESS_TOLERANCE,
    })
}

/// One row of the item 1g table.
#[derive(Clone, Debug, Serialize)]
pub struct StatRow {
    /// Signal.
    pub signal: String,
    /// Unit.
    pub unit: String,
    /// Peak |x| of the dynamic part (static value removed).
    pub peak: f64,
    /// RMS of the dynamic part.
    pub rms: f64,
    /// Peak / RMS.
    pub crest: f64,
}

/// Options of the ride over the measured road (items 1g-1h).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RideOptions {
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Length [m].
    pub length_m: f64,
}

impl Default for RideOptions {
    fn default() -> Self {
        RideOptions {
            speed_kmh: 80.0,
            length_m: 500.0,
        }
    }
}

/// The crest factor range of a Gaussian random response, for the verdict on item 1g.
pub const GAUSSIAN_CREST: (f64, f64) = (3.0, 4.5);

/// Items 1g-1h: the ride over the left track.
#[derive(Clone, Debug, Serialize)]
pub struct RideStudy {
    /// The road file.
    pub file: String,
    /// The options.
    pub options: RideOptions,
    /// Output step [s].
    pub output_step_s: f64,
    /// Samples.
    pub samples: usize,
    /// Peak/RMS table.
    pub table: Vec<StatRow>,
    /// Smallest and largest peak/RMS of the table.
    pub crest_range: [f64; 2],
    /// Crest-factor range of a Gaussian response used for the verdict.
    pub gaussian_crest: (f64, f64),
    /// The crest-factor verdict of 1g.
    pub crest: CrestFactor,
    /// ISO 2631-1 Wk-weighted RMS of the body CG acceleration [m/s²].
    pub wk_rms: f64,
    /// Modes of the half car.
    pub modes: Vec<HalfCarMode>,
    /// Time between front and rear wheel on the same road point, L/V [s].
    pub wheelbase_delay_s: f64,
    /// Heave-input cancellation frequencies (2k+1)·V/(2L) [Hz].
    pub heave_notches_hz: Vec<f64>,
    /// Pitch-input cancellation frequencies k·V/L [Hz].
    pub pitch_notches_hz: Vec<f64>,
    /// Frequency resolution of the spectra [Hz].
    pub psd_bin_hz: f64,
    /// Welch segment [samples].
    pub psd_segment: usize,
    /// Static tyre loads front / rear [N].
    pub static_tyre_load: [f64; 2],
    /// Measured features of the spectra (what 1h's sentences are chosen by).
    pub spectra: SpectraFeatures,
    /// The record.
    #[serde(skip)]
    pub trace: Trace,
    /// PSD frequencies [Hz].
    #[serde(skip)]
    pub psd_f: Vec<f64>,
    /// PSDs of CG, pitch, front and rear unsprung accelerations.
    #[serde(skip)]
    pub psd: Vec<Vec<f64>>,
}

/// What the acceleration spectra of 1h show, measured on them.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SpectraFeatures {
    /// Boundary between the body band and the wheel band [Hz]: the geometric mean of the
    /// highest body mode and the lowest wheel-hop mode.
    pub band_split_hz: f64,
    /// Frequency of the largest value of the CG and the pitch spectrum in the body band,
    /// and of the front and rear unsprung spectra in the wheel band [Hz].
    pub peak_hz: [f64; 4],
    /// Whether each peak lies within [`NEAR_MODE_SHARE`] (at least two bins) of a mode of
    /// its band.
    pub peak_near_mode: [bool; 4],
    /// The CG spectrum at the first heave-cancellation frequency, and the pitch spectrum at
    /// the first pitch-cancellation frequency, over the mean of each spectrum 15% below and
    /// above it (well below 1: a notch; NaN: the frequency lies beyond the spectra).
    pub notch_depth: [f64; 2],
    /// The verdicts on the two depths.
    pub notch: [Notch; 2],
}

/// A spectrum's peak counts as at a mode within this share of the mode's frequency.
pub const NEAR_MODE_SHARE: f64 = 0.15;
pub use super::verdict::NOTCH_DEPTH_MAX;

/// The spectra's peaks and notches against the modes and the wheelbase filter.
pub fn spectra_features(
    f: &[f64],
    psd: &[Vec<f64>],
    modes: &[HalfCarMode],
    heave: &[f64],
    pitch: &[f64],
) -> SpectraFeatures {
    let mut hz: Vec<f64> = modes.iter().map(|m| m.damped_hz).collect();
    hz.sort_by(f64::total_cmp);
    let (body, wheel) = hz.split_at(hz.len().min(2));
    let split = match (body.last(), wheel.first()) {
        (Some(b), Some(w)) => (b * w).sqrt(),
        _ => f64::NAN,
    };
    let bin = f.get(1).copied().unwrap_or(f64::NAN);
    let peak = |v: &[f64], lo: f64, hi: f64| {
        f.iter()
            .zip(v)
            .filter(|(x, _)| **x >= lo && **x <= hi)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(f64::NAN, |(x, _)| *x)
    };
    let f_max = f.last().copied().unwrap_or(0.0);
    let bands = [(0.3, split), (0.3, split), (split, f_max), (split, f_max)];
    let mut peak_hz = [f64::NAN; 4];
    let mut near = [false; 4];
    for i in 0..4 {
        peak_hz[i] = peak(&psd[i], bands[i].0, bands[i].1);
        let group = if i < 2 { body } else { wheel };
        near[i] = group
            .iter()
            .any(|m| (peak_hz[i] - m).abs() <= (NEAR_MODE_SHARE * m).max(2.0 * bin));
    }
    let at = |v: &[f64], x: f64| {
        let k = f.partition_point(|g| *g < x);
        if k == 0 || k >= f.len() {
            return f64::NAN;
        }
        let t = (x - f[k - 1]) / (f[k] - f[k - 1]);
        v[k - 1] + t * (v[k] - v[k - 1])
    };
    let depth = |v: &[f64], x: Option<&f64>| {
        x.map_or(f64::NAN, |&x| {
            at(v, x) / (0.5 * (at(v, 0.85 * x) + at(v, 1.15 * x)))
        })
    };
    SpectraFeatures {
        band_split_hz: split,
        peak_hz,
        peak_near_mode: near,
        notch_depth: [depth(&psd[0], heave.first()), depth(&psd[1], pitch.first())],
        notch: [
            Notch::of(depth(&psd[0], heave.first())),
            Notch::of(depth(&psd[1], pitch.first())),
        ],
    }
}

/// Items 1g-1h.
pub fn ride(p: &HalfCarParams, road: &Road, file: &str, o: RideOptions) -> Result<RideStudy> {
    plausible::SPEED_KMH.check_option("--speed", o.speed_kmh)?;
    plausible::ROAD_LENGTH.check_option("--length", o.length_m)?;
    let car = HalfCar::new(p.clone(), true);
    let speed = crate::units::kmh_to_ms(o.speed_kmh);
    plausible::work_size("--speed/--length", o.length_m / speed, OUTPUT_STEP)?;
    let tr = drive::road_ride(
        &car,
        &drive::Track {
            x: &road.x,
            z: &road.left,
            speed,
            length: o.length_m,
            dt: OUTPUT_STEP,
        },
        file,
    )?;
    let st = car.statics();
    let rows = [
        (out::ACC_CG, "body CG vertical acceleration", "m/s²", 0.0),
        (out::ACC_PITCH, "body pitch acceleration", "rad/s²", 0.0),
        (out::ACC_U1, "front unsprung acceleration", "m/s²", 0.0),
        (out::ACC_U2, "rear unsprung acceleration", "m/s²", 0.0),
        (out::DEF_S1, "front suspension deflection", "m", 0.0),
        (out::DEF_S2, "rear suspension deflection", "m", 0.0),
        (
            out::FT1,
            "front dynamic tyre force",
            "N",
            st.tyre_preload_front,
        ),
        (
            out::FT2,
            "rear dynamic tyre force",
            "N",
            st.tyre_preload_rear,
        ),
    ];
    let table: Vec<StatRow> = rows
        .iter()
        .map(|&(ch, name, unit, stat)| {
            let x: Vec<f64> = tr.ch(ch).iter().map(|v| v - stat).collect();
            let s = signal::stats(&x);
            StatRow {
                signal: name.into(),
                unit: unit.into(),
                peak: s.peak,
                rms: s.rms,
                crest: s.crest,
            }
        })
        .collect();
    let crest_range = [
        table.iter().map(|r| r.crest).fold(f64::INFINITY, f64::min),
        table.iter().map(|r| r.crest).fold(0.0, f64::max),
    ];
    let wk_rms = iso2631::weighted_rms(tr.ch(out::ACC_CG), OUTPUT_STEP);
    let (heave, pitch) = modes::wheelbase_filter(speed, p.wheelbase, SPECTRA_F_MAX);
    let w = Welch::new(1.0 / OUTPUT_STEP, SPECTRA_SEGMENT);
    let mut psd = Vec::new();
    let mut psd_f = Vec::new();
    for ch in [out::ACC_CG, out::ACC_PITCH, out::ACC_U1, out::ACC_U2] {
        let (f, v) = w.psd(tr.ch(ch), file)?;
        psd_f = f;
        psd.push(v);
    }
    let modes = half_car_modes(p)?;
    let spectra = spectra_features(&psd_f, &psd, &modes, &heave, &pitch);
    Ok(RideStudy {
        file: file.into(),
        options: o,
        output_step_s: OUTPUT_STEP,
        samples: tr.t.len(),
        table,
        crest_range,
        gaussian_crest: GAUSSIAN_CREST,
        crest: CrestFactor::of(crest_range, GAUSSIAN_CREST),
        wk_rms,
        modes,
        wheelbase_delay_s: p.wheelbase / speed,
        heave_notches_hz: heave,
        pitch_notches_hz: pitch,
        psd_bin_hz: psd_f.get(1).copied().unwrap_or(f64::NAN),
        psd_segment: SPECTRA_SEGMENT,
        static_tyre_load: [st.tyre_preload_front, st.tyre_preload_rear],
        spectra,
        trace: tr,
        psd_f,
        psd,
    })
}

/// The modes of the half car; an error when they cannot be computed (parameters that
/// passed their ranges yet give no finite modes).
pub fn half_car_modes(p: &HalfCarParams) -> Result<Vec<HalfCarMode>> {
    modes::modes(&HalfCar::new(p.clone(), true)).ok_or_else(|| {
        Error::input(
            "halfcar.toml",
            format!(
                "the half car's modes are not finite or did not converge in {} iterations",
                crate::lti::MAX_QR_ITERATIONS
            ),
            "check its masses, inertia and stiffnesses against their plausible ranges",
        )
    })
}

/// Options of the damper optimisation.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DamperOptions {
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Largest length of road used [m].
    pub length_m: f64,
    /// Tyre-load limit: dynamic RMS / static load.
    pub limit: f64,
    /// Simulation step [s] (coarser than the ride's 1 ms: the cost is evaluated often).
    pub step_s: f64,
}

impl Default for DamperOptions {
    fn default() -> Self {
        DamperOptions {
            speed_kmh: 80.0,
            length_m: 500.0,
            limit: 0.3,
            step_s: 2e-3,
        }
    }
}

/// The damper optimisation.
#[derive(Clone, Debug, Serialize)]
pub struct DamperStudy {
    /// The options.
    pub options: DamperOptions,
    /// Road length used [m].
    pub length_used_m: f64,
    /// The optimum, the baseline of halfcar.toml and the trade-off curve.
    pub optimum: DamperOptimum,
    /// a_w at the optimum relative to the baseline [%].
    pub comfort_change_percent: f64,
    /// a_w of the baseline dampers at the 1 ms step of [`ride`] [m/s²]: what `halfcar road`
    /// prints for them; the optimisation's coarser step moves a_w by its discretisation.
    pub baseline_aw_ride_step: f64,
    /// What stops the optimum: the tyre-load limit or comfort itself.
    pub verdict: DamperLimit,
    /// Warnings (a limit that the optimum violates).
    pub warnings: Vec<Warning>,
}

impl From<&damper::DamperPoint> for DamperSetting {
    fn from(p: &damper::DamperPoint) -> Self {
        DamperSetting {
            damper: [p.damper_front, p.damper_rear],
            tyre_load: [p.tyre_load_front, p.tyre_load_rear],
        }
    }
}

/// Front/rear damping minimising a_w with the dynamic tyre load limited.
pub fn dampers(p: &HalfCarParams, road: &Road, o: DamperOptions) -> Result<DamperStudy> {
    plausible::SPEED_KMH.check_option("--speed", o.speed_kmh)?;
    positive("--limit", o.limit)?;
    let car = HalfCar::new(p.clone(), true);
    let length = o
        .length_m
        .min(road.x[road.x.len() - 1] - road.x[0] - p.wheelbase);
    let speed = crate::units::kmh_to_ms(o.speed_kmh);
    plausible::work_size("--speed", length / speed, o.step_s)?;
    let track = |dt| drive::Track {
        x: &road.x,
        z: &road.left,
        speed: crate::units::kmh_to_ms(o.speed_kmh),
        length,
        dt,
    };
    let opt = damper::optimise_dampers(&car, &track(o.step_s), o.limit)?;
    let baseline_aw_ride_step = damper::DamperRide::new(&car, &track(OUTPUT_STEP))?
        .point(&car, (p.damper_front, p.damper_rear))
        .comfort_aw;
    let mut warnings = Vec::new();
    let worst = opt.best.tyre_load_front.max(opt.best.tyre_load_rear);
    if worst > o.limit * 1.01 {
        warnings.push(Warning::TyreLoadLimit {
            worst,
            limit: o.limit,
        });
    }
    Ok(DamperStudy {
        options: o,
        length_used_m: length,
        comfort_change_percent: super::percent_change(opt.baseline.comfort_aw, opt.best.comfort_aw),
        baseline_aw_ride_step,
        verdict: DamperLimit::of((&opt.best).into(), (&opt.baseline).into(), o.limit),
        optimum: opt,
        warnings,
    })
}

fn positive(opt: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            opt,
            format!("{v} must be a positive number"),
            "give a positive value",
        ))
    }
}
