//! The coverage study of the default intervals on the virtual proving ground (the
//! `coverage` example runs it over many seeds; a test over a few): the default pipeline's
//! C1, C2 (steady state), Izz, k (FRFs with relaxation) and the time-domain Izz, k of each
//! test (output error, 2m) of every case of a data folder, and the noise-free twin of a
//! reference vehicle whose fit gives the target the intervals should contain.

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
    /// "C1", "C2", "Izz" (relaxation model), "k", or "Izz"/"k" of a time-domain fit
    /// ("Izz, time domain, J-turn").
    pub parameter: String,
    /// Value and default 95% interval.
    pub interval: Interval,
}

impl Estimate {
    /// The key of truth.toml's `[cases.<case>]` that holds this parameter's truth.
    pub fn truth_key(&self) -> &'static str {
        match self.parameter.split(',').next().unwrap_or_default() {
            "C1" => "c1",
            "C2" => "c2",
            "Izz" => "izz",
            _ => "k",
        }
    }
    /// The truth of this estimate's parameter.
    pub fn truth(&self, t: &TruthCase) -> f64 {
        match self.truth_key() {
            "c1" => t.c1,
            "c2" => t.c2,
            "izz" => t.izz,
            _ => t.k,
        }
    }
    /// True when the default interval contains `x`.
    pub fn covers(&self, x: f64) -> bool {
        self.interval.ci95[0] <= x && x <= self.interval.ci95[1]
    }
}

/// The default pipeline's estimates of every case of `folder`.
pub fn estimates(folder: &Folder) -> Result<Vec<Estimate>> {
    let o = super::all::StudyOptions::default();
    let (vf, cases) = folder.cases(&[], true)?;
    let mut out = Vec::new();
    for c in &cases {
        let cs = cornering::run(folder, &vf, c, o.cornering)?;
        let f = dynamics::after_cornering(folder, &vf, &cs, o.frf)?;
        for (parameter, interval) in [
            ("C1", cs.chosen().c1),
            ("C2", cs.chosen().c2),
            ("Izz", f.izz_relaxed()),
            ("k", f.k()),
        ] {
            out.push(Estimate {
                case: c.case.clone(),
                parameter: parameter.into(),
                interval,
            });
        }
        let models = f.models(o.cornering.ay_max);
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
                });
            }
        }
    }
    Ok(out)
}

/// reference_vehicle.toml with perfect sensors: every `[sensors]` noise and offset zero.
pub fn noise_free(reference_toml: &str) -> Result<String> {
    let mut rf: toml::Table = toml::from_str(reference_toml)
        .map_err(|e| Error::input("reference_vehicle.toml", e.to_string(), "fix the file"))?;
    if let Some(toml::Value::Table(s)) = rf.get_mut("sensors") {
        for (_, v) in s.iter_mut() {
            *v = toml::Value::Float(0.0);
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
}

impl CoverageTable {
    /// Reads coverage.toml of a data folder (None: absent or not a coverage table).
    pub fn read(path: &Path) -> Option<Self> {
        crate::io::config::check_size(path).ok()?;
        toml::from_str(&std::fs::read_to_string(path).ok()?).ok()
    }
}

/// Runs the coverage study of the proving ground of `data` (vehicle.toml and
/// reference_vehicle.toml) over seeds 1..=`seeds`, working in `work`.
pub fn run(data: &Path, seeds: usize, work: &Path) -> Result<CoverageTable> {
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
    let target = estimates(&folder(&clean))?;
    let truth = Provenance::of(&clean).truth;
    let true_of = |e: &Estimate| {
        truth
            .get(&e.case)
            .map(|t| e.truth(t))
            .ok_or_else(|| Error::Internal(format!("no truth of case {}", e.case)))
    };
    let mut rows: Vec<CoverageRow> = target
        .iter()
        .map(|t| {
            Ok(CoverageRow {
                case: t.case.clone(),
                parameter: t.parameter.clone(),
                mean_half_width_percent: 0.0,
                covers_truth: 0,
                covers_target: 0,
                bias_percent: 100.0 * (t.interval.value / true_of(t)? - 1.0),
            })
        })
        .collect::<Result<_>>()?;
    for seed in 1..=seeds as u64 {
        crate::synth::generate(&noisy, &noisy, seed)?;
        for (i, e) in estimates(&folder(&noisy))?.iter().enumerate() {
            let r = &mut rows[i];
            r.covers_truth += usize::from(e.covers(true_of(e)?));
            r.covers_target += usize::from(e.covers(target[i].interval.value));
            r.mean_half_width_percent +=
                50.0 * (e.interval.ci95[1] - e.interval.ci95[0]) / e.interval.value / seeds as f64;
        }
    }
    Ok(CoverageTable { seeds, rows })
}
