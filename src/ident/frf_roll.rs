//! The single-track roll model fitted to random-steer FRFs, and the comparison of the four
//! FRF models (2-state, relaxation, roll, roll + relaxation).
//!
//! Residual generator: as [`super::frf`] (each FRF's error over its H1 random error σ_H,
//! real and imaginary parts), over δ_s → a_y and δ_s → r, and δ_s → φ when the record has a
//! `roll` channel, with the model of [`crate::model::single_track_roll`].
//! The solver's Jacobian is the closed-form one of
//! [`RollModel::frequency_response_jacobian`] (central differences cost two model
//! evaluations per free parameter); the covariance keeps the central differences.
//!
//! **Free**: Izz, (k with relaxation), K_φ, D_φ, e1. **Held**: C1, C2 at the values the
//! caller gives (the steady-state estimate; their covariance is propagated by the caller),
//! m_s, h and I_xx from the `[roll]` table of vehicle.toml or stated defaults
//! ([`RollGiven`]): from δ_s → a_y and δ_s → r the roll arm and the roll inertia are not
//! separately identifiable (only their combination with K_φ, D_φ is), and e2 trades with C2
//! and e1, so e2 is held at 0 and listed "fixed / not identifiable". e1 is fixed at 0 too
//! when its noise-only 95% half-width exceeds [`E1_IDENTIFIABLE`]·C1 (a roll steer of
//! 0.1 rad/rad): then it is listed as not identifiable rather than given a wide interval.
//!
//! **Comparison.** Per model: weighted residual S, reduced χ² = S/(n − n_p), AIC =
//! S/b + 2 n_p with b = [`crate::signal::HANN_ENBW_BINS`] (the residuals of neighbouring
//! bins are correlated over the window's bandwidth, so S/b is the χ² of the effectively
//! independent points; the noise level is known, so AIC is χ² + 2 n_p), F-tests of each
//! nested pair F = ((S_a − S_b)/(n_b − n_a))/(S_b/(n − n_b))/b with (n_b − n_a,
//! n/b − n_b) degrees of freedom, and the relative misfit of each FRF
//! ‖H_meas − H_model‖/‖H_meas‖ over the band.

use super::frf::{FrfData, FrfMetrics, IZZ_BOUNDS, K_BOUNDS};
use crate::error::Result;
use crate::ident::lsq::{self, FitResult, Problem};
use crate::model::single_track::Params;
use crate::model::single_track_roll::{RollGiven, RollModel, RollParam, RollParams};
use crate::stats::f_test_p;
use crate::units::G;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

/// Which FRF model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum FrfModel {
    /// No relaxation: the single-track model whose tyre forces follow the slip angles at once.
    Rigid,
    /// With tyre relaxation (k).
    Relaxation,
    /// With roll (K_φ, D_φ, e1).
    Roll,
    /// With roll and tyre relaxation.
    #[value(name = "roll+relaxation")]
    RollRelaxation,
}

impl FrfModel {
    /// Every model, nested order.
    pub const ALL: [FrfModel; 4] = [
        FrfModel::Rigid,
        FrfModel::Relaxation,
        FrfModel::Roll,
        FrfModel::RollRelaxation,
    ];
    /// Name as on the command line (`rigid` stays the value for scripts; users read
    /// [`Self::label`]).
    pub fn name(self) -> &'static str {
        match self {
            FrfModel::Rigid => "rigid",
            FrfModel::Relaxation => "relaxation",
            FrfModel::Roll => "roll",
            FrfModel::RollRelaxation => "roll+relaxation",
        }
    }
    /// Name in tables, figures and sentences ("no relaxation" for the 2-state model).
    pub fn label(self) -> &'static str {
        match self {
            FrfModel::Rigid => "no relaxation",
            FrfModel::Relaxation => "relaxation",
            FrfModel::Roll => "roll",
            FrfModel::RollRelaxation => "roll + relaxation",
        }
    }
    /// True for the models with tyre relaxation.
    pub fn relaxation(self) -> bool {
        matches!(self, FrfModel::Relaxation | FrfModel::RollRelaxation)
    }
    /// True for the models with roll.
    pub fn roll(self) -> bool {
        matches!(self, FrfModel::Roll | FrfModel::RollRelaxation)
    }
}

