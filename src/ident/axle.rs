//! Axle characteristics from the steady-state circular test (beyond the exercise).
//!
//! Every run gives, from its means, the axle lateral forces and slip angles at its own
//! level of a_y (small angles, the linear model's kinematics):
//!
//! ```text
//!   Fy1 = m a_y b/l,   Fy2 = m a_y a/l
//!   α1 = δ − β − a r/u,   α2 = −β + b r/u,   δ = (δ_s − offset_δs)/i_s,   β ← β − offset_β
//! ```
//!
//! with the sensor offsets the free-intercept cornering fit estimated. Each axle's Fy(α) is
//! fitted over every run with either characteristic of [`crate::model::axle`] (Magic
//! Formula: B, C, D, E; brush axle: c_p, μ with the contact length from the axle load), by
//! argmin ([`crate::ident::lsq`]) on residuals in kN, with a free force offset F0 per axle:
//! an accelerometer bias b_ay shifts every run's force by m·b_ay·b/l (front) and m·b_ay·a/l
//! (rear), which would otherwise bend the characteristic at its small forces, where the
//! tangent is read. The model of each axle is chosen by
//! Akaike's criterion AIC = n ln(SSR/n) + 2 k (k parameters); the tangent's default interval
//! is the wider of the delta-method one and a jackknife over the runs. The extra parameters of the
//! Magic Formula must buy their keep; a straight line C·α (+ F0) competes too, so that runs
//! without curvature return the linear stiffness. Each characteristic's tangent at α = 0 is
//! reported with its interval by the delta method, but the small-signal cornering stiffness
//! is estimated without a tyre family by [`crate::ident::small_signal`]: a brush fit's tangent
//! is biased high on smooth tyres.

use crate::error::{Error, Result};
use crate::ident::cornering::RunMean;
use crate::ident::lsq::{self, FitResult, Problem};
use crate::ident::warning::FitWarning;
use crate::ident::Uncertain;
use crate::model::axle::AxleCurve;
use crate::model::brush::BrushParams;
use serde::Serialize;

/// Runs must reach at least this |a_y| for a characteristic to be fitted [m/s²].
pub const MIN_AY: f64 = 2.0;
/// Largest axle slip angle accepted [rad] (15°).
pub const MAX_ALPHA: f64 = crate::units::deg_to_rad(15.0);
/// Saturation counts as visible when the secant stiffness at the highest run falls below
/// this share of the tangent.
pub const SATURATION_SHARE: f64 = 0.9;

/// One axle point of one run.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct AxlePoint {
    /// Run.
    pub run: usize,
    /// |a_y| of the run [m/s²], signed with the turn.
    pub ay: f64,
    /// Slip angle [rad].
    pub alpha: f64,
    /// Lateral force [N].
    pub force: f64,
}

/// Which characteristic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveKind {
    /// B, C, D, E.
    MagicFormula,
    /// c_p, μ.
    Brush,
    /// A straight line C·α: chosen when the runs show no curvature worth the others'
    /// parameters.
    Linear,
}

struct CurveProblem<'a> {
    pts: &'a [AxlePoint],
    kind: CurveKind,
    tyre: BrushParams,
    fz_tyre: f64,
}

impl CurveProblem<'_> {
    fn curve(&self, p: &[f64]) -> AxleCurve {
        match self.kind {
            CurveKind::MagicFormula => AxleCurve::MagicFormula {
                b: p[0],
                c: p[1],
                d: p[2],
                e: p[3],
            },
            CurveKind::Brush => AxleCurve::Brush {
                tyre: BrushParams {
                    c_p: p[0],
                    mu: p[1],
                    ..self.tyre
                },
                fz_tyre: self.fz_tyre,
            },
            CurveKind::Linear => AxleCurve::Linear { c: p[0] },
        }
    }
}

impl Problem for CurveProblem<'_> {
    fn names(&self) -> Vec<String> {
        match self.kind {
            CurveKind::MagicFormula => ["B", "C", "D", "E", "F0"].map(String::from).to_vec(),
            CurveKind::Brush => ["c_p", "mu", "F0"].map(String::from).to_vec(),
            CurveKind::Linear => ["C", "F0"].map(String::from).to_vec(),
        }
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let c = self.curve(p);
        let f0 = p[p.len() - 1];
        self.pts
            .iter()
            .map(|q| (q.force - f0 - c.force(q.alpha)) / 1000.0)
            .collect()
    }
}

