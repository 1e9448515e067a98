//! The coverage study of the default intervals on the virtual proving ground (the
//! `coverage` example runs it over many seeds; a test over a few): the default pipeline's
//! C1, C2 (steady state: the secant of 2c and the small-signal estimate of
//! [`crate::ident::small_signal`]), Izz, k (FRFs with relaxation, holding the small-signal
//! C1, C2 as the chain does), Izz and K_φ of the roll + relaxation model, and the
//! time-domain Izz, k of each test (output error, 2m) of every case of a data folder, and
//! the noise-free twin of a reference vehicle whose fit gives the target the intervals should
//! contain. [`run_small_signal`] measures the small-signal C1, C2 and the chain's Izz, k on
//! further proving-ground cars. Rows are matched by case and parameter: an estimate a seed
//! cannot make (K_φ not measurable) counts as not covering.
//!
//! Verdict per row ([`CoverageVerdict::of`]): a count k of n seeds is too narrow when
//! P(X ≤ k) < [`NARROW_TAIL`] for X ~ Binomial(n, 0.95), i.e. when it lies in the lower 2.5%
//! tail of what 95% intervals give. Why the truth is missed ([`TruthShortfall::of`]): too
//! narrow intervals, or a bias the noise-free fit shows too. The targets ([`Targets`]): at
//! least [`TRUTH_COVER_TARGET`] of the seeds contain the truth and the bias stays within
//! ±[`BIAS_TARGET_PERCENT`]%.

use super::manoeuvres::{self, Manoeuvre, SpeedChoice};
use super::{cornering, dynamics, timedomain, Folder, Provenance, Test, TruthCase};
use crate::error::{Error, Result};
use crate::ident::Interval;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One estimate of the coverage study.
#[derive(Clone, Debug)]
pub struct Estimate {
    /// Case.
    pub case: String,
    /// "C1", "C2", "Izz" (relaxation model), "k", "Izz"/"K_phi" of the roll model
    /// ("K_phi, roll + relaxation model"), or "Izz"/"k" of a time-domain fit
    /// ("Izz, time domain, J-turn").
    pub parameter: String,
    /// Value and default 95% interval.
    pub interval: Interval,
    /// For a derived number (the yaw mode of 2i): what its truth is computed from.
    pub mode: Option<ModeOf>,
}

/// A yaw-mode number of the relaxation model ("f_n, yaw mode, 100 km/h"): its truth is the
/// same mode of the proving ground's linearised model, the geometry of the fit with C1, C2,
/// Izz and k of truth.toml.
#[derive(Clone, Copy, Debug)]
pub struct ModeOf {
    /// The fitted model's geometry (m, a, b, steering ratio).
    pub params: crate::model::single_track::Params,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// true: the damping ratio; false: the natural frequency [Hz].
    pub damping: bool,
}

/// The speeds of the yaw-mode rows of the coverage table [km/h].
pub const MODE_SPEEDS_KMH: [f64; 2] = [60.0, 100.0];

impl ModeOf {
    /// The slowest mode's natural frequency or damping ratio of the relaxation model with
    /// C1, C2, Izz of `p` (the geometry of `self`) and `k`.
    fn of(&self, c1: f64, c2: f64, izz: f64, k: f64) -> Option<(usize, f64)> {
        let p = crate::model::single_track::Params {
            c1,
            c2,
            izz,
            ..self.params
        };
        let modes = p
            .state_space_relaxed(crate::units::kmh_to_ms(self.speed_kmh), k)
            .modes();
        let j = (0..modes.len()).min_by(|a, b| {
            modes[*a]
                .natural_frequency_hz
                .total_cmp(&modes[*b].natural_frequency_hz)
        })?;
        let m = &modes[j];
        Some((
            j,
            if self.damping {
                m.damping_ratio
            } else {
                m.natural_frequency_hz
            },
        ))
    }
}

