//! Weighted nonlinear least squares with argmin, and the statistics of the estimate.
//!
//! A [`Problem`] gives weighted residuals r(p) (each residual divided by its noise level).
//! The solver minimises ½‖r(p)‖² with argmin's Gauss-Newton method in transformed parameters
//! θ, p = lo + (hi − lo)·s(θ) with a logistic s, so that every parameter stays inside its
//! bounds (argmin has no bounds); the Jacobian is the problem's closed form when it has one
//! ([`Problem::analytic_jacobian`], times dp/dθ), else a central difference. At the optimum
//! the covariance follows from the Jacobian J in the physical parameters:
//!
//! ```text
//!   Cov(p) = s² (JᵀJ)⁻¹,   s² = ‖r‖² / (n − n_p)
//! ```
//!
//! so that intervals widen when the model does not explain the data to the stated noise
//! level. 95% intervals use Student's t with n − n_p degrees of freedom. Warnings are raised
//! for a rank-deficient or ill-conditioned JᵀJ, intervals wider than the estimate, and a
//! parameter at a bound.
//!
//! Where both Gauss-Newton variants fail (a singular JᵀJ: "Non-invertible matrix") or end
//! above their starting cost, a damped Levenberg-Marquardt step takes over from the start
//! ([`levenberg_marquardt`]): with Marquardt's scaling D = diag(JᵀJ) it solves
//!
//! ```text
//!   (JᵀJ + λ D) δ = −Jᵀr,   ρ = (c(θ) − c(θ + δ)) / (−Jᵀr·δ − ½ δᵀJᵀJ δ),   c = ½‖r‖²
//! ```
//!
//! accepting the step when the gain ratio ρ > 10⁻⁴ (then λ ← λ·max(⅓, 1 − (2ρ − 1)³)),
//! else λ ← λ·ν, ν ← 2ν (Nielsen's update). λ D is positive definite wherever a column of
//! J is non-zero, so a singular Gauss-Newton system does not end the fit. It stops on a
//! relative cost change below 10⁻¹⁴, a step below 10⁻¹² of ‖θ‖, or a scaled gradient
//! max_k |Jᵀr|_k / √((JᵀJ)_kk · 2c) below 10⁻¹⁰ (the cosine of r with each column of J,
//! scale-free); a Jacobian that is zero at the start gives no direction and is a failure.
//! [`set_method`] makes every fit use it alone, to compare the solvers on the same fits.
//!
//! Caps: each solver runs at most 60 iterations (the damped one 200 steps, rejected ones
//! counted), and one fit at most [`SOLVE_TIME_CAP`] of
//! wall-clock time (argmin's line search has no iteration limit of its own, and on absurd
//! inputs it can backtrack for ever): past it every residual evaluation fails, the solvers
//! stop, and [`solve`] returns a one-line error naming the data.

use crate::error::{Error, Result};
use crate::ident::warning::FitWarning;
use crate::stats::t_quantile_975;
use argmin::core::{CostFunction, Executor, Gradient, Jacobian, Operator, State};
use argmin::solver::gaussnewton::{GaussNewton, GaussNewtonLS};
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::BacktrackingLineSearch;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// A weighted least-squares problem.
pub trait Problem {
    /// Parameter names (for reports).
    fn names(&self) -> Vec<String>;
    /// Weighted residuals at `p`.
    fn residuals(&self, p: &[f64]) -> Vec<f64>;
    /// The Jacobian of [`Problem::residuals`] in the physical parameters when the problem
    /// has it in closed form; `None` (the default) makes the solver use central differences.
    fn analytic_jacobian(&self, _p: &[f64]) -> Option<DMatrix<f64>> {
        None
    }
}

/// An estimated parameter.
#[derive(Clone, Debug, Serialize)]
pub struct Estimate {
    /// Name.
    pub name: String,
    /// Value.
    pub value: f64,
    /// Standard error.
    pub std_err: f64,
    /// 95% confidence interval.
    pub ci95: [f64; 2],
    /// True when the estimate lies at (within 0.1% of) a bound.
    pub at_bound: bool,
    /// Of a magnitude (positive lower bound, log-scale interval): whether the data determine
    /// it ([`crate::stats::Determination`]); absent for a parameter that may be zero or
    /// negative.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub determination: Option<crate::stats::Determination>,
}