/// Largest noise-only 95% half-width of e1, as a share of C1, for e1 to count as
/// identifiable (0.1: a roll steer of 0.1 rad per rad of roll).
pub const E1_IDENTIFIABLE: f64 = 0.1;
/// Upper bound of K_φ [N m/rad]: a roll stiffness so high (a roll gradient of a few
/// 1e-6 rad per m/s², a roll mode some tens of Hz up) that the model is the one without roll
/// to far below the FRFs' noise; at this bound the data carry no measurable roll.
pub const K_PHI_MAX: f64 = 1e8;
/// The stiff start of K_φ [N m/rad]: 40% of [`K_PHI_MAX`], a roll mode far above the band.
pub const K_PHI_STIFF_START: f64 = 0.4 * K_PHI_MAX;
/// Bounds of D_φ [N m s/rad].
pub const D_PHI_BOUNDS: (f64, f64) = (1.0, 1e6);

/// The roll-model FRF residual generator.
pub struct RollProblem<'a> {
    /// Data.
    pub data: &'a FrfData,
    /// Indices used.
    pub idx: Vec<usize>,
    /// Planar parameters (Izz replaced by the estimate).
    pub base: Params,
    /// Held roll quantities.
    pub given: RollGiven,
    /// Speed [m/s].
    pub u: f64,
    /// With tyre relaxation.
    pub relaxation: bool,
    /// e1 free (else held at 0).
    pub e1_free: bool,
}

impl RollProblem<'_> {
    /// The model at parameter vector `p`: [Izz, (k), K_φ, D_φ, (e1)].
    pub fn model(&self, p: &[f64]) -> RollModel {
        let mut planar = self.base;
        planar.izz = p[0];
        let o = usize::from(self.relaxation);
        RollModel {
            p: planar,
            roll: RollParams {
                ms: self.given.ms,
                h: self.given.h,
                ixx: self.given.ixx,
                k_phi: p[1 + o],
                d_phi: p[2 + o],
                e1: if self.e1_free { p[3 + o] } else { 0.0 },
                e2: 0.0,
            },
            k: self.relaxation.then(|| p[1]),
        }
    }

    /// The parameters of the vector `p`, in order, for the analytic Jacobian.
    fn free(&self) -> Vec<RollParam> {
        let mut v = vec![RollParam::Izz];
        if self.relaxation {
            v.push(RollParam::K);
        }
        v.extend([RollParam::KPhi, RollParam::DPhi]);
        if self.e1_free {
            v.push(RollParam::E1);
        }
        v
    }

    /// Bounds of the parameter vector.
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        let mut b = vec![IZZ_BOUNDS];
        if self.relaxation {
            b.push(K_BOUNDS);
        }
        let kmin = 1.05 * self.given.ms * G * self.given.h;
        b.push((kmin.max(1.0), K_PHI_MAX));
        b.push(D_PHI_BOUNDS);
        if self.e1_free {
            b.push((-0.5 * self.base.c1, 0.5 * self.base.c1));
        }
        b
    }

    fn sigma(&self, h: Complex64, coh: f64) -> f64 {
        let g = coh.min(0.999);
        h.norm() * ((1.0 - g) / (2.0 * self.data.segments as f64 * g)).sqrt()
    }

    /// Model FRFs (a_y, r, φ) at every frequency of the data.
    pub fn curves(&self, p: &[f64]) -> Vec<[Complex64; 3]> {
        let m = self.model(p);
        self.data
            .f
            .iter()
            .map(|&f| m.frequency_response(self.u, f))
            .collect()
    }
}