/// The yaw-mode rows of the relaxation model of `m` (at [`MODE_SPEEDS_KMH`], with the
/// sampled intervals of [`super::eigen::mode_intervals`]).
fn mode_estimates(m: &dynamics::CaseModels) -> Vec<Estimate> {
    let mut out = Vec::new();
    for v in MODE_SPEEDS_KMH {
        let bands = super::eigen::mode_intervals(m, true, v);
        for damping in [false, true] {
            let of = ModeOf {
                params: m.relaxed,
                speed_kmh: v,
                damping,
            };
            let p = &m.relaxed;
            let Some((j, value)) = of.of(p.c1, p.c2, p.izz, m.k) else {
                continue;
            };
            let Some(b) = bands.get(j) else { continue };
            out.push(Estimate {
                case: m.case.clone(),
                parameter: format!(
                    "{}, yaw mode, {v:.0} km/h",
                    if damping { "ζ" } else { "f_n" }
                ),
                interval: Interval {
                    value,
                    ci95: if damping {
                        b.damping_ratio
                    } else {
                        b.natural_frequency_hz
                    },
                },
                mode: Some(of),
            });
        }
    }
    out
}

impl Estimate {
    /// The key of truth.toml's `[cases.<case>]` that holds this parameter's truth.
    pub fn truth_key(&self) -> &'static str {
        match self.parameter.split(',').next().unwrap_or_default() {
            "C1" => "c1",
            "C2" => "c2",
            "Izz" => "izz",
            "K_phi" => "k_phi",
            _ => "k",
        }
    }
    /// The truth of this estimate's parameter (None: truth.toml does not record it).
    pub fn truth(&self, t: &TruthCase) -> Option<f64> {
        if let Some(m) = &self.mode {
            return m.of(t.c1, t.c2, t.izz, t.k).map(|x| x.1);
        }
        match self.truth_key() {
            "c1" => Some(t.c1),
            "c2" => Some(t.c2),
            "izz" => Some(t.izz),
            "k_phi" => t.roll.map(|r| r.k_phi),
            _ => Some(t.k),
        }
    }
    /// True when the default interval contains `x`.
    pub fn covers(&self, x: f64) -> bool {
        self.interval.ci95[0] <= x && x <= self.interval.ci95[1]
    }
}

/// Lower binomial tail below which a coverage count says the intervals are too narrow.
pub const NARROW_TAIL: f64 = 0.025;
/// Nominal coverage of the default intervals.
pub const NOMINAL: f64 = 0.95;

/// What a coverage count says of the intervals.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CoverageVerdict {
    /// The count is one that 95% intervals give (not in the lower [`NARROW_TAIL`] tail).
    Consistent,
    /// The count lies in the lower tail: the intervals are too narrow (or biased).
    TooNarrow,
}

impl CoverageVerdict {
    /// The verdict of `covers` of `seeds` intervals containing their target.
    pub fn of(covers: usize, seeds: usize) -> Self {
        if crate::stats::binomial_cdf(covers, seeds, NOMINAL) < NARROW_TAIL {
            CoverageVerdict::TooNarrow
        } else {
            CoverageVerdict::Consistent
        }
    }
}

/// The small-signal C1, C2 and the chain's Izz, k (FRFs with relaxation, holding the
/// small-signal C1, C2) of every case of `folder`.
pub fn small_signal_estimates(folder: &Folder) -> Result<Vec<Estimate>> {
    let o = super::all::StudyOptions::default();
    let (vf, cases) = folder.cases(&[], true)?;
    let mut out = Vec::new();
    for c in &cases {
        let cs = cornering::run(folder, &vf, c, o.cornering)?;
        let s = super::axle::small_signal(&cs)?;
        let f = dynamics::after_cornering(folder, &vf, &cs, o.frf)?;
        for (parameter, interval) in [
            ("C1, small-signal", s.c1),
            ("C2, small-signal", s.c2),
            ("Izz", f.izz_relaxed()),
            ("k", f.k()),
        ] {
            out.push(Estimate {
                case: c.case.clone(),
                parameter: parameter.into(),
                interval,
                mode: None,
            });
        }
    }
    Ok(out)
}