/// One characteristic fitted to one axle.
#[derive(Clone, Debug, Serialize)]
pub struct CurveFit {
    /// Which.
    pub kind: CurveKind,
    /// The fitted curve.
    pub curve: AxleCurve,
    /// The fit.
    pub fit: FitResult,
    /// Akaike's criterion.
    pub aic: f64,
    /// R² of the forces.
    pub r2: f64,
    /// RMS force residual [N].
    pub rms_n: f64,
    /// Small-signal stiffness with its intervals [N/rad]: noise-only by the delta method,
    /// and for the chosen curve a jackknife over the runs.
    pub tangent: Uncertain,
    /// The bounds of the fit (for the jackknife refits).
    #[serde(skip)]
    pub bounds: Vec<(f64, f64)>,
}

/// Both characteristics of one axle and the chosen one.
#[derive(Clone, Debug, Serialize)]
pub struct AxleFit {
    /// "front" or "rear".
    pub axle: String,
    /// The points.
    pub points: Vec<AxlePoint>,
    /// Magic Formula (None: it could not be fitted; the reason is in `warnings`).
    pub magic_formula: Option<CurveFit>,
    /// Brush axle (None: it could not be fitted).
    pub brush: Option<CurveFit>,
    /// The straight line.
    pub linear: Option<CurveFit>,
    /// Why a characteristic could not be fitted.
    pub warnings: Vec<FitWarning>,
    /// The one with the smaller AIC.
    pub chosen: CurveKind,
    /// Secant stiffness at the run of largest |α| [N/rad].
    pub secant_at_max: f64,
    /// True when the secant there is below [`SATURATION_SHARE`] of the tangent.
    pub saturation_visible: bool,
}

impl AxleFit {
    /// The chosen fit.
    pub fn best(&self) -> &CurveFit {
        let pick = match self.chosen {
            CurveKind::MagicFormula => self.magic_formula.as_ref(),
            CurveKind::Brush => self.brush.as_ref(),
            CurveKind::Linear => self.linear.as_ref(),
        };
        pick.or(self.linear.as_ref())
            .or(self.magic_formula.as_ref())
            .or(self.brush.as_ref())
            .expect("an axle fit holds at least one characteristic")
    }

    /// The AIC of a characteristic (infinite when it could not be fitted).
    pub fn aic(&self, kind: CurveKind) -> f64 {
        match kind {
            CurveKind::MagicFormula => self.magic_formula.as_ref(),
            CurveKind::Brush => self.brush.as_ref(),
            CurveKind::Linear => self.linear.as_ref(),
        }
        .map_or(f64::INFINITY, |c| c.aic)
    }
}

/// The axle points of the runs (with the cornering fit's sensor offsets removed).
pub fn points(
    runs: &[RunMean],
    m: f64,
    a: f64,
    b: f64,
    is: f64,
    offsets: (f64, f64),
) -> [Vec<AxlePoint>; 2] {
    let l = a + b;
    let mut front = Vec::new();
    let mut rear = Vec::new();
    for q in runs {
        let delta = (q.delta_s - offsets.0) / is;
        let beta = q.beta - offsets.1;
        let u = q.vx.max(0.5);
        front.push(AxlePoint {
            run: q.run,
            ay: q.ay,
            alpha: delta - beta - a * q.r / u,
            force: m * q.ay * b / l,
        });
        rear.push(AxlePoint {
            run: q.run,
            ay: q.ay,
            alpha: -beta + b * q.r / u,
            force: m * q.ay * a / l,
        });
    }
    [front, rear]
}