impl Problem for RollProblem<'_> {
    fn names(&self) -> Vec<String> {
        let mut v = vec!["Izz".to_string()];
        if self.relaxation {
            v.push("k".into());
        }
        v.push("K_phi".into());
        v.push("D_phi".into());
        if self.e1_free {
            v.push("e1".into());
        }
        v
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let m = self.model(p);
        let roll = self.data.roll.as_ref();
        let mut r = Vec::with_capacity(6 * self.idx.len());
        for &i in &self.idx {
            let h = m.frequency_response(self.u, self.data.f[i]);
            let mut push = |meas: Complex64, model: Complex64, coh: f64| {
                let d = (meas - model) / self.sigma(meas, coh);
                r.push(d.re);
                r.push(d.im);
            };
            push(self.data.h_ay[i], h[0], self.data.coh_ay[i]);
            push(self.data.h_r[i], h[1], self.data.coh_r[i]);
            if let Some(rc) = roll {
                push(rc.h[i], h[2], rc.coherence[i]);
            }
        }
        r
    }
    fn analytic_jacobian(&self, p: &[f64]) -> Option<DMatrix<f64>> {
        // Residual (H_meas − H_model)/σ: its derivative is −dH_model/σ, real and imaginary
        // parts, in the rows of `residuals`.
        let m = self.model(p);
        let by = self.free();
        let roll = self.data.roll.as_ref();
        let per = if roll.is_some() { 6 } else { 4 };
        let mut j = DMatrix::zeros(per * self.idx.len(), by.len());
        for (n, &i) in self.idx.iter().enumerate() {
            let (_, d) = m.frequency_response_jacobian(self.u, self.data.f[i], &by);
            let mut w = vec![
                (0, self.sigma(self.data.h_ay[i], self.data.coh_ay[i])),
                (1, self.sigma(self.data.h_r[i], self.data.coh_r[i])),
            ];
            if let Some(rc) = roll {
                w.push((2, self.sigma(rc.h[i], rc.coherence[i])));
            }
            for (row, (o, sg)) in w.into_iter().enumerate() {
                for (k, col) in d.iter().enumerate() {
                    let v = -col[o] / sg;
                    j[(per * n + 2 * row, k)] = v.re;
                    j[(per * n + 2 * row + 1, k)] = v.im;
                }
            }
        }
        Some(j)
    }
}

/// A parameter of a fitted FRF model.
#[derive(Clone, Debug, Serialize)]
pub struct ParamRow {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Value.
    pub value: f64,
    /// Noise-only 95% interval (estimated parameters only).
    pub ci95: Option<[f64; 2]>,
    /// Estimated, at a bound, or held and why.
    pub status: ParamStatus,
}

/// How a parameter got its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamStatus {
    /// Estimated.
    Estimated,
    /// Estimated, but at a bound of its search range (no interval).
    AtBound,
    /// Held: given (m_s, h, I_xx from vehicle.toml or the defaults).
    Given,
    /// Held at the steady-state estimate (C1, C2).
    SteadyState,
    /// Held: not identifiable from these data.
    NotIdentifiable,
    /// Estimated, but its 95% interval is wider than the value: not measurable from these
    /// data (no interval given).
    NotMeasurable,
}

/// One fitted roll model.
#[derive(Clone, Debug, Serialize)]
pub struct RollFit {
    /// With relaxation.
    pub relaxation: bool,
    /// The least-squares result.
    pub fit: FitResult,
    /// The fitted model.
    pub model: RollModel,
    /// e1 was free.
    pub e1_free: bool,
    /// Metrics of a_y and r.
    pub metrics: FrfMetrics,
}

/// Roll frequencies of the starting grid [Hz]: K_φ = m_s g h + I_xx (2π f)², D_φ at ζ 0.3.
pub const ROLL_START_HZ: [f64; 6] = [0.7, 1.0, 1.4, 2.0, 2.8, 3.5];