/// Izz (default interval, with the propagated C1, C2) and K_φ (the fit's noise-only
/// interval, only where measurable) of the roll model that goes with the data's choice,
/// named after it ("Izz, roll+relaxation model").
fn roll_estimates(case: &str, f: &dynamics::FrfStudy) -> Vec<Estimate> {
    let model = f.roll_model_for(f.chosen);
    let Some(rf) = f.roll_fit(model) else {
        return Vec::new();
    };
    let name = |p: &str| format!("{p}, {} model", model.name());
    let mut out = vec![Estimate {
        case: case.into(),
        parameter: name("Izz"),
        interval: f.roll_izz_u.default,
        mode: None,
    }];
    out.extend(
        rf.fit
            .estimates
            .iter()
            .filter(|e| e.name == "K_phi" && !crate::ident::frf_roll::unmeasurable(e))
            .map(|e| Estimate {
                case: case.into(),
                parameter: name("K_phi"),
                interval: Interval {
                    value: e.value,
                    ci95: e.ci95,
                },
                mode: None,
            }),
    );
    out
}

/// The default pipeline's estimates of every case of `folder`.
pub fn estimates(folder: &Folder) -> Result<Vec<Estimate>> {
    let o = super::all::StudyOptions::default();
    let (vf, cases) = folder.cases(&[], true)?;
    let mut out = Vec::new();
    for c in &cases {
        let cs = cornering::run(folder, &vf, c, o.cornering)?;
        let f = dynamics::after_cornering(folder, &vf, &cs, o.frf)?;
        let small = super::axle::small_signal(&cs)?;
        for (parameter, interval) in [
            ("C1", cs.chosen().c1),
            ("C2", cs.chosen().c2),
            ("C1, small-signal", small.c1),
            ("C2, small-signal", small.c2),
            ("Izz", f.izz_relaxed()),
            ("k", f.k()),
        ] {
            out.push(Estimate {
                case: c.case.clone(),
                parameter: parameter.into(),
                interval,
                mode: None,
            });
        }
        out.extend(roll_estimates(&c.case, &f));
        let models = f.models(o.cornering.ay_max);
        out.extend(mode_estimates(&models));
        let mut recs = Vec::new();
        for m in [Manoeuvre::Jturn, Manoeuvre::LaneChange] {
            let ms = manoeuvres::run(folder, &vf, &models, m, SpeedChoice::Default)?;
            recs.push(timedomain::Record::of(&ms));
        }
        let d = folder.load(&vf, Test::PseudoRandom, &c.case)?;
        recs.push(timedomain::Record::pseudo_random(&d));
        for rec in &recs {
            let fit = timedomain::fit(&models, rec, false)?;
            for p in fit.parameters() {
                out.push(Estimate {
                    case: c.case.clone(),
                    parameter: format!("{}, time domain, {}", p.uncertain.name, rec.name),
                    interval: p.uncertain.default,
                    mode: None,
                });
            }
        }
    }
    Ok(out)
}

/// reference_vehicle.toml with noise-free sensors: every `[sensors]` noise and offset zero.
/// The mounting (positions, filters, delays, quantisation) stays: it is deterministic, part
/// of what the same pipeline meets on noise-free data.
pub fn noise_free(reference_toml: &str) -> Result<String> {
    let mut rf: toml::Table = toml::from_str(reference_toml)
        .map_err(|e| Error::input("reference_vehicle.toml", e.to_string(), "fix the file"))?;
    if let Some(toml::Value::Table(s)) = rf.get_mut("sensors") {
        for (k, v) in s.iter_mut() {
            if k.starts_with("noise_") || k.starts_with("offset_") {
                *v = toml::Value::Float(0.0);
            }
        }
    }
    toml::to_string(&rf).map_err(|e| Error::Internal(e.to_string()))
}

/// Writes the noise-free twin of the data folder `data` into `out`: its vehicle.toml and
/// its reference_vehicle.toml with perfect sensors, then the synthetic records.
pub fn noise_free_twin(data: &Path, out: &Path) -> Result<()> {
    let io =
        |e: std::io::Error| Error::file(out, format!("cannot write ({e})"), "check the folder");
    std::fs::create_dir_all(out).map_err(io)?;
    std::fs::copy(data.join("vehicle.toml"), out.join("vehicle.toml")).map_err(io)?;
    let text = std::fs::read_to_string(data.join("reference_vehicle.toml")).map_err(io)?;
    crate::io::atomic::write_str(&out.join("reference_vehicle.toml"), &noise_free(&text)?)?;
    crate::synth::generate(out, out, 1)?;
    Ok(())
}

