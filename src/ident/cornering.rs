//! Cornering stiffness from the steady-state circular test (exercise 2b-2e, ISO 4138).
//!
//! Residual generator: the linear single-track steady state on signed curvature κ = ±1/R
//! (a right turn has κ < 0 and negative a_y, r, δ_s, so both directions lie on one line):
//!
//! ```text
//!   δ_s/i_s = l κ + c_δ + (m/l)(b/C1 − a/C2) a_y
//!   β       = b κ + c_β − (m a/(l C2)) a_y
//! ```
//!
//! over the runs (their means, by default, or all samples) with a_y in the linear range
//! `ay_min ≤ |a_y| ≤ ay_max`, each residual divided by its channel's noise level, estimated
//! from the data: first the pooled within-run standard deviation (divided by √n for a run
//! mean), then scaled up by the channel's own residual RMS about a first fit where the
//! scatter between runs exceeds the sensor noise (two-stage weighted least squares).
//!
//! Two formulations:
//! - **fixed intercepts** (c_δ = c_β = 0): the exercise's model, where the geometric terms
//!   l/R and b/R pin the lines;
//! - **free intercepts** (the ISO 4138 gradient method): only the slopes carry C1 and C2,
//!   and c_δ, c_β absorb the constant offsets of real sensors (a steering-wheel zero off by
//!   a tenth of a degree, an accelerometer bias, a slip sensor's misalignment). They are
//!   reported as the estimated offsets i_s·c_δ and c_β.
//!
//! **Default: free intercepts**, because an offset that the fixed formulation must explain
//! through C1 and C2 biases them, while the free one costs only two degrees of freedom;
//! both are always computed and a warning is raised when they disagree beyond their intervals.
//!
//! The problem is linear in the compliances 1/C1, 1/C2 (and the offsets): it is solved as a
//! bounded QP with clarabel, and the same residuals in (C1, C2, c_δ, c_β) are solved with
//! argmin ([`crate::ident::lsq`]), whose covariance gives the intervals. The two solutions
//! must agree.

use crate::error::{Error, Result};
use crate::ident::lsq::{self, FitResult, Problem};
use crate::ident::qp;
use crate::ident::warning::FitWarning;
use crate::measurement::HandlingData;
use crate::model::single_track::Params;
use crate::model::single_track::VehicleCase;
use crate::signal::{mean, std_dev};
use crate::stats::t_quantile_975;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Bounds on an axle cornering stiffness [N/rad].
pub const C_BOUNDS: (f64, f64) = (1e3, 1e7);
/// Bounds on the steering offset c_δ (front wheel) [rad] and side-slip offset [rad].
pub const OFFSET_BOUNDS: (f64, f64) = (-0.1, 0.1);
/// Radius spread between runs that triggers a warning.
pub const RADIUS_SPREAD_WARNING: f64 = 0.10;

/// Means of one run of the steady-state file.
#[derive(Clone, Debug, Serialize)]
pub struct RunMean {
    /// Run index.
    pub run: usize,
    /// Samples in the run.
    pub n: usize,
    /// Mean forward speed [m/s].
    pub vx: f64,
    /// Mean lateral acceleration [m/s²].
    pub ay: f64,
    /// Mean yaw velocity [rad/s].
    pub r: f64,
    /// Mean steering-wheel angle [rad].
    pub delta_s: f64,
    /// Mean side slip [rad].
    pub beta: f64,
    /// Within-run standard deviations of ay, delta_s, beta.
    pub sd_ay: f64,
    /// Within-run standard deviation of delta_s [rad].
    pub sd_delta_s: f64,
    /// Within-run standard deviation of beta [rad].
    pub sd_beta: f64,
    /// Radius V/r [m] (signed).
    pub radius_v_r: f64,
    /// Radius V²/a_y [m] (signed).
    pub radius_v2_ay: f64,
    /// Radius a_y/r² [m] (signed by the turn).
    pub radius_ay_r2: f64,
}