/// Share of a parameter's (log-)range kept between a start and its bounds: the bounded
/// solver's sigmoid map is flat at the bounds, and a start there could not move.
const START_MARGIN: f64 = 0.02;

/// `p` moved inside `bounds` by [`START_MARGIN`] of each (log-)range.
fn inside(p: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    p.iter()
        .zip(bounds)
        .map(|(&v, &(lo, hi))| {
            if lo > 0.0 {
                let (l, h) = (lo.ln(), hi.ln());
                let m = START_MARGIN * (h - l);
                v.max(lo).ln().clamp(l + m, h - m).exp()
            } else {
                let m = START_MARGIN * (hi - lo);
                v.clamp(lo + m, hi - m)
            }
        })
        .collect()
}

/// Warm start of a roll fit: the nested model's estimate, (Izz) of the 2-state fit for the
/// roll model and (Izz, k) of the relaxation fit for roll + relaxation, and for roll +
/// relaxation also the roll fit's (K_φ, D_φ, e1).
#[derive(Clone, Copy, Debug)]
pub struct WarmStart<'a> {
    /// The nested model's parameters: [Izz] or [Izz, k].
    pub nested: &'a [f64],
    /// The roll fit whose roll parameters start roll + relaxation.
    pub roll: Option<&'a RollFit>,
}

/// Fits the roll model (with relaxation when `relaxation`) from a warm start (the nested
/// model's estimate, [`WarmStart`]). The roll parameters start at the best, by weighted
/// residual, of: the roll fit's (when given), the nested model's own limit
/// ([`K_PHI_STIFF_START`]: K_φ → ∞ is the model without roll) and the roll frequencies of
/// [`ROLL_START_HZ`]. Only residuals are evaluated to rank them, so one Gauss-Newton solve
/// runs. e1 starts free; when it is not identifiable ([`E1_IDENTIFIABLE`]) the fit is
/// repeated with e1 fixed at 0 from the first fit's estimate.
#[allow(clippy::too_many_arguments)]
pub fn fit_roll(
    d: &FrfData,
    idx: &[usize],
    base: Params,
    given: RollGiven,
    u: f64,
    relaxation: bool,
    warm: WarmStart,
    what: &str,
) -> Result<RollFit> {
    let prob = |e1_free: bool| RollProblem {
        data: d,
        idx: idx.to_vec(),
        base,
        given,
        u,
        relaxation,
        e1_free,
    };
    let free = prob(true);
    let bounds = free.bounds();
    let with = |kp: f64, dp: f64, e1: f64| {
        let mut p = warm.nested.to_vec();
        p.extend([kp, dp, e1]);
        inside(&p, &bounds)
    };
    let damping = |kp: f64| 2.0 * 0.3 * (given.ixx * (kp - given.ms * G * given.h)).abs().sqrt();
    let mut starts = Vec::new();
    if let Some(rf) = warm.roll {
        let q = rf.model.roll;
        starts.push(with(q.k_phi, q.d_phi, q.e1));
    }
    starts.push(with(K_PHI_STIFF_START, damping(K_PHI_STIFF_START), 0.0));
    for f0 in ROLL_START_HZ {
        let w = 2.0 * std::f64::consts::PI * f0;
        let kp = given.ms * G * given.h + given.ixx * w * w;
        starts.push(with(kp, damping(kp), 0.0));
    }
    let cost = |p: &Vec<f64>| free.residuals(p).iter().map(|v| v * v).sum::<f64>();
    let p0 = starts
        .into_iter()
        .map(|p| (cost(&p), p))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|x| x.1)
        .expect("at least the stiff start");
    let r = lsq::solve(&free, &p0, &bounds, what)?;
    let e = r.estimates.last().expect("e1");
    let half = 0.5 * (e.ci95[1] - e.ci95[0]);
    let (fit, e1_free) = if half.is_finite() && half <= E1_IDENTIFIABLE * base.c1 && !e.at_bound {
        (r, true)
    } else {
        let fixed = prob(false);
        let b = fixed.bounds();
        let mut p = r.values();
        p.pop();
        (lsq::solve(&fixed, &inside(&p, &b), &b, what)?, false)
    };
    let prob = prob(e1_free);
    let p = fit.values();
    let model = prob.model(&p);
    let metrics = roll_metrics(&prob, &p);
    Ok(RollFit {
        relaxation,
        fit,
        model,
        e1_free,
        metrics,
    })
}