/// The result of a fit.
#[derive(Clone, Debug, Serialize)]
pub struct FitResult {
    /// Estimates in the order of [`Problem::names`].
    pub estimates: Vec<Estimate>,
    /// Covariance matrix (row-major).
    pub covariance: Vec<Vec<f64>>,
    /// Correlation matrix (row-major).
    pub correlation: Vec<Vec<f64>>,
    /// Number of residuals.
    pub n: usize,
    /// Degrees of freedom n − n_p.
    pub dof: usize,
    /// Weighted residual sum of squares ‖r‖².
    pub ssr: f64,
    /// Residual variance factor s² = ssr/dof (≈ 1 when the noise levels are right).
    pub s2: f64,
    /// Condition number of JᵀJ with unit-norm columns.
    pub condition: f64,
    /// Solver iterations.
    pub iterations: u64,
    /// Why the solver stopped.
    pub termination: String,
    /// Warnings (non-identifiable, ill-conditioned, bound active, solver failure).
    pub warnings: Vec<FitWarning>,
    /// False when the solver failed and the values are its starting point.
    pub converged: bool,
}

impl FitResult {
    /// Values of the estimates.
    pub fn values(&self) -> Vec<f64> {
        self.estimates.iter().map(|e| e.value).collect()
    }
}

/// Central-difference Jacobian of the residuals in the physical parameters.
pub fn jacobian(prob: &dyn Problem, p: &[f64]) -> DMatrix<f64> {
    let r0 = prob.residuals(p);
    let mut j = DMatrix::zeros(r0.len(), p.len());
    for k in 0..p.len() {
        // Relative step with an absolute floor: a parameter at or near zero (an offset)
        // still gets a step the residuals resolve.
        let h = 1e-6 * p[k].abs() + 1e-9;
        let mut pp = p.to_vec();
        let mut pm = p.to_vec();
        pp[k] += h;
        pm[k] -= h;
        let rp = prob.residuals(&pp);
        let rm = prob.residuals(&pm);
        for i in 0..r0.len() {
            j[(i, k)] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    j
}

/// A [`Problem`] over unbounded coordinates θ: parameter i is
/// p_i = lo_i + (hi_i − lo_i)·s(θ_i) with the logistic s(θ) = 1/(1 + e^−θ), on ln p when
/// lo_i > 0 (module docs); what [`levenberg_marquardt`] minimises.
pub struct Bounded<'a> {
    /// The least-squares problem in its own parameters p.
    pub prob: &'a dyn Problem,
    /// Lower bounds of p, in p's units.
    pub lo: Vec<f64>,
    /// Upper bounds of p, in p's units.
    pub hi: Vec<f64>,
    /// When the fit's time is up ([`SOLVE_TIME_CAP`]).
    pub deadline: std::time::Instant,
}

/// Longest one least-squares fit may run: a fit of vdyn's takes well under a second.
pub const SOLVE_TIME_CAP: std::time::Duration = std::time::Duration::from_secs(60);

/// The error of an evaluation past the deadline.
const OUT_OF_TIME: &str = "time limit of the fit reached";

impl Bounded<'_> {
    fn in_time(&self) -> std::result::Result<(), argmin::core::Error> {
        if std::time::Instant::now() > self.deadline {
            Err(argmin::core::Error::msg(OUT_OF_TIME))
        } else {
            Ok(())
        }
    }
}