impl RunMean {
    /// +1 for a left turn, −1 for a right turn.
    pub fn direction(&self) -> f64 {
        if self.r >= 0.0 {
            1.0
        } else {
            -1.0
        }
    }
    /// Mean of the three radius estimates, unsigned [m].
    pub fn radius(&self) -> f64 {
        (self.radius_v_r.abs() + self.radius_v2_ay.abs() + self.radius_ay_r2.abs()) / 3.0
    }
}

/// Means of every run (run index > 0).
pub fn run_means(d: &HandlingData) -> Result<Vec<RunMean>> {
    let run = d.run.as_ref().ok_or_else(|| {
        Error::file(
            &d.path,
            "no 'run' channel",
            "the steady-state fit needs run indices (0 = transient)",
        )
    })?;
    let beta = d.beta.as_ref().ok_or_else(|| {
        Error::file(
            &d.path,
            "no 'beta' channel",
            "the steady-state fit needs the side-slip angle",
        )
    })?;
    let mut ids: Vec<usize> = run
        .iter()
        .filter(|v| **v >= 0.5)
        .map(|v| v.round() as usize)
        .collect();
    ids.sort_unstable();
    ids.dedup();
    let mut out = Vec::new();
    for k in ids {
        let idx: Vec<usize> = (0..d.len())
            .filter(|&i| run[i].round() as usize == k)
            .collect();
        if idx.len() < 2 {
            continue;
        }
        let pick = |x: &[f64]| idx.iter().map(|&i| x[i]).collect::<Vec<f64>>();
        let (vx, ay, r, ds, b) = (
            pick(&d.vx),
            pick(&d.ay),
            pick(&d.r),
            pick(&d.delta_s),
            pick(beta),
        );
        let (mv, ma, mr) = (mean(&vx), mean(&ay), mean(&r));
        let dir = if mr >= 0.0 { 1.0 } else { -1.0 };
        out.push(RunMean {
            run: k,
            n: idx.len(),
            vx: mv,
            ay: ma,
            r: mr,
            delta_s: mean(&ds),
            beta: mean(&b),
            sd_ay: std_dev(&ay),
            sd_delta_s: std_dev(&ds),
            sd_beta: std_dev(&b),
            radius_v_r: mv / mr,
            radius_v2_ay: mv * mv / ma,
            radius_ay_r2: dir * ma.abs() / (mr * mr),
        });
    }
    Ok(out)
}

/// Which radius the fit uses for the geometric terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
pub enum RadiusMode {
    /// One radius for every run: the median of the three estimates of all runs (default;
    /// a constant-radius test is one circle, and per-run estimates carry sensor offsets).
    Average,
    /// Each run's own V/r.
    PerRun,
}

/// Summary of the radius estimates.
#[derive(Clone, Debug, Serialize)]
pub struct RadiusSummary {
    /// The average radius [m] (median over runs and methods).
    pub average: f64,
    /// Standard deviation over runs of the per-run three-way mean [m].
    pub spread: f64,
    /// Smallest per-run radius [m].
    pub min: f64,
    /// Largest per-run radius [m].
    pub max: f64,
}

/// Radius summary of the runs.
pub fn radius_summary(runs: &[RunMean]) -> RadiusSummary {
    let mut all: Vec<f64> = runs
        .iter()
        .flat_map(|r| {
            [
                r.radius_v_r.abs(),
                r.radius_v2_ay.abs(),
                r.radius_ay_r2.abs(),
            ]
        })
        .collect();
    all.sort_by(f64::total_cmp);
    let average = if all.is_empty() {
        f64::NAN
    } else if all.len() % 2 == 1 {
        all[all.len() / 2]
    } else {
        0.5 * (all[all.len() / 2 - 1] + all[all.len() / 2])
    };
    let per: Vec<f64> = runs.iter().map(|r| r.radius()).collect();
    RadiusSummary {
        average,
        spread: std_dev(&per),
        min: per.iter().cloned().fold(f64::INFINITY, f64::min),
        max: per.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// Fit options.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Options {
    /// Smallest |a_y| used [m/s²].
    pub ay_min: f64,
    /// Largest |a_y| used [m/s²].
    pub ay_max: f64,
    /// Radius for the geometric terms.
    pub radius: RadiusMode,
    /// Fit all samples of the runs instead of the run means.
    pub samples: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            ay_min: 0.0,
            ay_max: 4.0,
            radius: RadiusMode::Average,
            samples: false,
        }
    }
}