fn roll_metrics(prob: &RollProblem, p: &[f64]) -> FrfMetrics {
    let ssr: f64 = prob.residuals(p).iter().map(|v| v * v).sum();
    let m = prob.model(p);
    let (mut ma, mut pa, mut mr, mut pr) = (0.0, 0.0, 0.0, 0.0);
    let db = |m: Complex64, h: Complex64| (20.0 * (m.norm() / h.norm()).log10()).abs();
    let ph = |m: Complex64, h: Complex64| (m / h).arg().to_degrees().abs();
    for &i in &prob.idx {
        let h = m.frequency_response(prob.u, prob.data.f[i]);
        ma += db(prob.data.h_ay[i], h[0]);
        pa += ph(prob.data.h_ay[i], h[0]);
        mr += db(prob.data.h_r[i], h[1]);
        pr += ph(prob.data.h_r[i], h[1]);
    }
    let n = prob.idx.len().max(1) as f64;
    FrfMetrics {
        weighted_ssr: ssr,
        mag_err_db_ay: ma / n,
        phase_err_deg_ay: pa / n,
        mag_err_db_r: mr / n,
        phase_err_deg_r: pr / n,
    }
}

/// Relative misfit ‖H_meas − H_model‖/‖H_meas‖ over the band indices `idx` [-].
pub fn misfit(meas: &[Complex64], model: &[Complex64], idx: &[usize]) -> f64 {
    let (mut e, mut n) = (0.0, 0.0);
    for &i in idx {
        e += (meas[i] - model[i]).norm_sqr();
        n += meas[i].norm_sqr();
    }
    (e / n).sqrt()
}

/// One row of the model comparison.
#[derive(Clone, Debug, Serialize)]
pub struct ModelRow {
    /// Model.
    pub model: FrfModel,
    /// Free parameters.
    pub n_params: usize,
    /// Weighted residual S.
    pub weighted_ssr: f64,
    /// Reduced χ² S/(n − n_p).
    pub reduced_chi2: f64,
    /// AIC = S/b + 2 n_p.
    pub aic: f64,
    /// Relative misfit of δ_s → a_y, δ_s → r (and δ_s → φ with a roll channel) [-].
    pub misfit: Vec<f64>,
    /// RMS of the per-output relative misfits [-].
    pub misfit_rms: f64,
    /// Converged.
    pub converged: bool,
    /// The parameters.
    pub params: Vec<ParamRow>,
}

/// An F-test of two nested models.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct NestedTest {
    /// The smaller model.
    pub from: FrfModel,
    /// The larger model.
    pub to: FrfModel,
    /// F statistic.
    pub f: f64,
    /// Degrees of freedom.
    pub dof: (usize, usize),
    /// p-value (small: the larger model is supported).
    pub p: f64,
}

/// The F-test of `a` nested in `b` (`n` residuals). A larger model whose weighted residual
/// lies above the nested one's has not reached its optimum (the nested model is one of its
/// points): it is credited with no improvement, F = 0 and p = 1, never a negative F.
pub fn nested(a: &ModelRow, b: &ModelRow, n: usize) -> NestedTest {
    let enbw = crate::signal::HANN_ENBW_BINS;
    let d1 = b.n_params.saturating_sub(a.n_params).max(1);
    let n_eff = n as f64 / enbw;
    let d2 = ((n_eff - b.n_params as f64).floor() as usize).max(1);
    let f = ((a.weighted_ssr - b.weighted_ssr) / d1 as f64)
        / (b.weighted_ssr / (n - b.n_params) as f64)
        / enbw;
    let f = f.max(0.0);
    NestedTest {
        from: a.model,
        to: b.model,
        f,
        dof: (d1, d2),
        p: f_test_p(f, d1, d2),
    }
}