impl Bounded<'_> {
    /// Positive bounds are mapped logarithmically (scale-free), others linearly.
    fn map(&self, i: usize) -> (f64, f64, bool) {
        let log = self.lo[i] > 0.0;
        if log {
            (self.lo[i].ln(), self.hi[i].ln(), true)
        } else {
            (self.lo[i], self.hi[i], false)
        }
    }
    /// The parameters p of coordinates θ, clamped into [lo, hi].
    pub fn to_p(&self, th: &[f64]) -> Vec<f64> {
        th.iter()
            .enumerate()
            .map(|(i, t)| {
                let (l, h, log) = self.map(i);
                let q = l + (h - l) / (1.0 + (-t).exp());
                // exp(ln hi) can round one ulp above hi: clamp, so that an estimate at its
                // bound stays inside the range the fit file's check applies to it.
                let v = if log { q.exp() } else { q };
                v.clamp(self.lo[i], self.hi[i])
            })
            .collect()
    }
    /// dp/dθ of parameter `i` at θ = `t` (the chain rule of an analytic Jacobian).
    fn dp_dtheta(&self, i: usize, t: f64) -> f64 {
        let (l, h, log) = self.map(i);
        let sg = 1.0 / (1.0 + (-t).exp());
        let dq = (h - l) * sg * (1.0 - sg);
        if log {
            (l + (h - l) * sg).exp() * dq
        } else {
            dq
        }
    }
    /// The coordinates θ of parameters p (the inverse of [`Bounded::to_p`]; p at a bound maps
    /// to |θ| ≈ 20.7, the logistic share clamped to [10⁻⁹, 1 − 10⁻⁹]).
    pub fn to_theta(&self, p: &[f64]) -> Vec<f64> {
        p.iter()
            .enumerate()
            .map(|(i, v)| {
                let (l, h, log) = self.map(i);
                let q = if log { v.ln() } else { *v };
                let s = ((q - l) / (h - l)).clamp(1e-9, 1.0 - 1e-9);
                (s / (1.0 - s)).ln()
            })
            .collect()
    }
}

impl Operator for Bounded<'_> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;
    fn apply(&self, th: &Self::Param) -> std::result::Result<Self::Output, argmin::core::Error> {
        self.in_time()?;
        Ok(DVector::from_vec(
            self.prob.residuals(&self.to_p(th.as_slice())),
        ))
    }
}

impl Jacobian for Bounded<'_> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;
    fn jacobian(
        &self,
        th: &Self::Param,
    ) -> std::result::Result<Self::Jacobian, argmin::core::Error> {
        self.in_time()?;
        let th = th.as_slice();
        if let Some(mut j) = self.prob.analytic_jacobian(&self.to_p(th)) {
            for (k, t) in th.iter().enumerate() {
                j.column_mut(k).scale_mut(self.dp_dtheta(k, *t));
            }
            return Ok(j);
        }
        let mut out = None::<DMatrix<f64>>;
        for k in 0..th.len() {
            let h = 1e-6 * th[k].abs().max(1.0);
            let mut tp = th.to_vec();
            let mut tm = th.to_vec();
            tp[k] += h;
            tm[k] -= h;
            let rp = self.prob.residuals(&self.to_p(&tp));
            let rm = self.prob.residuals(&self.to_p(&tm));
            let j = out.get_or_insert_with(|| DMatrix::zeros(rp.len(), th.len()));
            for i in 0..rp.len() {
                j[(i, k)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        Ok(out.unwrap_or_else(|| DMatrix::zeros(0, 0)))
    }
}

impl CostFunction for Bounded<'_> {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, th: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        Ok(0.5 * self.apply(th)?.norm_squared())
    }
}

impl Gradient for Bounded<'_> {
    type Param = DVector<f64>;
    type Gradient = DVector<f64>;
    fn gradient(
        &self,
        th: &Self::Param,
    ) -> std::result::Result<Self::Gradient, argmin::core::Error> {
        let j = Jacobian::jacobian(self, th)?;
        Ok(j.transpose() * self.apply(th)?)
    }
}

/// The best parameter, iterations and termination reason of a solver's final state.
trait BestOf {
    fn best(&self, th0: &DVector<f64>) -> (DVector<f64>, u64, String);
}

