//! Beyond the exercise: time-domain grey-box identification (the habit of MATLAB's
//! `greyest`/`compare`) and the cross-validation of the tests.
//!
//! Output error: the measured steering drives the linear single-track model with relaxation
//! (C1, C2 and the geometry from 2c); Izz and k (optionally C1, C2 too) are fitted by argmin
//! to the measured a_y and r time histories:
//!
//! ```text
//!   r = [(a_y,meas − a_y,model)/s_ay ; (r_meas − r_model)/s_r]   over the samples
//! ```
//!
//! with s_ay, s_r the standard deviations of the measured outputs, so that both outputs count
//! alike. The intervals are noise-only and too narrow: the residuals of a time history are
//! strongly correlated. The cross-validation table is what tells which test determines
//! which parameter: the parameters of each test (and of the FRF fit) predict every test, as
//! fit % per output.

use super::dynamics::CaseModels;
use super::manoeuvres::{Manoeuvre, ManoeuvreStudy};
use crate::error::{Error, Result};
use crate::ident::frf::{IZZ_BOUNDS, K_BOUNDS};
use crate::ident::lsq::{self, Problem};
use crate::io::handling::HandlingData;
use crate::lti::drive::Speed;
use crate::model::single_track::{simulate, Model, Params};
use crate::signal::{self, compare};
use serde::Serialize;

/// Largest number of samples an output-error fit uses (the pseudo-random record is cut).
pub const MAX_SAMPLES: usize = 1600;

/// A test record with the speed the models run at.
#[derive(Clone, Debug)]
pub struct Record {
    /// "J-turn", "lane change" or "pseudo-random".
    pub name: String,
    /// The measurement.
    pub data: HandlingData,
    /// Constant model speed [m/s].
    pub speed: f64,
}

impl Record {
    /// From a manoeuvre study (its data and speed).
    pub fn of(m: &ManoeuvreStudy) -> Self {
        let speed = match m.manoeuvre {
            Manoeuvre::Jturn => super::manoeuvres::JTURN_SPEED_KMH / 3.6,
            Manoeuvre::LaneChange => m.speed_mean,
        };
        Record {
            name: m.manoeuvre.title().into(),
            data: m.data.clone(),
            speed,
        }
    }
    /// The pseudo-random record, at its mean speed.
    pub fn pseudo_random(d: &HandlingData) -> Self {
        Record {
            name: "pseudo-random".into(),
            speed: signal::mean(&d.vx),
            data: d.clone(),
        }
    }
}

struct OutputError<'a> {
    rec: &'a Record,
    base: Params,
    stiffness: bool,
    n: usize,
    s: (f64, f64),
}

impl OutputError<'_> {
    fn model(&self, p: &[f64]) -> Model {
        let mut q = self.base;
        q.izz = p[0];
        if self.stiffness {
            q.c1 = p[2];
            q.c2 = p[3];
        }
        Model::Relaxed(q, p[1])
    }
}

impl Problem for OutputError<'_> {
    fn names(&self) -> Vec<String> {
        let mut v = vec!["Izz".to_string(), "k".to_string()];
        if self.stiffness {
            v.extend(["C1".to_string(), "C2".to_string()]);
        }
        v
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let d = &self.rec.data;
        let (ay, r) = simulate(
            &self.model(p),
            &d.delta_s[..self.n],
            d.dt(),
            &Speed::Constant(self.rec.speed),
        );
        let mut out = Vec::with_capacity(2 * self.n);
        for k in 0..self.n {
            out.push((d.ay[k] - ay[k]) / self.s.0);
            out.push((d.r[k] - r[k]) / self.s.1);
        }
        out
    }
}

/// One output-error fit.
#[derive(Clone, Debug, Serialize)]
pub struct TimeDomainFit {
    /// The test.
    pub test: String,
    /// Samples used.
    pub samples: usize,
    /// Izz [kg m²], k [N/m] (and C1, C2 [N/rad]) with noise-only intervals.
    pub estimates: Vec<crate::ident::lsq::Estimate>,
    /// Reduced χ² of the normalised residuals.
    pub reduced_chi2: f64,
    /// The fitted parameters as a case's models (2-state model with the same Izz).
    #[serde(skip)]
    pub models: CaseModels,
    /// Warnings.
    pub warnings: Vec<String>,
}