fn fit_curve(
    pts: &[AxlePoint],
    kind: CurveKind,
    tyre: BrushParams,
    fz_tyre: f64,
    what: &str,
) -> Result<CurveFit> {
    let prob = CurveProblem {
        pts,
        kind,
        tyre,
        fz_tyre,
    };
    let fmax = pts.iter().map(|p| p.force.abs()).fold(0.0, f64::max);
    // Initial slope from the small-α half of the points.
    let mut small: Vec<&AxlePoint> = pts.iter().collect();
    small.sort_by(|x, y| x.alpha.abs().total_cmp(&y.alpha.abs()));
    let half = &small[..small.len().div_ceil(2)];
    let c0 = half.iter().map(|p| p.force * p.alpha).sum::<f64>()
        / half
            .iter()
            .map(|p| p.alpha * p.alpha)
            .sum::<f64>()
            .max(1e-12);
    let (p0, bounds) = match kind {
        CurveKind::MagicFormula => {
            let (c, d) = (1.3, 1.2 * fmax);
            (
                vec![(c0 / (c * d)).clamp(1.0, 90.0), c, d, 0.0, 0.0],
                vec![
                    (0.5, 100.0),
                    (1.0, 2.5),
                    (0.5 * fmax, 5.0 * fmax),
                    (-10.0, 0.95),
                    (-0.05 * fmax, 0.05 * fmax),
                ],
            )
        }
        CurveKind::Brush => {
            let a = crate::model::brush::contact_half_length(fz_tyre, &tyre);
            let cp = (c0 / 2.0 / (2.0 * a * a)).clamp(1e5, 1e8);
            (
                vec![cp, (fmax / (2.0 * fz_tyre)).clamp(0.3, 2.9) * 1.05, 0.0],
                vec![(1e5, 1e8), (0.2, 3.0), (-0.05 * fmax, 0.05 * fmax)],
            )
        }
        CurveKind::Linear => (
            vec![c0.clamp(2e3, 5e6), 0.0],
            vec![(1e3, 1e7), (-0.05 * fmax, 0.05 * fmax)],
        ),
    };
    // The Magic Formula has local minima: a few starts of shape and curvature, the best kept.
    let starts: Vec<Vec<f64>> = match kind {
        CurveKind::MagicFormula => [(1.3, 0.0), (1.6, -1.0), (1.2, -3.0), (2.0, 0.5)]
            .iter()
            .map(|&(c, e)| {
                let d = 1.2 * fmax;
                vec![(c0 / (c * d)).clamp(1.0, 90.0), c, d, e, 0.0]
            })
            .collect(),
        _ => vec![p0.clone()],
    };
    let mut fit: Option<FitResult> = None;
    for st in starts {
        if let Ok(f) = lsq::solve(&prob, &st, &bounds, what) {
            if f.converged && fit.as_ref().is_none_or(|b| f.ssr < b.ssr) {
                fit = Some(f);
            }
        }
    }
    let fit = match fit {
        Some(f) => f,
        None => lsq::solve(&prob, &p0, &bounds, what)?,
    };
    if !fit.converged {
        return Err(Error::input(
            what,
            format!(
                "the {kind:?} axle characteristic cannot be fitted: {}",
                fit.warnings
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
            "check the steady-state runs (a_y range, slip angles)",
        ));
    }
    let p = fit.values();
    let curve = prob.curve(&p);
    let n = pts.len() as f64;
    let f0 = p[p.len() - 1];
    let ssr: f64 = pts
        .iter()
        .map(|q| (q.force - f0 - curve.force(q.alpha)).powi(2))
        .sum();
    let mean = pts.iter().map(|q| q.force).sum::<f64>() / n;
    let sst: f64 = pts.iter().map(|q| (q.force - mean).powi(2)).sum();
    let aic = n * (ssr / n).max(1e-300).ln() + 2.0 * p.len() as f64;
    // Tangent and its standard error by the delta method.
    let grad: Vec<f64> = match kind {
        CurveKind::MagicFormula => vec![p[1] * p[2], p[0] * p[2], p[0] * p[1], 0.0, 0.0],
        CurveKind::Brush => {
            let a = crate::model::brush::contact_half_length(fz_tyre, &tyre);
            vec![4.0 * a * a, 0.0, 0.0]
        }
        CurveKind::Linear => vec![1.0, 0.0],
    };
    let se = lsq::delta_variance(&fit.covariance, &grad).max(0.0).sqrt();
    let tangent = Uncertain::new("tangent", curve.tangent(), se, fit.dof, &[], 0.0).positive();
    Ok(CurveFit {
        bounds: bounds.clone(),
        kind,
        curve,
        aic,
        r2: 1.0 - ssr / sst,
        rms_n: (ssr / n).sqrt(),
        tangent,
        fit,
    })
}

/// The tangents of the chosen curve with each run left out in turn, refitted from the full
/// fit's values (the converged refits only).
fn jackknife_tangents(
    p: &[AxlePoint],
    chosen: CurveKind,
    tyre: BrushParams,
    fz: f64,
    best: &CurveFit,
    what: &str,
) -> Vec<f64> {
    // Jackknife over the runs for the chosen curve: each run left out, refitted from the
    // full fit's values.
    let start = best.fit.values();
    let mut jack = Vec::new();
    for k in 0..p.len() {
        let sub: Vec<AxlePoint> = p
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, q)| *q)
            .collect();
        let prob = CurveProblem {
            pts: &sub,
            kind: chosen,
            tyre,
            fz_tyre: fz,
        };
        if let Ok(f) = lsq::solve(&prob, &start, &best.bounds, what) {
            if f.converged {
                jack.push(prob.curve(&f.values()).tangent());
            }
        }
    }
    jack
}