/// One data point of the fit.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Point {
    /// The run the point belongs to.
    pub run: usize,
    /// Lateral acceleration [m/s²].
    pub ay: f64,
    /// Signed curvature [1/m].
    pub kappa: f64,
    /// Front-wheel angle δ_s/i_s [rad].
    pub delta: f64,
    /// Side slip [rad].
    pub beta: f64,
    /// Noise level of delta [rad].
    pub sigma_delta: f64,
    /// Noise level of beta [rad].
    pub sigma_beta: f64,
}

/// The steady-state residual generator in (C1, C2[, c_δ, c_β]).
#[derive(Clone, Debug)]
pub struct SteadyStateProblem {
    /// Data points.
    pub points: Vec<Point>,
    /// Mass [kg].
    pub m: f64,
    /// CG to front axle [m].
    pub a: f64,
    /// CG to rear axle [m].
    pub b: f64,
    /// Free intercepts.
    pub free: bool,
}

impl SteadyStateProblem {
    fn l(&self) -> f64 {
        self.a + self.b
    }

    /// Model (δ, β) at a point for parameters p.
    pub fn model(&self, p: &[f64], pt: &Point) -> (f64, f64) {
        let (c1, c2) = (p[0], p[1]);
        let (cd, cb) = if self.free { (p[2], p[3]) } else { (0.0, 0.0) };
        let l = self.l();
        (
            l * pt.kappa + cd + self.m / l * (self.b / c1 - self.a / c2) * pt.ay,
            self.b * pt.kappa + cb - self.m * self.a / (l * c2) * pt.ay,
        )
    }

    /// The linear form: weighted A, y in x = (1/C1, 1/C2[, c_δ, c_β]).
    pub fn linear_form(&self) -> (DMatrix<f64>, DVector<f64>) {
        let np = if self.free { 4 } else { 2 };
        let n = self.points.len();
        let l = self.l();
        let mut a = DMatrix::zeros(2 * n, np);
        let mut y = DVector::zeros(2 * n);
        for (i, pt) in self.points.iter().enumerate() {
            let wd = 1.0 / pt.sigma_delta;
            let wb = 1.0 / pt.sigma_beta;
            a[(2 * i, 0)] = self.m * self.b / l * pt.ay * wd;
            a[(2 * i, 1)] = -self.m * self.a / l * pt.ay * wd;
            y[2 * i] = (pt.delta - l * pt.kappa) * wd;
            a[(2 * i + 1, 1)] = -self.m * self.a / l * pt.ay * wb;
            y[2 * i + 1] = (pt.beta - self.b * pt.kappa) * wb;
            if self.free {
                a[(2 * i, 2)] = wd;
                a[(2 * i + 1, 3)] = wb;
            }
        }
        (a, y)
    }
}

impl Problem for SteadyStateProblem {
    fn names(&self) -> Vec<String> {
        let mut v = vec!["C1".to_string(), "C2".to_string()];
        if self.free {
            v.push("c_delta".into());
            v.push("c_beta".into());
        }
        v
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let mut r = Vec::with_capacity(2 * self.points.len());
        for pt in &self.points {
            let (d, b) = self.model(p, pt);
            r.push((pt.delta - d) / pt.sigma_delta);
            r.push((pt.beta - b) / pt.sigma_beta);
        }
        r
    }
}

pub use crate::stats::Interval;