/// The AIC of a fit with weighted residual `ssr` and `np` free parameters.
pub fn aic(ssr: f64, np: usize) -> f64 {
    ssr / crate::signal::HANN_ENBW_BINS + 2.0 * np as f64
}

/// True for a magnitude (every free parameter but e1) whose 95% half-width exceeds its
/// value, or whose interval is not finite.
pub fn unmeasurable(e: &crate::ident::lsq::Estimate) -> bool {
    let half = 0.5 * (e.ci95[1] - e.ci95[0]);
    e.name != "e1" && !(half.is_finite() && half <= e.value.abs())
}

/// Parameter rows of a least-squares fit with `units`, after the `held` rows.
pub fn param_rows(fit: &FitResult, units: &[&str], held: Vec<ParamRow>) -> Vec<ParamRow> {
    let mut v: Vec<ParamRow> = fit
        .estimates
        .iter()
        .zip(units)
        .map(|(e, u)| ParamRow {
            name: e.name.clone(),
            unit: (*u).to_string(),
            value: e.value,
            ci95: (!e.at_bound && e.std_err.is_finite() && !unmeasurable(e)).then_some(e.ci95),
            status: if e.at_bound {
                ParamStatus::AtBound
            } else if unmeasurable(e) {
                ParamStatus::NotMeasurable
            } else {
                ParamStatus::Estimated
            },
        })
        .collect();
    v.extend(held);
    v
}

impl RollFit {
    /// Units of the free parameters, in order.
    pub fn units(&self) -> Vec<&'static str> {
        let mut u = vec!["kg m²"];
        if self.relaxation {
            u.push("N/m");
        }
        u.extend(["N m/rad", "N m s/rad"]);
        if self.e1_free {
            u.push("N/rad");
        }
        u
    }

    /// The held parameters' rows.
    pub fn held(&self) -> Vec<ParamRow> {
        let q = &self.model.roll;
        let row = |name: &str, unit: &str, value: f64, status| ParamRow {
            name: name.into(),
            unit: unit.into(),
            value,
            ci95: None,
            status,
        };
        let mut v = Vec::new();
        if !self.e1_free {
            v.push(row("e1", "N/rad", 0.0, ParamStatus::NotIdentifiable));
        }
        v.push(row("e2", "N/rad", 0.0, ParamStatus::NotIdentifiable));
        v.push(row("m_s", "kg", q.ms, ParamStatus::Given));
        v.push(row("h", "m", q.h, ParamStatus::Given));
        v.push(row("I_xx", "kg m²", q.ixx, ParamStatus::Given));
        v
    }

    /// True when K_φ is estimated inside its range: the data carry a measurable roll.
    pub fn roll_measurable(&self) -> bool {
        let o = usize::from(self.relaxation);
        let e = &self.fit.estimates[1 + o];
        self.fit.converged && !e.at_bound && e.std_err.is_finite() && 1.96 * e.std_err < e.value
    }

    /// True when k is at its upper bound (no measurable tyre lag beside the roll).
    pub fn k_at_upper_bound(&self) -> bool {
        self.relaxation && {
            let e = &self.fit.estimates[1];
            e.at_bound && e.value > 0.5 * K_BOUNDS.1
        }
    }
}

/// The four FRF models fitted to the same data, compared.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The roll model's fit.
    pub roll: RollFit,
    /// The roll + relaxation model's fit.
    pub roll_relaxation: RollFit,
    /// One row per model, in [`FrfModel::ALL`] order.
    pub rows: Vec<ModelRow>,
    /// F-tests of the nested pairs: rigid → relaxation, rigid → roll, relaxation →
    /// roll + relaxation, roll → roll + relaxation.
    pub tests: Vec<NestedTest>,
    /// Residuals of a_y and r the comparison is made on (4 per frequency).
    pub n_residuals: usize,
    /// True when the roll fits also used a δ_s → φ FRF (its residuals are not in the
    /// comparison's S, which compares all four models on a_y and r).
    pub roll_channel: bool,
}