/// Fits both characteristics to both axles. `axle_load` is the static load of each axle
/// [N]; `tyre` gives r_f and c_z (and starting values) of the brush axle.
pub fn fit(
    pts: [Vec<AxlePoint>; 2],
    axle_load: [f64; 2],
    tyre: BrushParams,
    what: &str,
) -> Result<[AxleFit; 2]> {
    let top = pts[0].iter().map(|p| p.ay.abs()).fold(0.0, f64::max);
    if top < MIN_AY {
        return Err(Error::input(
            what,
            format!(
                "every run lies below {MIN_AY} m/s² (highest {top:.2}): the axle characteristics need runs towards the limit"
            ),
            "add steady-state runs at higher lateral acceleration",
        ));
    }
    if let Some(q) = pts.iter().flatten().find(|q| q.alpha.abs() > MAX_ALPHA) {
        return Err(Error::input(
            what,
            format!(
                "run {} has an axle slip angle of {:.1}°, beyond {:.0}°: not a steady-state run of this model",
                q.run,
                q.alpha.to_degrees(),
                MAX_ALPHA.to_degrees()
            ),
            "check the run indices and the β and δ_s channels",
        ));
    }
    let mut out = Vec::new();
    for (i, p) in pts.into_iter().enumerate() {
        let fz = axle_load[i] / 2.0;
        let mut warnings = Vec::new();
        let mut ok = |r: Result<CurveFit>, name: &str| match r {
            Ok(c) => Some(c),
            Err(e) => {
                warnings.push(FitWarning::CurveNotFitted {
                    axle: ["front", "rear"][i].into(),
                    curve: name.into(),
                    error: e.to_string(),
                });
                None
            }
        };
        let mf = ok(
            fit_curve(&p, CurveKind::MagicFormula, tyre, fz, what),
            "Magic Formula",
        );
        let br = ok(
            fit_curve(&p, CurveKind::Brush, tyre, fz, what),
            "brush axle",
        );
        let li = ok(
            fit_curve(&p, CurveKind::Linear, tyre, fz, what),
            "straight line",
        );
        let aic = |c: &Option<CurveFit>| c.as_ref().map_or(f64::INFINITY, |c| c.aic);
        let chosen = match (&mf, &br) {
            _ if li.is_some() && aic(&li) <= aic(&mf).min(aic(&br)) => CurveKind::Linear,
            (None, None) => {
                return Err(Error::input(
                    what,
                    format!(
                        "no axle characteristic can be fitted to the {} axle: {}",
                        ["front", "rear"][i],
                        warnings
                            .iter()
                            .map(ToString::to_string)
                            .collect::<Vec<_>>()
                            .join("; ")
                    ),
                    "check the steady-state runs (a_y range, slip angles)",
                ))
            }
            _ if aic(&mf) <= aic(&br) => CurveKind::MagicFormula,
            _ => CurveKind::Brush,
        };
        let far = p
            .iter()
            .max_by(|x, y| x.alpha.abs().total_cmp(&y.alpha.abs()))
            .copied()
            .unwrap_or(AxlePoint {
                run: 0,
                ay: 0.0,
                alpha: 1.0,
                force: 0.0,
            });
        let (mut mf, mut br, mut li) = (mf, br, li);
        let best = match chosen {
            CurveKind::MagicFormula => mf.as_mut(),
            CurveKind::Brush => br.as_mut(),
            CurveKind::Linear => li.as_mut(),
        }
        .ok_or_else(|| Error::Internal("axle fit".into()))?;
        let jack = jackknife_tangents(&p, chosen, tyre, fz, best, what);
        let noise_sd = {
            let t = &best.tangent;
            // The noise interval is on the log scale: t·s/x = ln(high/x).
            let half = t.value * (t.noise.ci95[1] / t.value).ln();
            half / crate::stats::t_quantile_975(best.fit.dof.max(1))
        };
        best.tangent = Uncertain::new(
            "tangent",
            best.curve.tangent(),
            noise_sd,
            best.fit.dof,
            &jack,
            0.0,
        )
        .positive();
        let best = &*best;
        let secant = far.force / far.alpha;
        out.push(AxleFit {
            axle: ["front", "rear"][i].into(),
            saturation_visible: secant < SATURATION_SHARE * best.tangent.value,
            secant_at_max: secant,
            points: p,
            magic_formula: mf,
            brush: br,
            linear: li,
            warnings,
            chosen,
        });
    }
    let rear = out
        .pop()
        .ok_or_else(|| Error::Internal("axle fit".into()))?;
    let front = out
        .pop()
        .ok_or_else(|| Error::Internal("axle fit".into()))?;
    Ok([front, rear])
}