/// The result of one formulation.
#[derive(Clone, Debug, Serialize)]
pub struct Formulation {
    /// "free-intercepts" or "fixed-intercepts".
    pub name: String,
    /// Front axle cornering stiffness [N/rad].
    pub c1: Interval,
    /// Rear axle cornering stiffness [N/rad].
    pub c2: Interval,
    /// Correlation of C1 and C2.
    pub correlation_c1_c2: f64,
    /// Whether the data determine C1 and C2 (of their log-scale intervals).
    pub determination_c1_c2: [crate::stats::Determination; 2],
    /// Understeer gradient η [rad/(m/s²)], front-wheel angle.
    pub understeer_gradient: Interval,
    /// η in deg/g (front wheel).
    pub understeer_gradient_deg_per_g: Interval,
    /// Steering-wheel offset i_s c_δ [rad] (free intercepts).
    pub steer_offset: Option<Interval>,
    /// Side-slip offset c_β [rad] (free intercepts).
    pub beta_offset: Option<Interval>,
    /// R² of the understeer part δ − lκ against its model.
    pub r2_steer: f64,
    /// R² of β − bκ against its model.
    pub r2_beta: f64,
    /// RMS residual of the steering-wheel angle [rad].
    pub rms_steer: f64,
    /// RMS residual of β [rad].
    pub rms_beta: f64,
    /// The QP (clarabel) solution (C1, C2).
    pub qp_c1_c2: [f64; 2],
    /// Largest relative difference between the QP and argmin solutions.
    pub qp_argmin_difference: f64,
    /// C1, C2 and η [deg/g] with every interval: noise-only (Jacobian), jackknife over the
    /// runs, and the default (the wider of the two). `c1`, `c2` and the η intervals above
    /// are the defaults.
    pub uncertainty: Vec<crate::ident::Uncertain>,
    /// Covariance of (C1, C2) behind the default intervals [(N/rad)²]: the noise-only
    /// covariance scaled to the default variances, its correlation kept.
    pub covariance_c1_c2: [[f64; 2]; 2],
    /// The full fit statistics (argmin).
    pub fit: FitResult,
}

/// Largest relative difference between the QP (clarabel) and argmin solutions before a
/// warning.
pub const QP_ARGMIN_TOLERANCE: f64 = 1e-6;

/// The whole steady-state identification of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CorneringResult {
    /// Case.
    pub case: String,
    /// Mass [kg].
    pub mass: f64,
    /// CG to front axle [m].
    pub a: f64,
    /// CG to rear axle [m].
    pub b: f64,
    /// Run means.
    pub runs: Vec<RunMean>,
    /// Radius estimates.
    pub radius: RadiusSummary,
    /// Options used.
    pub options: Options,
    /// Runs inside the a_y range.
    pub runs_used: Vec<usize>,
    /// Points fitted.
    pub points: Vec<Point>,
    /// The default formulation (free intercepts).
    pub free: Formulation,
    /// The exercise's formulation (fixed intercepts).
    pub fixed: Formulation,
    /// Warnings.
    pub warnings: Vec<FitWarning>,
}

impl CorneringResult {
    /// The reported (default) formulation.
    pub fn chosen(&self) -> &Formulation {
        &self.free
    }

    /// Single-track parameters with the fitted C1, C2 and a given Izz.
    pub fn params(&self, is: f64, izz: f64) -> Params {
        Params {
            m: self.mass,
            a: self.a,
            b: self.b,
            c1: self.free.c1.value,
            c2: self.free.c2.value,
            izz,
            is,
        }
    }
}

/// The QP's bounds on (1/C1, 1/C2[, offsets]): lower and upper.
fn qp_bounds(prob: &SteadyStateProblem) -> (Vec<f64>, Vec<f64>) {
    let mut lo = vec![1.0 / C_BOUNDS.1, 1.0 / C_BOUNDS.1];
    let mut hi = vec![1.0 / C_BOUNDS.0, 1.0 / C_BOUNDS.0];
    if prob.free {
        lo.extend([OFFSET_BOUNDS.0; 2]);
        hi.extend([OFFSET_BOUNDS.1; 2]);
    }
    (lo, hi)
}

