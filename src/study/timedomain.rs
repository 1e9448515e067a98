//! Beyond the exercise: time-domain grey-box identification (the habit of MATLAB's
//! `greyest`/`compare`) and the cross-validation of the tests.
//!
//! Output error: the measured steering drives the linear single-track model with relaxation
//! (the geometry from 2c, C1, C2 those the FRF models hold: the small-signal values,
//! [`super::frf`]); Izz and k (optionally C1, C2 too) are fitted by argmin
//! to the measured a_y and r time histories:
//!
//! ```text
//!   r = [(a_y,meas − a_y,model)/s_ay ; (r_meas − r_model)/s_r]   over the samples
//! ```
//!
//! with s_ay, s_r the standard deviations of the measured outputs, so that both outputs count
//! alike. The residuals of a time history are strongly correlated from sample to sample, so
//! the Jacobian's s²(JᵀJ)⁻¹ would be far too narrow; the intervals use the Newey–West
//! sandwich instead ([`lsq::sandwich`], bandwidth from the residuals' decorrelation) with
//! the t quantile of the number of independent blocks, plus what the uncertainty of the
//! fixed C1, C2 adds (refits at C ± h, by the delta method with their covariance). What
//! neither sees is a bias of the linear model itself (a lane change beyond the linear
//! range); against the truth of synthetic data the report names it. The cross-validation
//! table is what tells which test determines which parameter: the parameters of each test
//! (and of the FRF fit) predict every test, as fit % per output.

use super::dynamics::CaseModels;
use super::manoeuvres::{Manoeuvre, ManoeuvreStudy};
use super::verdict::{BestWorst, Better};
use super::Warning;
use crate::error::{Error, Result};
use crate::ident::frf::{IZZ_BOUNDS, K_BOUNDS};
use crate::ident::lsq::{self, Problem};
use crate::ident::Uncertain;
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
            Manoeuvre::Jturn => crate::units::kmh_to_ms(super::manoeuvres::JTURN_SPEED_KMH),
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
    /// Output offsets are parameters (no lead-in to zero them on).
    offsets: bool,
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
        if self.offsets {
            v.extend(["a_y offset".to_string(), "r offset".to_string()]);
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
        let (b_ay, b_r) = if self.offsets {
            (p[p.len() - 2], p[p.len() - 1])
        } else {
            (0.0, 0.0)
        };
        let mut out = Vec::with_capacity(2 * self.n);
        for k in 0..self.n {
            out.push((d.ay[k] - ay[k] - b_ay) / self.s.0);
            out.push((d.r[k] - r[k] - b_r) / self.s.1);
        }
        out
    }
}

/// Cut-off of the causal prefilter applied alike to δ_s, a_y and r [Hz].
///
/// Output error with a noisy measured input is biased: the fit also minimises the model's
/// response to the input noise, and so prefers parameters that filter it (a lower k). The
/// prefilter removes the white sensor noise above the handling band (the FRF fits end at
/// 3 Hz; the manoeuvres' inputs lie below this too) without changing the input-output
/// relation, since the same linear filter acts on both sides.
pub const PREFILTER_HZ: f64 = 5.0;

pub use super::zeroing::{lead_in, LEAD_IN_MIN};

/// A record with a_y, r and δ_s zeroed on their means over the first `m` samples (if any),
/// then prefiltered at [`PREFILTER_HZ`].
fn prepared(rec: &Record, m: Option<usize>) -> Record {
    let mut z = rec.clone();
    if let Some(m) = m {
        super::zeroing::subtract(&mut z.data, m);
    }
    let fs = z.data.fs;
    for x in [&mut z.data.ay, &mut z.data.r, &mut z.data.delta_s] {
        *x = signal::filter::lowpass(x, PREFILTER_HZ, fs);
    }
    z
}