impl<S: State<Param = DVector<f64>>> BestOf for S {
    fn best(&self, th0: &DVector<f64>) -> (DVector<f64>, u64, String) {
        (
            self.get_best_param()
                .cloned()
                .or_else(|| self.get_param().cloned())
                .unwrap_or(th0.clone()),
            self.get_iter(),
            self.get_termination_reason()
                .map(|t| t.text().to_string())
                .unwrap_or_default(),
        )
    }
}

/// Which solver [`solve`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Gauss-Newton, then with line search, then the damped step where both fail (default).
    GaussNewtonFirst,
    /// The damped (Levenberg-Marquardt) step alone.
    Damped,
}

static METHOD: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

/// Sets the solver of every later fit in this process (default
/// [`Method::GaussNewtonFirst`]): for comparing the solvers on the same fits.
pub fn set_method(m: Method) {
    METHOD.store(
        u8::from(m == Method::Damped),
        std::sync::atomic::Ordering::SeqCst,
    );
}

/// The solver in use ([`set_method`]).
pub fn method() -> Method {
    if METHOD.load(std::sync::atomic::Ordering::SeqCst) == 1 {
        Method::Damped
    } else {
        Method::GaussNewtonFirst
    }
}

/// Largest number of damped steps (accepted and rejected) of [`levenberg_marquardt`].
pub const LM_MAX_STEPS: u64 = 200;

/// How [`levenberg_marquardt`] ended.
pub struct LmEnd {
    /// The last iterate θ (coordinates of [`Bounded`]).
    pub theta: DVector<f64>,
    /// Steps tried, accepted or not (at most [`LM_MAX_STEPS`]).
    pub steps: u64,
    /// Met a stopping criterion (not the step cap).
    pub converged: bool,
    /// Which criterion ended the iteration, in words.
    pub why: String,
}

/// The damped least-squares minimisation of ½‖r(θ)‖² from `th0` (module docs).
pub fn levenberg_marquardt(
    b: &Bounded,
    th0: &DVector<f64>,
) -> std::result::Result<LmEnd, argmin::core::Error> {
    let mut th = th0.clone();
    let mut r = b.apply(&th)?;
    let mut c = 0.5 * r.norm_squared();
    let mut j = Jacobian::jacobian(b, &th)?;
    if j.iter().all(|v| *v == 0.0) {
        return Err(argmin::core::Error::msg(
            "the Jacobian is zero at the start: no direction to move",
        ));
    }
    let (mut lambda, mut nu) = (1e-3, 2.0);
    let n = th.len();
    let mut steps = 0;
    while steps < LM_MAX_STEPS {
        let a = j.transpose() * &j;
        let g = j.transpose() * &r;
        let dmax = (0..n).map(|k| a[(k, k)]).fold(0.0, f64::max);
        // Scaled gradient: the cosine of r with each column of J.
        let cos = (0..n)
            .map(|k| g[k].abs() / (a[(k, k)] * 2.0 * c).sqrt().max(1e-300))
            .fold(0.0, f64::max);
        if cos <= 1e-10 || c == 0.0 {
            return Ok(LmEnd {
                theta: th,
                steps,
                converged: true,
                why: "gradient orthogonal to the residuals".into(),
            });
        }
        steps += 1;
        let mut m = a.clone();
        for k in 0..n {
            m[(k, k)] += lambda * a[(k, k)].max(1e-12 * dmax).max(1e-300);
        }
        let Some(delta) = m.cholesky().map(|ch| ch.solve(&(-&g))) else {
            lambda *= nu;
            nu *= 2.0;
            continue;
        };
        let pred = -g.dot(&delta) - 0.5 * (delta.transpose() * &a * &delta)[(0, 0)];
        let tn = &th + &delta;
        let rn = b.apply(&tn)?;
        let cn = 0.5 * rn.norm_squared();
        let rho = if pred > 0.0 { (c - cn) / pred } else { -1.0 };
        if rho > 1e-4 && cn.is_finite() {
            let small_step = delta.norm() <= 1e-12 * (th.norm() + 1e-12);
            let small_change = c - cn <= 1e-14 * c;
            th = tn;
            r = rn;
            c = cn;
            lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            nu = 2.0;
            if small_step || small_change {
                return Ok(LmEnd {
                    theta: th,
                    steps,
                    converged: true,
                    why: if small_step {
                        "step below 1e-12 of the parameters".into()
                    } else {
                        "relative cost change below 1e-14".into()
                    },
                });
            }
            j = Jacobian::jacobian(b, &th)?;
        } else {
            lambda *= nu;
            nu *= 2.0;
            if lambda > 1e16 {
                return Ok(LmEnd {
                    theta: th,
                    steps,
                    converged: true,
                    why: "no downhill step left at the largest damping".into(),
                });
            }
        }
    }
    Ok(LmEnd {
        theta: th,
        steps,
        converged: false,
        why: format!("{LM_MAX_STEPS} damped steps without meeting a stopping criterion"),
    })
}