/// The goodness of fit of parameters p: (R² of the steer equation, R² of the β equation,
/// RMS steer residual [rad at the road wheel], RMS β residual [rad]), each on the part of
/// the signal the cornering stiffnesses explain (δ − l·κ and β − b·κ).
fn goodness(prob: &SteadyStateProblem, p: &[f64]) -> [f64; 4] {
    let l = prob.a + prob.b;
    let r2 = |obs: &[f64], pred: &[f64]| {
        let m = mean(obs);
        let ss_tot: f64 = obs.iter().map(|v| (v - m).powi(2)).sum();
        let ss_res: f64 = obs.iter().zip(pred).map(|(o, p)| (o - p).powi(2)).sum();
        1.0 - ss_res / ss_tot
    };
    let (mut od, mut pd, mut ob, mut pb) = (vec![], vec![], vec![], vec![]);
    for pt in &prob.points {
        let (d, b) = prob.model(p, pt);
        od.push(pt.delta - l * pt.kappa);
        pd.push(d - l * pt.kappa);
        ob.push(pt.beta - prob.b * pt.kappa);
        pb.push(b - prob.b * pt.kappa);
    }
    let rms = |o: &[f64], q: &[f64]| {
        (o.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / o.len() as f64).sqrt()
    };
    [r2(&od, &pd), r2(&ob, &pb), rms(&od, &pd), rms(&ob, &pb)]
}

/// Jackknife over the runs: the QP without each run in turn (the problem is linear in
/// 1/C1, 1/C2, so the QP gives each leave-one-run-out estimate exactly). Returns the
/// leave-one-out C1, C2 [N/rad] and η [deg/g]; empty below four runs.
fn jackknife(prob: &SteadyStateProblem, lo: &[f64], hi: &[f64]) -> [Vec<f64>; 3] {
    let l = prob.a + prob.b;
    let mut runs: Vec<usize> = prob.points.iter().map(|p| p.run).collect();
    runs.sort_unstable();
    runs.dedup();
    let mut jc1 = Vec::new();
    let mut jc2 = Vec::new();
    let mut jeta = Vec::new();
    if runs.len() >= 4 {
        for &r in &runs {
            let sub = SteadyStateProblem {
                points: prob.points.iter().filter(|p| p.run != r).copied().collect(),
                ..prob.clone()
            };
            let (am, y) = sub.linear_form();
            if let Ok(x) = qp::bounded_lsq(&am, &y, lo, hi) {
                let (a, b) = (1.0 / x[0], 1.0 / x[1]);
                jc1.push(a);
                jc2.push(b);
                jeta.push(crate::units::deg_per_g(
                    prob.m / l * (prob.b / a - prob.a / b),
                ));
            }
        }
    }
    [jc1, jc2, jeta]
}