/// Fits Izz and k (and with `stiffness` C1, C2) to a record, from the FRF models' values.
pub fn fit(models: &CaseModels, rec: &Record, stiffness: bool) -> Result<TimeDomainFit> {
    let d = &rec.data;
    let n = d.len().min(MAX_SAMPLES);
    let s = (signal::std_dev(&d.ay[..n]), signal::std_dev(&d.r[..n]));
    if !(s.0 > 0.0 && s.1 > 0.0) {
        return Err(Error::file(
            &d.path,
            "a_y or r does not vary: nothing to fit",
            "use a test with steering input",
        ));
    }
    let prob = OutputError {
        rec,
        base: models.relaxed,
        stiffness,
        n,
        s,
    };
    let mut p0 = vec![models.relaxed.izz, models.k];
    let mut bounds = vec![IZZ_BOUNDS, K_BOUNDS];
    if stiffness {
        p0.extend([models.relaxed.c1, models.relaxed.c2]);
        bounds.extend([crate::ident::cornering::C_BOUNDS; 2]);
    }
    let what = d.path.display().to_string();
    let r = lsq::solve(&prob, &p0, &bounds, &what)?;
    let v = r.values();
    let mut m = models.clone();
    m.relaxed.izz = v[0];
    m.rigid.izz = v[0];
    m.k = v[1];
    if stiffness {
        for q in [&mut m.relaxed, &mut m.rigid] {
            q.c1 = v[2];
            q.c2 = v[3];
        }
    }
    let mut warnings = r.warnings.clone();
    warnings.push(format!(
        "time-domain residuals are correlated from sample to sample: these noise-only intervals of {} are too narrow",
        rec.name
    ));
    Ok(TimeDomainFit {
        test: rec.name.clone(),
        samples: n,
        estimates: r.estimates,
        reduced_chi2: r.s2,
        models: m,
        warnings,
    })
}

/// One cell of the cross-validation table.
#[derive(Clone, Debug, Serialize)]
pub struct Prediction {
    /// Where the parameters come from ("FRF" or a test).
    pub parameters_from: String,
    /// The test predicted.
    pub test: String,
    /// Fit % of a_y and r (relaxation model).
    pub fit_percent: [f64; 2],
}

/// The time-domain study of one case.
#[derive(Clone, Debug, Serialize)]
pub struct TimeDomainStudy {
    /// Case.
    pub case: String,
    /// One fit per test.
    pub fits: Vec<TimeDomainFit>,
    /// Every parameter set (the FRF fit's and each test's) on every test.
    pub cross_validation: Vec<Prediction>,
}

/// Fits Izz and k to every record and cross-validates.
pub fn study(case: &str, frf_models: &CaseModels, recs: &[Record]) -> Result<TimeDomainStudy> {
    let fits = recs
        .iter()
        .map(|r| fit(frf_models, r, false))
        .collect::<Result<Vec<_>>>()?;
    let mut sources: Vec<(String, &CaseModels)> = vec![("FRF (2h)".into(), frf_models)];
    sources.extend(fits.iter().map(|f| (f.test.clone(), &f.models)));
    let mut cross = Vec::new();
    for (name, m) in &sources {
        for rec in recs {
            let d = &rec.data;
            let (ay, r) = simulate(
                &m.relaxed_model(),
                &d.delta_s,
                d.dt(),
                &Speed::Constant(rec.speed),
            );
            cross.push(Prediction {
                parameters_from: name.clone(),
                test: rec.name.clone(),
                fit_percent: [
                    compare::metrics(&d.ay, &ay, d.dt()).fit_percent,
                    compare::metrics(&d.r, &r, d.dt()).fit_percent,
                ],
            });
        }
    }
    Ok(TimeDomainStudy {
        case: case.into(),
        fits,
        cross_validation: cross,
    })
}