/// argmin's termination reason in vdyn's words: "converged: `criterion`" for its "Solver
/// converged", the iteration limit for "Maximum number of iterations reached", any other
/// reason as argmin words it.
fn in_own_words(argmin_reason: &str, criterion: &str) -> String {
    match argmin_reason {
        "Solver converged" => format!("converged: {criterion}"),
        "Maximum number of iterations reached" => {
            "stopped at the limit of 60 iterations without meeting the stopping criterion".into()
        }
        other => other.to_string(),
    }
}

/// What became of both Gauss-Newton variants, for the termination reason of the damped step.
fn gauss_newton_note(damped_only: bool, plain: &str, line_search: &str) -> String {
    let why = |w: &str| {
        if w.is_empty() {
            "ended above its start".to_string()
        } else {
            w.to_string()
        }
    };
    if damped_only {
        String::new()
    } else {
        format!(
            "; Gauss-Newton: {}; with line search: {}",
            why(plain),
            why(line_search)
        )
    }
}

/// Minimises the problem from `p0` within `bounds` (lo < hi; positive bounds are searched on
/// a log scale). `what` names the data in errors.
pub fn solve(
    prob: &dyn Problem,
    p0: &[f64],
    bounds: &[(f64, f64)],
    what: &str,
) -> Result<FitResult> {
    solve_within(prob, p0, bounds, what, SOLVE_TIME_CAP)
}