fn formulation(prob: &SteadyStateProblem, is: f64, what: &str) -> Result<Formulation> {
    let (am, y) = prob.linear_form();
    let (lo, hi) = qp_bounds(prob);
    let x = qp::bounded_lsq(&am, &y, &lo, &hi)?;
    let qp_c = [1.0 / x[0], 1.0 / x[1]];
    // argmin from a deliberately rough start (±30% of the QP answer, offsets at zero).
    let mut p0 = vec![qp_c[0] * 1.3, qp_c[1] * 0.7];
    let mut bounds = vec![C_BOUNDS, C_BOUNDS];
    if prob.free {
        p0.extend([0.0, 0.0]);
        bounds.extend([OFFSET_BOUNDS; 2]);
    }
    let fit = lsq::solve(prob, &p0, &bounds, what)?;
    let p = fit.values();
    let mut diff = 0.0f64;
    for k in 0..2 {
        diff = diff.max((p[k] / qp_c[k] - 1.0).abs());
    }
    let beta_offset = prob.free.then(|| Interval {
        value: p[3],
        ci95: fit.estimates[3].ci95,
    });
    let l = prob.a + prob.b;
    let eta = prob.m / l * (prob.b / p[0] - prob.a / p[1]);
    let g = [
        -prob.m * prob.b / l / (p[0] * p[0]),
        prob.m * prob.a / l / (p[1] * p[1]),
    ];
    let cov2 = vec![
        vec![fit.covariance[0][0], fit.covariance[0][1]],
        vec![fit.covariance[1][0], fit.covariance[1][1]],
    ];
    let se = lsq::delta_variance(&cov2, &g).max(0.0).sqrt();
    let to_deg_g = crate::units::deg_per_g(1.0);
    let [r2_steer, r2_beta, rms_steer, rms_beta] = goodness(prob, &p);
    let [jc1, jc2, jeta] = jackknife(prob, &lo, &hi);
    let noise_se = |k: usize| fit.estimates[k].std_err;
    let u_c1 = crate::ident::Uncertain::new("C1", p[0], noise_se(0), fit.dof, &jc1, 0.0);
    let u_c2 = crate::ident::Uncertain::new("C2", p[1], noise_se(1), fit.dof, &jc2, 0.0);
    let u_eta = crate::ident::Uncertain::new(
        "understeer gradient [deg/g]",
        crate::units::deg_per_g(eta),
        crate::units::deg_per_g(se),
        fit.dof,
        &jeta,
        0.0,
    );
    let t = t_quantile_975(fit.dof);
    let sd = |u: &crate::ident::Uncertain| (u.default.ci95[1] - u.default.ci95[0]) / 2.0;
    let scale = |k: usize, u: &crate::ident::Uncertain| {
        let n = noise_se(k) * t;
        if n > 0.0 {
            sd(u) / n
        } else {
            1.0
        }
    };
    let (s1, s2) = (scale(0, &u_c1), scale(1, &u_c2));
    let covariance_c1_c2 = [
        [
            fit.covariance[0][0] * s1 * s1,
            fit.covariance[0][1] * s1 * s2,
        ],
        [
            fit.covariance[1][0] * s1 * s2,
            fit.covariance[1][1] * s2 * s2,
        ],
    ];
    let mut fit = fit;
    if diff > QP_ARGMIN_TOLERANCE {
        fit.warnings.push(FitWarning::QpArgminDiffer {
            difference: diff,
            tolerance: QP_ARGMIN_TOLERANCE,
        });
    }
    let eta_default = u_eta.default;
    let half = (eta_default.ci95[1] - eta_default.ci95[0]) / 2.0;
    if half > eta_default.value.abs() {
        fit.warnings.push(FitWarning::EtaSignUnknown {
            value: eta_default.value,
            half_width: half,
        });
    }
    Ok(Formulation {
        name: if prob.free {
            "free-intercepts".into()
        } else {
            "fixed-intercepts".into()
        },
        // Stiffnesses: their intervals on the log scale (the covariance above is the Wald one).
        c1: u_c1.default.log_scale(),
        c2: u_c2.default.log_scale(),
        correlation_c1_c2: fit.correlation[0][1],
        determination_c1_c2: [&u_c1, &u_c2].map(|u| u.default.log_scale().determination()),
        understeer_gradient: Interval {
            value: eta,
            ci95: [
                eta_default.ci95[0] / to_deg_g,
                eta_default.ci95[1] / to_deg_g,
            ],
        },
        understeer_gradient_deg_per_g: eta_default,
        steer_offset: prob.free.then(|| Interval {
            value: p[2] * is,
            ci95: [fit.estimates[2].ci95[0] * is, fit.estimates[2].ci95[1] * is],
        }),
        beta_offset,
        r2_steer,
        r2_beta,
        rms_steer: rms_steer * is,
        rms_beta,
        qp_c1_c2: qp_c,
        qp_argmin_difference: diff,
        uncertainty: vec![u_c1, u_c2, u_eta],
        covariance_c1_c2,
        fit,
    })
}