impl Comparison {
    /// The row of model `m`.
    pub fn row(&self, m: FrfModel) -> &ModelRow {
        &self.rows[FrfModel::ALL.iter().position(|x| *x == m).unwrap_or(0)]
    }
    /// The F-test from `a` to `b`, when made.
    pub fn test(&self, a: FrfModel, b: FrfModel) -> Option<&NestedTest> {
        self.tests.iter().find(|t| t.from == a && t.to == b)
    }
}

/// Fits the roll and roll + relaxation models on the band of `res` (the 2-state and
/// relaxation fits of [`super::frf::fit`]) and compares all four.
pub fn compare(
    d: &FrfData,
    res: &super::frf::FrfResult,
    base: Params,
    given: RollGiven,
    u: f64,
    what: &str,
) -> Result<Comparison> {
    let idx = &res.band_idx;
    let rigid = res.yaw.values();
    let relax = res.relax.values();
    let roll = fit_roll(
        d,
        idx,
        base,
        given,
        u,
        false,
        WarmStart {
            nested: &rigid,
            roll: None,
        },
        what,
    )?;
    let roll_relaxation = fit_roll(
        d,
        idx,
        base,
        given,
        u,
        true,
        WarmStart {
            nested: &relax,
            roll: Some(&roll),
        },
        what,
    )?;
    // a_y and r only, for all four models alike.
    let planar = FrfData {
        roll: None,
        ..d.clone()
    };
    let curves_of =
        |m: &dyn Fn(f64) -> (Complex64, Complex64)| -> (Vec<Complex64>, Vec<Complex64>) {
            d.f.iter().map(|&f| m(f)).unzip()
        };
    let misfits = |c: &(Vec<Complex64>, Vec<Complex64>)| {
        vec![misfit(&d.h_ay, &c.0, idx), misfit(&d.h_r, &c.1, idx)]
    };
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let n = 4 * idx.len();
    let mut rows = Vec::new();
    let c_rows = || {
        let held = |name: &str, value: f64| ParamRow {
            name: name.into(),
            unit: "N/rad".into(),
            value,
            ci95: None,
            status: ParamStatus::SteadyState,
        };
        vec![held("C1", base.c1), held("C2", base.c2)]
    };
    for (model, fit, relax) in [
        (FrfModel::Rigid, &res.yaw, false),
        (FrfModel::Relaxation, &res.relax, true),
    ] {
        let p = fit.values();
        let mut par = base;
        par.izz = p[0];
        let k = relax.then(|| p[1]);
        let c = curves_of(&|f| par.frequency_response(u, k, f));
        let ssr = fit.ssr;
        let mf = misfits(&c);
        let units: &[&str] = if relax {
            &["kg m²", "N/m"]
        } else {
            &["kg m²"]
        };
        rows.push(ModelRow {
            model,
            n_params: p.len(),
            weighted_ssr: ssr,
            reduced_chi2: ssr / (n - p.len()) as f64,
            aic: aic(ssr, p.len()),
            misfit_rms: rms(&mf),
            misfit: mf,
            converged: fit.converged,
            params: param_rows(fit, units, c_rows()),
        });
    }
    for (model, rf) in [
        (FrfModel::Roll, &roll),
        (FrfModel::RollRelaxation, &roll_relaxation),
    ] {
        let prob = RollProblem {
            data: &planar,
            idx: idx.clone(),
            base,
            given,
            u,
            relaxation: rf.relaxation,
            e1_free: rf.e1_free,
        };
        let p = rf.fit.values();
        let ssr: f64 = prob.residuals(&p).iter().map(|v| v * v).sum();
        let c = curves_of(&|f| {
            let h = rf.model.frequency_response(u, f);
            (h[0], h[1])
        });
        let mut mf = misfits(&c);
        if let Some(rc) = &d.roll {
            let phi: Vec<Complex64> =
                d.f.iter()
                    .map(|&f| rf.model.frequency_response(u, f)[2])
                    .collect();
            mf.push(misfit(&rc.h, &phi, idx));
        }
        let mut held = c_rows();
        held.extend(rf.held());
        rows.push(ModelRow {
            model,
            n_params: p.len(),
            weighted_ssr: ssr,
            reduced_chi2: ssr / (n - p.len()) as f64,
            aic: aic(ssr, p.len()),
            misfit_rms: rms(&mf[..2]),
            misfit: mf,
            converged: rf.fit.converged,
            params: param_rows(&rf.fit, &rf.units(), held),
        });
    }
    let tests = [(0, 1), (0, 2), (1, 3), (2, 3)]
        .iter()
        .map(|&(a, b)| nested(&rows[a], &rows[b], n))
        .collect();
    Ok(Comparison {
        roll,
        roll_relaxation,
        rows,
        tests,
        n_residuals: n,
        roll_channel: d.roll.is_some(),
    })
}