/// One row of the coverage table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoverageRow {
    /// Case.
    pub case: String,
    /// "C1", "C2", "Izz", "k" or a time-domain estimate ("k, time domain, J-turn").
    pub parameter: String,
    /// Mean half-width of the default 95% interval [% of the estimate].
    pub mean_half_width_percent: f64,
    /// Seeds whose interval contains the truth.
    pub covers_truth: usize,
    /// Seeds whose interval contains the noise-free target.
    pub covers_target: usize,
    /// Noise-free target against the truth [%].
    pub bias_percent: f64,
}

/// The coverage study: what `cargo run --example coverage` writes to coverage.toml of the
/// data folder, and what the report shows for it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoverageTable {
    /// Seeds 1..=seeds.
    pub seeds: usize,
    /// One row per case and parameter.
    pub rows: Vec<CoverageRow>,
    /// The small-signal C1, C2 on further proving-ground cars ([`run_small_signal`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_cars: Vec<CarCoverage>,
}

/// The coverage of one further proving-ground car.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarCoverage {
    /// The car (its fixture's name).
    pub car: String,
    /// What sets its characteristic apart, in words.
    pub about: String,
    /// Its table.
    pub table: CoverageTable,
}

/// Least share of the seeds whose default intervals should contain the truth (the targets of
/// the small-signal C1, C2 and the chain's Izz, k).
pub const TRUTH_COVER_TARGET: f64 = 0.9;
/// Largest |bias| of the noise-free target against the truth the targets allow [%].
pub const BIAS_TARGET_PERCENT: f64 = 0.5;

/// Why a row's intervals contain the truth less often than 95% intervals may.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TruthShortfall {
    /// They contain the truth as often as 95% intervals may.
    None,
    /// They contain the noise-free target as often as they should: the estimator itself
    /// lies off the truth on this proving ground by the target's bias, which the intervals
    /// do not include.
    Bias {
        /// Noise-free target against the truth [%].
        percent: f64,
    },
    /// They contain the noise-free target too rarely as well: too narrow.
    TooNarrow,
}

impl TruthShortfall {
    /// The shortfall of `r` over `seeds` seeds.
    pub fn of(r: &CoverageRow, seeds: usize) -> Self {
        match (r.truth_verdict(seeds), r.target_verdict(seeds)) {
            (CoverageVerdict::Consistent, _) => TruthShortfall::None,
            (CoverageVerdict::TooNarrow, CoverageVerdict::TooNarrow) => TruthShortfall::TooNarrow,
            (CoverageVerdict::TooNarrow, CoverageVerdict::Consistent) => TruthShortfall::Bias {
                percent: r.bias_percent,
            },
        }
    }
}

/// A row against the targets: at least [`TRUTH_COVER_TARGET`] of the seeds contain the
/// truth, and |bias| ≤ [`BIAS_TARGET_PERCENT`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Targets {
    /// The truth-coverage target is met.
    pub coverage_met: bool,
    /// The bias target is met.
    pub bias_met: bool,
}

impl Targets {
    /// The targets of `r` over `seeds` seeds.
    pub fn of(r: &CoverageRow, seeds: usize) -> Self {
        Targets {
            coverage_met: r.covers_truth as f64 >= TRUTH_COVER_TARGET * seeds as f64,
            bias_met: r.bias_percent.abs() <= BIAS_TARGET_PERCENT,
        }
    }
    /// Both are met.
    pub fn met(self) -> bool {
        self.coverage_met && self.bias_met
    }
}

/// The parameters the targets are set for: the small-signal C1, C2 and the chain's Izz, k.
pub const TARGET_PARAMETERS: [&str; 4] = ["C1, small-signal", "C2, small-signal", "Izz", "k"];