/// The runs whose |a_y| lies in the options' range; an error when fewer than three do.
fn select_runs<'a>(
    d: &HandlingData,
    runs: &'a [RunMean],
    opts: &Options,
) -> Result<Vec<&'a RunMean>> {
    let path = &d.path;
    let used: Vec<&RunMean> = runs
        .iter()
        .filter(|r| r.ay.abs() >= opts.ay_min && r.ay.abs() <= opts.ay_max)
        .collect();
    if used.is_empty() {
        return Err(Error::file(
            path,
            format!(
                "no run has |a_y| within [{}, {}] m/s² (runs span {:.2} to {:.2})",
                opts.ay_min,
                opts.ay_max,
                runs.iter()
                    .map(|r| r.ay.abs())
                    .fold(f64::INFINITY, f64::min),
                runs.iter().map(|r| r.ay.abs()).fold(0.0, f64::max)
            ),
            "widen --ay-min/--ay-max",
        ));
    }
    if used.len() < 3 {
        return Err(Error::file(
            path,
            format!(
                "only {} run(s) within the a_y range [{}, {}] m/s² (at least 3 needed for two stiffnesses and their intervals)",
                used.len(),
                opts.ay_min,
                opts.ay_max
            ),
            "widen the range or add runs",
        ));
    }
    Ok(used)
}

/// The points of the fit: one per used run (its means, σ shrunk by √n) or, with
/// `opts.samples`, one per sample of a used run; σ from the pooled within-run standard
/// deviations of all runs (floored for noise-free data), δ at the road wheel [rad].
fn points_of(
    d: &HandlingData,
    runs: &[RunMean],
    used: &[&RunMean],
    radius: &RadiusSummary,
    veh: &VehicleCase,
    opts: &Options,
) -> Vec<Point> {
    // Noise levels: pooled within-run standard deviations (floored for noise-free data).
    let pool = |f: &dyn Fn(&RunMean) -> f64| {
        let num: f64 = runs.iter().map(|r| f(r).powi(2) * (r.n - 1) as f64).sum();
        let den: f64 = runs.iter().map(|r| (r.n - 1) as f64).sum();
        (num / den).sqrt().max(1e-9)
    };
    let sd_ds = pool(&|r| r.sd_delta_s);
    let sd_b = pool(&|r| r.sd_beta);
    let is = veh.steering_ratio;
    let kappa_of = |r: &RunMean| match opts.radius {
        RadiusMode::Average => r.direction() / radius.average,
        RadiusMode::PerRun => 1.0 / r.radius_v_r,
    };
    let mut points = Vec::new();
    if opts.samples {
        let run = d.run.as_ref().expect("checked in run_means");
        let beta = d.beta.as_ref().expect("checked in run_means");
        for r in used {
            let k = kappa_of(r);
            for i in 0..d.len() {
                if run[i].round() as usize == r.run {
                    points.push(Point {
                        run: r.run,
                        ay: d.ay[i],
                        kappa: k,
                        delta: d.delta_s[i] / is,
                        beta: beta[i],
                        sigma_delta: sd_ds / is,
                        sigma_beta: sd_b,
                    });
                }
            }
        }
    } else {
        for r in used {
            let sq = (r.n as f64).sqrt();
            points.push(Point {
                run: r.run,
                ay: r.ay,
                kappa: kappa_of(r),
                delta: r.delta_s / is,
                beta: r.beta,
                sigma_delta: sd_ds / is / sq,
                sigma_beta: sd_b / sq,
            });
        }
    }
    points
}