/// [`solve`] with a time cap of its own: past `cap`, a one-line error naming `what`.
pub fn solve_within(
    prob: &dyn Problem,
    p0: &[f64],
    bounds: &[(f64, f64)],
    what: &str,
    cap: std::time::Duration,
) -> Result<FitResult> {
    let deadline = std::time::Instant::now() + cap;
    let b = Bounded {
        prob,
        lo: bounds.iter().map(|x| x.0).collect(),
        hi: bounds.iter().map(|x| x.1).collect(),
        deadline,
    };
    let th0 = DVector::from_vec(b.to_theta(p0));
    let mapper = Bounded {
        prob,
        lo: b.lo.clone(),
        hi: b.hi.clone(),
        deadline,
    };
    let cost0 = 0.5
        * b.apply(&th0)
            .map(|r| r.norm_squared())
            .unwrap_or(f64::INFINITY);
    // argmin's Gauss-Newton stops when the residual norm ‖r‖ changes by less than `tol`
    // between iterations. 1e-12 of the starting norm: near the optimum the norm changes by
    // the square of the parameter error, so when it stalls at this level the step just
    // taken (quadratically convergent) has left the parameters far below any printed
    // digit. (A tolerance at rounding level never triggers: the norm jitters by more, and
    // every fit ran to the iteration limit.)
    let tol = ((2.0 * cost0).sqrt() * 1e-12).max(1e-300);
    let fresh = || Bounded {
        prob,
        lo: mapper.lo.clone(),
        hi: mapper.hi.clone(),
        deadline,
    };
    let best = |st: &dyn BestOf| st.best(&th0);
    // Plain Gauss-Newton first (in the bounded, transformed parameters it cannot run off);
    // where it fails or ends above its starting cost, Gauss-Newton with a backtracking
    // (Armijo) line search, which cannot step uphill. (argmin's line-search variant seeds
    // its line search with ‖r‖ rather than the cost ½‖r‖², which makes it stop early on
    // large residuals; it is therefore the fallback, not the default.)
    let cost_of = |th: &DVector<f64>| {
        fresh()
            .apply(th)
            .map(|r| 0.5 * r.norm_squared())
            .unwrap_or(f64::INFINITY)
    };
    let damped_only = method() == Method::Damped;
    let mut candidates = Vec::new();
    let mut why_plain = String::new();
    let mut why_ls = String::new();
    if !damped_only {
        let solver = GaussNewton::<f64>::new()
            .with_tolerance(tol)
            .map_err(|e| Error::Internal(format!("argmin: {e}")))?;
        match Executor::new(b, solver)
            .configure(|s| s.param(th0.clone()).max_iters(60))
            .run()
        {
            Ok(r) => {
                let (t, i, why) = best(r.state());
                let why = in_own_words(
                    &why,
                    "‖r‖ changed by less than 10⁻¹² of its start between Gauss-Newton iterations",
                );
                candidates.push((cost_of(&t), t, i, why));
            }
            Err(e) => why_plain = e.to_string(),
        }
    }
    let plain_ok = candidates.first().is_some_and(|c| c.0 <= cost0);
    if !damped_only && !plain_ok {
        let ls = BacktrackingLineSearch::new(
            ArmijoCondition::new(1e-4).map_err(|e| Error::Internal(format!("argmin: {e}")))?,
        );
        match Executor::new(fresh(), GaussNewtonLS::new(ls))
            .configure(|s| s.param(th0.clone()).max_iters(60))
            .run()
        {
            Ok(r) => {
                let (t, i, why) = best(r.state());
                let why = in_own_words(&why, "the line search's step fell below its tolerance");
                candidates.push((
                    cost_of(&t),
                    t,
                    i,
                    format!(
                        "{why} (Gauss-Newton with line search; plain Gauss-Newton: {})",
                        if why_plain.is_empty() {
                            "ended above its start".to_string()
                        } else {
                            why_plain.clone()
                        }
                    ),
                ));
            }
            Err(e) => why_ls = e.to_string(),
        }
    }
    // The damped step where neither Gauss-Newton variant reached a cost at or below the
    // start (module docs).
    let mut failure = None;
    let mut capped = None;
    if !candidates.iter().any(|c| c.0 <= cost0) {
        let gn = gauss_newton_note(damped_only, &why_plain, &why_ls);
        match levenberg_marquardt(&fresh(), &th0) {
            Ok(end) => {
                if !end.converged {
                    capped = Some(FitWarning::StepCap { steps: end.steps });
                }
                let why = format!("{} (damped least squares{gn})", end.why);
                candidates.push((cost_of(&end.theta), end.theta, end.steps, why));
            }
            Err(e) => {
                if candidates.is_empty() {
                    failure = Some(FitWarning::SolverFailed {
                        plain: why_plain.clone(),
                        line_search: why_ls.clone(),
                        damped: e.to_string(),
                    });
                }
            }
        }
    }
    if std::time::Instant::now() > deadline {
        return Err(Error::input(
            what,
            format!(
                "the least-squares fit did not finish within {} s ({OUT_OF_TIME})",
                cap.as_secs_f64()
            ),
            "check the values it starts from (fit file, vehicle.toml) against their plausible ranges",
        ));
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (th, iterations, termination) = match candidates.into_iter().next() {
        Some((_, t, i, why)) => (t, i, why),
        None => (th0.clone(), 0, "failed".to_string()),
    };
    let p = mapper.to_p(th.as_slice());
    let mut r = finish(prob, &p, bounds, iterations, termination, what)?;
    if let Some(f) = failure.or(capped) {
        r.converged = false;
        r.warnings.insert(0, f);
    }
    Ok(r)
}

/// Statistics of an estimate `p` (from any solver).
pub fn finish(
    prob: &dyn Problem,
    p: &[f64],
    bounds: &[(f64, f64)],
    iterations: u64,
    termination: String,
    what: &str,
) -> Result<FitResult> {
    let r = prob.residuals(p);
    if r.iter().any(|v| !v.is_finite()) {
        return Err(Error::input(
            what,
            "the model gives non-finite residuals at the estimate",
            "check the data range and the starting values",
        ));
    }
    let n = r.len();
    let np = p.len();
    if n <= np {
        return Err(Error::input(
            what,
            format!("{n} residuals for {np} parameters: nothing left to estimate the noise"),
            "use more data (a wider range or more runs)",
        ));
    }
    let ssr: f64 = r.iter().map(|v| v * v).sum();
    let dof = n - np;
    let s2 = ssr / dof as f64;
    let j = jacobian(prob, p);
    // Columns scaled to unit norm: the condition number then measures identifiability, not
    // the units of the parameters (N/rad next to rad).
    let scale: Vec<f64> = (0..np)
        .map(|k| {
            let s = j.column(k).norm();
            if s > 0.0 {
                s
            } else {
                1.0
            }
        })
        .collect();
    let mut js = j.clone();
    for (k, sk) in scale.iter().enumerate() {
        js.column_mut(k).scale_mut(1.0 / sk);
    }
    let jtj = js.transpose() * &js;
    let sv = jtj.clone().svd(false, false).singular_values;
    let smax = sv.max();
    let smin = sv.min();
    let zero_column = (0..np).any(|k| j.column(k).norm() == 0.0);
    let condition = if smin > 0.0 && !zero_column {
        smax / smin
    } else {
        f64::INFINITY
    };
    let mut warnings = Vec::new();
    let names = prob.names();
    let cov = if condition.is_finite() && condition < 1e12 {
        match jtj.clone().try_inverse() {
            Some(m) => {
                let mut c = m * s2;
                for a in 0..np {
                    for b in 0..np {
                        c[(a, b)] /= scale[a] * scale[b];
                    }
                }
                c
            }
            None => DMatrix::from_element(np, np, f64::NAN),
        }
    } else {
        warnings.push(FitWarning::RankDeficient { condition });
        DMatrix::from_element(np, np, f64::NAN)
    };
    if condition.is_finite() && condition > 1e8 && condition < 1e12 {
        warnings.push(FitWarning::IllConditioned { condition });
    }
    let t = t_quantile_975(dof);
    let mut estimates = Vec::new();
    for k in 0..np {
        let se = cov[(k, k)].max(0.0).sqrt();
        let (lo, hi) = bounds.get(k).copied().unwrap_or((f64::MIN, f64::MAX));
        let (tl, th) = if lo > 0.0 {
            (1e-3 * lo, 1e-3 * hi)
        } else {
            (1e-3 * (hi - lo), 1e-3 * (hi - lo))
        };
        let at_bound = (p[k] - lo).abs() <= tl || (hi - p[k]).abs() <= th;
        if at_bound {
            warnings.push(FitWarning::AtBound {
                name: names[k].clone(),
                value: p[k],
            });
        }
        // Only for magnitudes (positive bounds): an offset may well be zero.
        if lo > 0.0 && se.is_finite() && t * se > p[k].abs() {
            warnings.push(FitWarning::WideInterval {
                name: names[k].clone(),
            });
        }
        // A magnitude (positive lower bound) gets its interval on the log scale.
        let ci95 = if lo > 0.0 {
            crate::stats::log_scale_ci(p[k], t * se)
        } else {
            [p[k] - t * se, p[k] + t * se]
        };
        estimates.push(Estimate {
            name: names[k].clone(),
            value: p[k],
            std_err: se,
            ci95,
            at_bound,
            determination: (lo > 0.0).then(|| {
                crate::stats::Determination::of(&crate::stats::Interval { value: p[k], ci95 })
            }),
        });
    }
    let mut corr = vec![vec![0.0; np]; np];
    for a in 0..np {
        for c in 0..np {
            corr[a][c] = cov[(a, c)] / (cov[(a, a)] * cov[(c, c)]).sqrt();
        }
    }
    Ok(FitResult {
        estimates,
        covariance: (0..np)
            .map(|a| (0..np).map(|c| cov[(a, c)]).collect())
            .collect(),
        correlation: corr,
        n,
        dof,
        ssr,
        s2,
        condition,
        iterations,
        termination,
        warnings,
        converged: true,
    })
}

/// Variance of a scalar function g(p) by the delta method, with gradient `grad` at p.
pub fn delta_variance(cov: &[Vec<f64>], grad: &[f64]) -> f64 {
    let mut v = 0.0;
    for (a, ga) in grad.iter().enumerate() {
        for (c, gc) in grad.iter().enumerate() {
            v += ga * cov[a][c] * gc;
        }
    }
    v
}

/// A covariance for correlated residuals: the Newey–West sandwich.
pub struct Sandwich {
    /// Covariance of the parameters (n_p × n_p).
    pub covariance: DMatrix<f64>,
    /// Bartlett bandwidth L, in time steps.
    pub lag: usize,
    /// Degrees of freedom for the t quantile: independent blocks of L + 1 steps, less n_p.
    pub dof: usize,
}

/// The heteroscedasticity- and autocorrelation-consistent covariance of a least-squares
/// estimate whose residuals are correlated in time (output error):
///
/// ```text
///   Cov(p) = (JᵀJ)⁻¹ S (JᵀJ)⁻¹,   S = Σ_{|l|≤L} (1 − |l|/(L+1)) Σ_t g_t g_{t+l}ᵀ,
///   g_t = Σ_{i in step t} J_iᵀ r_i
/// ```
///
/// `group` residuals belong to one time step (2 for a_y and r interleaved). The bandwidth L
/// is chosen from the data: twice the first lag at which every component of the score g
/// has decorrelated (|ρ| below 2/√N), at most a third of the record. The noise-only
/// s²(JᵀJ)⁻¹ is the case L = 0 with uncorrelated residuals; with correlated ones it is too
/// narrow by about √(1 + 2Σρ_l). `j` is the Jacobian and `r` the residuals at the estimate.
/// Returns None when JᵀJ is singular.
pub fn sandwich(j: &DMatrix<f64>, r: &[f64], group: usize) -> Option<Sandwich> {
    let np = j.ncols();
    let group = group.max(1);
    let steps = r.len() / group;
    if steps <= np + 1 {
        return None;
    }
    // Score per time step.
    let mut g = vec![vec![0.0; np]; steps];
    for (t, gt) in g.iter_mut().enumerate() {
        for i in t * group..(t + 1) * group {
            for (k, gk) in gt.iter_mut().enumerate() {
                *gk += j[(i, k)] * r[i];
            }
        }
    }
    let gamma = |l: usize| -> DMatrix<f64> {
        let mut m = DMatrix::zeros(np, np);
        for t in 0..steps - l {
            for a in 0..np {
                for b in 0..np {
                    m[(a, b)] += g[t][a] * g[t + l][b];
                }
            }
        }
        m
    };
    let g0 = gamma(0);
    let limit = 2.0 / (steps as f64).sqrt();
    let max_lag = steps / 3;
    let mut decorrelated = max_lag;
    for l in 1..=max_lag {
        let gl = gamma(l);
        if (0..np).all(|a| g0[(a, a)] <= 0.0 || (gl[(a, a)] / g0[(a, a)]).abs() < limit) {
            decorrelated = l;
            break;
        }
    }
    let lag = (2 * decorrelated).min(max_lag);
    let mut s = g0;
    for l in 1..=lag {
        let w = 1.0 - l as f64 / (lag as f64 + 1.0);
        let gl = gamma(l);
        s += (&gl + gl.transpose()) * w;
    }
    let scale = r.len() as f64 / (r.len() - np) as f64;
    let inv = (j.transpose() * j).try_inverse()?;
    let covariance = &inv * s * &inv * scale;
    let dof = (steps / (lag + 1)).saturating_sub(np).max(1);
    Some(Sandwich {
        covariance,
        lag,
        dof,
    })
}