impl CoverageRow {
    /// Whether the targets are set for this row's parameter ([`TARGET_PARAMETERS`]).
    pub fn has_targets(&self) -> bool {
        TARGET_PARAMETERS.contains(&self.parameter.as_str())
    }
    /// The verdict of the count against the noise-free target.
    pub fn target_verdict(&self, seeds: usize) -> CoverageVerdict {
        CoverageVerdict::of(self.covers_target, seeds)
    }
    /// The verdict of the count against the truth.
    pub fn truth_verdict(&self, seeds: usize) -> CoverageVerdict {
        CoverageVerdict::of(self.covers_truth, seeds)
    }
}

impl CoverageTable {
    /// The rows whose intervals contain the noise-free target too rarely.
    pub fn too_narrow(&self) -> Vec<&CoverageRow> {
        self.rows
            .iter()
            .filter(|r| r.target_verdict(self.seeds) == CoverageVerdict::TooNarrow)
            .collect()
    }

    /// Reads coverage.toml of a data folder (None: absent or not a coverage table).
    pub fn read(path: &Path) -> Option<Self> {
        crate::io::config::check_size(path).ok()?;
        toml::from_str(&std::fs::read_to_string(path).ok()?).ok()
    }
}

/// Runs the coverage study of the proving ground of `data` (vehicle.toml and
/// reference_vehicle.toml) over seeds 1..=`seeds`, working in `work`.
pub fn run(data: &Path, seeds: usize, work: &Path) -> Result<CoverageTable> {
    run_with(data, seeds, work, estimates)
}

/// The coverage of the small-signal C1, C2 alone ([`small_signal_estimates`]) on the proving
/// ground of `data`, over seeds 1..=`seeds`, working in `work`.
pub fn run_small_signal(data: &Path, seeds: usize, work: &Path) -> Result<CoverageTable> {
    run_with(data, seeds, work, small_signal_estimates)
}

fn run_with(
    data: &Path,
    seeds: usize,
    work: &Path,
    estimates: fn(&Folder) -> Result<Vec<Estimate>>,
) -> Result<CoverageTable> {
    let noisy = work.join("data");
    let clean = work.join("clean");
    let io =
        |e: std::io::Error| Error::file(work, format!("cannot write ({e})"), "check the folder");
    std::fs::create_dir_all(&noisy).map_err(io)?;
    for f in ["vehicle.toml", "reference_vehicle.toml"] {
        std::fs::copy(data.join(f), noisy.join(f)).map_err(io)?;
    }
    noise_free_twin(&noisy, &clean)?;
    let folder = |d: &Path| Folder {
        data_dir: d.to_path_buf(),
        fits_dir: d.join("fits"),
    };
    let truth = Provenance::of(&clean).truth;
    let true_of = |e: &Estimate| truth.get(&e.case).and_then(|t| e.truth(t));
    // The rows: every estimate of the noise-free target whose truth truth.toml records.
    let target: Vec<Estimate> = estimates(&folder(&clean))?
        .into_iter()
        .filter(|e| true_of(e).is_some())
        .collect();
    let mut rows: Vec<CoverageRow> = target
        .iter()
        .map(|t| CoverageRow {
            case: t.case.clone(),
            parameter: t.parameter.clone(),
            mean_half_width_percent: 0.0,
            covers_truth: 0,
            covers_target: 0,
            bias_percent: 100.0 * (t.interval.value / true_of(t).unwrap_or(f64::NAN) - 1.0),
        })
        .collect();
    for seed in 1..=seeds as u64 {
        crate::synth::generate(&noisy, &noisy, seed)?;
        let got = estimates(&folder(&noisy))?;
        for (r, t) in rows.iter_mut().zip(&target) {
            // A seed without this estimate (not measurable) counts as not covering, with
            // the noise-free target's width.
            let e = got
                .iter()
                .find(|e| e.case == t.case && e.parameter == t.parameter)
                .unwrap_or(t);
            let found = !std::ptr::eq(e, t);
            let truth_value = true_of(t).unwrap_or(f64::NAN);
            r.covers_truth += usize::from(found && e.covers(truth_value));
            r.covers_target += usize::from(found && e.covers(t.interval.value));
            r.mean_half_width_percent +=
                50.0 * (e.interval.ci95[1] - e.interval.ci95[0]) / e.interval.value / seeds as f64;
        }
    }
    Ok(CoverageTable {
        seeds,
        rows,
        other_cars: Vec::new(),
    })
}