/// The second stage of the weighting, scaling each point's σ in place.
fn reweight(points: &mut [Point], veh: &VehicleCase) -> Result<()> {
    // Second stage of the weighting: the scatter of each channel about the model (equation
    // error: driver, small nonlinearities) can exceed the sensor noise; each channel's noise
    // level is scaled up by its own residual RMS from a first free-intercept solve, so that
    // neither channel dominates by an over-optimistic weight.
    let first = SteadyStateProblem {
        points: points.to_vec(),
        m: veh.mass(),
        a: veh.a(),
        b: veh.b(),
        free: true,
    };
    let (am, y) = first.linear_form();
    let (lo, hi) = qp_bounds(&first);
    let x = qp::bounded_lsq(&am, &y, &lo, &hi)?;
    let res = first.residuals(&[1.0 / x[0], 1.0 / x[1], x[2], x[3]]);
    let dof_share = (res.len() as f64 - 4.0).max(1.0) / res.len() as f64;
    let ch = |k: usize| {
        let v: Vec<f64> = res.iter().skip(k).step_by(2).map(|r| r * r).collect();
        (v.iter().sum::<f64>() / v.len() as f64 / dof_share)
            .max(1.0)
            .sqrt()
    };
    let (fd, fb) = (ch(0), ch(1));
    for p in points.iter_mut() {
        p.sigma_delta *= fd;
        p.sigma_beta *= fb;
    }
    Ok(())
}

/// Identifies C1 and C2 from a steady-state circular test.
pub fn fit(d: &HandlingData, veh: &VehicleCase, opts: Options) -> Result<CorneringResult> {
    let path = &d.path;
    if !(opts.ay_min >= 0.0 && opts.ay_max > opts.ay_min) {
        return Err(Error::input(
            "--ay-min/--ay-max",
            format!("empty a_y range [{}, {}] m/s²", opts.ay_min, opts.ay_max),
            "choose 0 ≤ ay-min < ay-max, e.g. --ay-max 4",
        ));
    }
    let runs = run_means(d)?;
    let radius = radius_summary(&runs);
    let mut warnings = Vec::new();
    if radius.max / radius.min - 1.0 > RADIUS_SPREAD_WARNING {
        warnings.push(FitWarning::RadiusSpread {
            percent: 100.0 * (radius.max / radius.min - 1.0),
            min: radius.min,
            max: radius.max,
        });
    }
    let used = select_runs(d, &runs, &opts)?;
    let run_ids: Vec<usize> = used.iter().map(|r| r.run).collect();
    let is = veh.steering_ratio;
    let mut points = points_of(d, &runs, &used, &radius, veh, &opts);
    let what = path.display().to_string();
    reweight(&mut points, veh)?;
    let mk = |free| SteadyStateProblem {
        points: points.clone(),
        m: veh.mass(),
        a: veh.a(),
        b: veh.b(),
        free,
    };
    let free = formulation(&mk(true), is, &what)?;
    let fixed = formulation(&mk(false), is, &what)?;
    for (n, f) in [("free", &free), ("fixed", &fixed)] {
        for w in &f.fit.warnings {
            warnings.push(FitWarning::Intercepts {
                formulation: n.into(),
                warning: Box::new(w.clone()),
            });
        }
    }
    let disjoint = |a: &Interval, b: &Interval| a.ci95[1] < b.ci95[0] || b.ci95[1] < a.ci95[0];
    if disjoint(&free.c1, &fixed.c1) || disjoint(&free.c2, &fixed.c2) {
        warnings.push(FitWarning::InterceptsDisagree {
            c1: [fixed.c1.value, free.c1.value],
            c2: [fixed.c2.value, free.c2.value],
            steer_offset: free.steer_offset.map_or(0.0, |o| o.value),
            beta_offset: free.beta_offset.map_or(0.0, |o| o.value),
        });
    }
    Ok(CorneringResult {
        case: veh.case.clone(),
        mass: veh.mass(),
        a: veh.a(),
        b: veh.b(),
        runs,
        radius,
        options: opts,
        runs_used: run_ids,
        points,
        free,
        fixed,
        warnings,
    })
}