/// Izz of the roll fit `rf` refitted with h and I_xx each scaled by 0.75 and 1.25 (the
/// other held), from its estimate: how much the given roll quantities move Izz.
#[derive(Clone, Debug, Serialize)]
pub struct IzzSensitivity {
    /// Which fit (roll or roll + relaxation).
    pub model: FrfModel,
    /// Izz of the fit [kg m²].
    pub izz: f64,
    /// (h factor, I_xx factor, Izz) of each refit.
    pub refits: Vec<(f64, f64, f64)>,
    /// Largest |ΔIzz|/Izz over the refits [%].
    pub max_change_percent: f64,
}

/// Factors on h and I_xx of [`IzzSensitivity`].
pub const GIVEN_FACTORS: [f64; 2] = [0.75, 1.25];

/// [`IzzSensitivity`] of a roll fit on the data it was fitted to.
pub fn izz_sensitivity(
    d: &FrfData,
    idx: &[usize],
    base: Params,
    rf: &RollFit,
    u: f64,
    what: &str,
) -> Result<IzzSensitivity> {
    let g0 = RollGiven {
        ms: rf.model.roll.ms,
        h: rf.model.roll.h,
        ixx: rf.model.roll.ixx,
        source: crate::model::single_track_roll::GivenSource::Defaults,
    };
    let izz = rf.fit.values()[0];
    let mut refits = Vec::new();
    for (fh, fi) in GIVEN_FACTORS
        .iter()
        .map(|f| (*f, 1.0))
        .chain(GIVEN_FACTORS.iter().map(|f| (1.0, *f)))
    {
        let given = RollGiven {
            h: g0.h * fh,
            ixx: g0.ixx * fi,
            ..g0
        };
        let prob = RollProblem {
            data: d,
            idx: idx.to_vec(),
            base,
            given,
            u,
            relaxation: rf.relaxation,
            e1_free: rf.e1_free,
        };
        let mut p0 = rf.fit.values();
        let b = prob.bounds();
        let o = usize::from(rf.relaxation);
        p0[1 + o] = p0[1 + o].max(1.01 * b[1 + o].0);
        let r = lsq::solve(&prob, &p0, &b, what)?;
        refits.push((fh, fi, r.values()[0]));
    }
    let max_change_percent = refits
        .iter()
        .map(|x| 100.0 * (x.2 / izz - 1.0).abs())
        .fold(0.0, f64::max);
    Ok(IzzSensitivity {
        model: if rf.relaxation {
            FrfModel::RollRelaxation
        } else {
            FrfModel::Roll
        },
        izz,
        refits,
        max_change_percent,
    })
}