/// One parameter of a time-domain fit with its default interval.
#[derive(Clone, Debug, Serialize)]
pub struct TdEstimate {
    /// Value and intervals: the sandwich for correlated residuals, plus what the fixed C1,
    /// C2 add (not when they are fitted).
    pub uncertain: Uncertain,
    /// Half-width of the default interval on the log scale, 100·ln(high/estimate) [%]: the
    /// symmetric interval's half-width relative to the estimate, which it came from.
    pub half_width_percent: f64,
    /// Whether this test determines the parameter (its log-scale interval spans less than
    /// a decade).
    pub determination: super::derived::Determination,
}

impl TdEstimate {
    /// Of a positive parameter: its intervals on the log scale.
    fn of(uncertain: Uncertain) -> Self {
        let uncertain = uncertain.positive();
        let d = &uncertain.default;
        TdEstimate {
            half_width_percent: 100.0 * (d.ci95[1] / d.value).ln(),
            determination: super::derived::Determination::of(d),
            uncertain,
        }
    }
}

/// Constant output offsets fitted where a record has no straight lead-in.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct OutputOffsets {
    /// a_y offset [m/s²].
    pub ay: f64,
    /// r offset [rad/s].
    pub r: f64,
}

/// One output-error fit.
#[derive(Clone, Debug, Serialize)]
pub struct TimeDomainFit {
    /// The test.
    pub test: String,
    /// Samples used.
    pub samples: usize,
    /// Izz [kg m²], k [N/m] (and C1, C2 [N/rad]), then the a_y [m/s²] and r [rad/s] offsets,
    /// with the solver's noise-only intervals.
    pub estimates: Vec<crate::ident::lsq::Estimate>,
    /// Yaw inertia Izz [kg m²] with its default interval.
    pub izz: TdEstimate,
    /// Tyre lateral stiffness k [N/m] with its default interval.
    pub k: TdEstimate,
    /// C1, C2 [N/rad] with their intervals, when they were fitted too.
    pub stiffness: Option<[TdEstimate; 2]>,
    /// The fitted output offsets; None: zeroed on the lead-in.
    pub offsets: Option<OutputOffsets>,
    /// Bandwidth of the sandwich [samples].
    pub sandwich_lag: usize,
    /// Duration of the straight lead-in the sensors were zeroed on [s]; None: the output
    /// offsets were fitted instead.
    pub zeroed_on_lead_in: Option<f64>,
    /// s² of the fit's residuals with each channel divided by its own standard deviation over
    /// the record: the residuals' variance as a fraction of the signals' (about
    /// (1 − fit %/100)², both channels pooled). Not a χ²: no noise level is assumed, and the
    /// intervals come from the sandwich on the residuals themselves.
    pub residual_variance_ratio: f64,
    /// Fit % of a_y and r at the estimate, 100·(1 − ‖y − ŷ‖/‖y − mean y‖), on the
    /// prefiltered (and zeroed) record the fit used.
    pub fit_percent: [f64; 2],
    /// The fitted parameters as a case's models (2-state model with the same Izz).
    #[serde(skip)]
    pub models: CaseModels,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

impl TimeDomainFit {
    /// Izz, k (and C1, C2 when fitted), in that order.
    pub fn parameters(&self) -> Vec<&TdEstimate> {
        let mut v = vec![&self.izz, &self.k];
        if let Some(c) = &self.stiffness {
            v.extend(c.iter());
        }
        v
    }
}

/// The standard errors that the fixed C1, C2 add to each estimate: the estimate moves with
/// them as dp/dC = −(JᵀJ)⁻¹ Jᵀ ∂r/∂C (the implicit-function theorem at the optimum,
/// Gauss-Newton form), and its variance follows by the delta method with the held covariance
/// `c_cov`. `j4` holds the C columns at 2 and 3; zeros where JᵀJ is singular.
fn propagated_c(
    j: &nalgebra::DMatrix<f64>,
    j4: &nalgebra::DMatrix<f64>,
    c_cov: &[[f64; 2]; 2],
    np: usize,
) -> Vec<f64> {
    let mut prop = vec![0.0; np];
    if let Some(inv) = (j.transpose() * j).try_inverse() {
        let dpdc = -(inv * j.transpose() * j4.columns(2, 2));
        for (q, pq) in prop.iter_mut().enumerate() {
            let mut var = 0.0;
            for a in 0..2 {
                for b in 0..2 {
                    var += dpdc[(q, a)] * c_cov[a][b] * dpdc[(q, b)];
                }
            }
            *pq = var.max(0.0).sqrt();
        }
    }
    prop
}

/// Fits Izz and k (and with `stiffness` C1, C2) to a record, from the FRF models' values.
pub fn fit(models: &CaseModels, rec: &Record, stiffness: bool) -> Result<TimeDomainFit> {
    // Sensor offsets: zeroed on the straight lead-in where the record has one (the test
    // engineer's habit), else fitted as constant output offsets (a steering offset acts on
    // the linear model as output offsets too). Fitting them where a lead-in exists would let
    // them absorb the linear model's steady-state error instead.
    let lead = lead_in(&rec.data);
    let prep = prepared(rec, lead);
    let rec = &prep;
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
        offsets: lead.is_none(),
        n,
        s,
    };
    let mut p0 = vec![models.relaxed.izz, models.k];
    let mut bounds = vec![IZZ_BOUNDS, K_BOUNDS];
    if stiffness {
        p0.extend([models.relaxed.c1, models.relaxed.c2]);
        bounds.extend([crate::ident::cornering::C_BOUNDS; 2]);
    }
    // Output offsets (sensor biases; a steering-angle offset acts on the linear model as
    // constant output offsets too), bounded by the outputs' own ranges.
    let range = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-9);
    if prob.offsets {
        p0.extend([0.0, 0.0]);
        bounds.extend([
            (-range(&d.ay[..n]), range(&d.ay[..n])),
            (-range(&d.r[..n]), range(&d.r[..n])),
        ]);
    }
    let what = d.path.display().to_string();
    let r = lsq::solve(&prob, &p0, &bounds, &what)?;
    let v = r.values();
    let m0 = models.relaxed;
    let mut warnings = super::fit_warnings(&r.warnings);
    // One Jacobian in Izz, k, C1, C2 and the offsets at the estimate: without the C columns
    // it gives the sandwich, the C columns what the fixed C1, C2 add.
    let full = OutputError {
        stiffness: true,
        ..prob
    };
    let p4 = if stiffness {
        v.clone()
    } else {
        let mut p = vec![v[0], v[1], m0.c1, m0.c2];
        p.extend(&v[2..]);
        p
    };
    let j4 = lsq::jacobian(&full, &p4);
    let res = prob.residuals(&v);
    // Residuals interleave a_y and r, each divided by its output's standard deviation.
    let fit_pct = |first: usize, y: &[f64], scale: f64| {
        let e = res
            .iter()
            .skip(first)
            .step_by(2)
            .map(|e| (e * scale).powi(2))
            .sum::<f64>();
        let m = signal::mean(y);
        let t = y.iter().map(|v| (v - m).powi(2)).sum::<f64>();
        100.0 * (1.0 - (e / t).sqrt())
    };
    let fit_percent = [fit_pct(0, &d.ay[..n], s.0), fit_pct(1, &d.r[..n], s.1)];
    let np = v.len();
    let j = if stiffness {
        j4.clone()
    } else {
        let cols: Vec<usize> = (0..p4.len()).filter(|&c| c != 2 && c != 3).collect();
        j4.select_columns(&cols)
    };
    let (sw_std, sw_dof, lag) = match lsq::sandwich(&j, &res, 2) {
        Some(sw) => (
            (0..np)
                .map(|k| sw.covariance[(k, k)].max(0.0).sqrt())
                .collect::<Vec<_>>(),
            sw.dof,
            sw.lag,
        ),
        None => {
            warnings.push(Warning::SandwichSingular {
                record: rec.name.clone(),
            });
            (r.estimates.iter().map(|e| e.std_err).collect(), r.dof, 0)
        }
    };
    // With C1, C2 fixed, the estimate moves with them as dp/dC = −(JᵀJ)⁻¹ Jᵀ ∂r/∂C (the
    // implicit-function theorem at the optimum, Gauss-Newton form); its variance follows by
    // the delta method with the held C1, C2 covariance.
    let prop = if stiffness {
        vec![0.0; np]
    } else {
        propagated_c(&j, &j4, &models.c_cov, np)
    };
    let estimate = |k: usize| {
        let e = &r.estimates[k];
        let mut u = Uncertain::new(&e.name, e.value, sw_std[k], sw_dof, &[], prop[k]);
        u.default_kind = u.default_kind.replace("noise", "sandwich");
        TdEstimate::of(u)
    };
    let physical = if stiffness { 4 } else { 2 };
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
    let (izz, k) = (estimate(0), estimate(1));
    m.spread = super::case_models::Spread::of(
        &izz.uncertain.default,
        &izz.uncertain.default,
        &k.uncertain.default,
    );
    Ok(TimeDomainFit {
        test: rec.name.clone(),
        samples: n,
        izz,
        k,
        stiffness: stiffness.then(|| [estimate(2), estimate(3)]),
        offsets: prob.offsets.then(|| OutputOffsets {
            ay: v[physical],
            r: v[physical + 1],
        }),
        estimates: r.estimates,
        sandwich_lag: lag,
        zeroed_on_lead_in: lead.map(|m| m as f64 / d.fs),
        residual_variance_ratio: r.s2,
        fit_percent,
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
    /// The C1, C2 the fits hold (and, with `stiffness`, start from).
    pub c_source: crate::ident::frf_uncertainty::CSource,
    /// One fit per test.
    pub fits: Vec<TimeDomainFit>,
    /// Every parameter set (the FRF fit's and each test's) on every test.
    pub cross_validation: Vec<Prediction>,
    /// The tests that determine Izz best and worst (narrowest and widest relative interval).
    pub izz_determined_by: Option<BestWorst>,
    /// The same for k.
    pub k_determined_by: Option<BestWorst>,
    /// The parameter sets that predict the tests they were not fitted to best and worst, by
    /// the mean of their a_y and r fit % on those tests.
    pub predicts: Option<BestWorst>,
}

/// Mean of ½(a_y fit % + r fit %) of a parameter set over the tests it was not fitted to
/// (0 when there is none).
pub fn prediction_score(cv: &[Prediction], source: &str) -> f64 {
    let others: Vec<f64> = cv
        .iter()
        .filter(|p| p.parameters_from == source && !source.starts_with(&p.test))
        .map(|p| 0.5 * (p.fit_percent[0] + p.fit_percent[1]))
        .collect();
    others.iter().sum::<f64>() / others.len().max(1) as f64
}

/// The best- and worst-predicting parameter sets of a cross-validation.
fn predicts(cv: &[Prediction]) -> Option<BestWorst> {
    let mut sources: Vec<&str> = cv.iter().map(|p| p.parameters_from.as_str()).collect();
    sources.dedup();
    BestWorst::of(
        sources.iter().map(|s| (*s, prediction_score(cv, s))),
        Better::Larger,
    )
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
    let determined = |pick: fn(&TimeDomainFit) -> f64| {
        BestWorst::of(
            fits.iter().map(|f| (f.test.as_str(), pick(f))),
            Better::Smaller,
        )
    };
    Ok(TimeDomainStudy {
        case: case.into(),
        c_source: frf_models.c_source,
        izz_determined_by: determined(|f| f.izz.half_width_percent),
        k_determined_by: determined(|f| f.k.half_width_percent),
        predicts: predicts(&cross),
        fits,
        cross_validation: cross,
    })
}
