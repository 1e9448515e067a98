//! Brush-model parameters from measured tyre characteristics.
//!
//! Residual generator: the brush model ([`crate::model::brush`]) at each measured point,
//!
//! ```text
//!   r_i = (F_i − F_brush(slip_i, Fz_i; c_p, μ[, s])) / σ_F,   (and (Mz_i − Mz_brush)/σ_M)
//! ```
//!
//! with pure side slip (slip = α [rad], F = Fy) and/or pure longitudinal slip (slip = κ, F =
//! Fx). σ_F and σ_M are each channel's residual RMS (two-stage, as in the cornering fit). The
//! contact-length scale s enters the forces only through c_p s², so it is identifiable only
//! with a measured aligning moment (the pneumatic trail a/3 fixes a); without one a fit of
//! s is flagged as non-identifiable.

use crate::error::{Error, Result};
use crate::ident::lsq::{self, FitResult, Problem};
use crate::model::brush::forces;
use crate::model::brush::BrushParams;
use serde::Serialize;

/// Which slip a measured curve sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Sweep {
    /// Pure side slip: slip = α [rad], force = Fy.
    Lateral,
    /// Pure longitudinal slip: slip = κ, force = Fx.
    Longitudinal,
}

/// One measured point.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TyrePoint {
    /// Sweep.
    pub sweep: Sweep,
    /// α [rad] or κ [-].
    pub slip: f64,
    /// Fy or Fx [N].
    pub force: f64,
    /// Load [N].
    pub fz: f64,
    /// Aligning moment [N m], when measured (lateral sweeps).
    pub mz: Option<f64>,
}

/// The brush-fit problem.
pub struct BrushFit {
    /// Points.
    pub points: Vec<TyrePoint>,
    /// Fixed parameters (r_f, c_z; c_p, μ, scale as starting values).
    pub base: BrushParams,
    /// Fit the contact-length scale too.
    pub fit_scale: bool,
    /// Noise levels of force and moment residuals.
    pub sigma: (f64, f64),
}

impl BrushFit {
    fn params(&self, p: &[f64]) -> BrushParams {
        BrushParams {
            c_p: p[0],
            mu: p[1],
            contact_scale: if self.fit_scale {
                p[2]
            } else {
                self.base.contact_scale
            },
            ..self.base
        }
    }

    /// Model (force, moment) at a point.
    pub fn model(&self, p: &[f64], pt: &TyrePoint) -> (f64, f64) {
        let bp = self.params(p);
        let (k, a) = match pt.sweep {
            Sweep::Lateral => (0.0, pt.slip),
            Sweep::Longitudinal => (pt.slip, 0.0),
        };
        match forces(k, a, pt.fz, &bp) {
            Ok(f) => match pt.sweep {
                Sweep::Lateral => (f.fy, f.mz),
                Sweep::Longitudinal => (f.fx, 0.0),
            },
            Err(_) => (f64::NAN, f64::NAN),
        }
    }
}

impl Problem for BrushFit {
    fn names(&self) -> Vec<String> {
        let mut v = vec!["c_p".to_string(), "mu".to_string()];
        if self.fit_scale {
            v.push("contact_scale".into());
        }
        v
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let mut r = Vec::new();
        for pt in &self.points {
            let (f, m) = self.model(p, pt);
            r.push((pt.force - f) / self.sigma.0);
            if let Some(mz) = pt.mz {
                r.push((mz - m) / self.sigma.1);
            }
        }
        r
    }
}

/// Result of a brush fit.
#[derive(Clone, Debug, Serialize)]
pub struct BrushFitResult {
    /// Fitted parameters (with the fixed ones).
    pub params: BrushParams,
    /// Statistics.
    pub fit: FitResult,
    /// R² of the forces.
    pub r2_force: f64,
    /// RMS force residual [N].
    pub rms_force: f64,
    /// Points.
    pub n_points: usize,
}

/// Fits c_p, μ (and the contact scale) to the points; `what` names the data in errors.
pub fn fit(
    points: Vec<TyrePoint>,
    base: BrushParams,
    fit_scale: bool,
    what: &str,
) -> Result<BrushFitResult> {
    if points.len() < 4 {
        return Err(Error::input(
            what,
            format!("{} points: too few for a tyre fit", points.len()),
            "give a slip sweep of at least a few points",
        ));
    }
    if let Some(p) = points
        .iter()
        .find(|p| !(p.slip.is_finite() && p.force.is_finite() && p.fz.is_finite() && p.fz > 0.0))
    {
        return Err(Error::input(
            what,
            format!("bad point: slip {}, force {}, Fz {}", p.slip, p.force, p.fz),
            "every row needs a finite slip, a finite force and a positive Fz",
        ));
    }
    let fscale = points
        .iter()
        .map(|p| p.force.abs())
        .fold(0.0, f64::max)
        .max(1.0);
    let mscale = points
        .iter()
        .filter_map(|p| p.mz.map(f64::abs))
        .fold(0.0, f64::max)
        .max(1e-3);
    let mut prob = BrushFit {
        points,
        base,
        fit_scale,
        sigma: (fscale * 1e-3, mscale * 1e-3),
    };
    let mut p0 = vec![base.c_p, base.mu];
    let mut bounds = vec![(1e4, 1e9), (0.05, 5.0)];
    if fit_scale {
        p0.push(base.contact_scale);
        bounds.push((0.2, 5.0));
    }
    let first = lsq::solve(&prob, &p0, &bounds, what)?;
    // Second stage: each channel's weight from its own residual RMS.
    let pv = first.values();
    let (mut sf, mut sm, mut nf, mut nm) = (0.0, 0.0, 0.0, 0.0);
    for pt in &prob.points {
        let (f, m) = prob.model(&pv, pt);
        sf += (pt.force - f).powi(2);
        nf += 1.0;
        if let Some(mz) = pt.mz {
            sm += (mz - m).powi(2);
            nm += 1.0;
        }
    }
    let floor = |s: f64, n: f64, scale: f64| (s / n.max(1.0)).sqrt().max(scale * 1e-9);
    prob.sigma = (floor(sf, nf, fscale), floor(sm, nm, mscale));
    let res = lsq::solve(&prob, &pv, &bounds, what)?;
    let pv = res.values();
    let obs: Vec<f64> = prob.points.iter().map(|p| p.force).collect();
    let pred: Vec<f64> = prob.points.iter().map(|p| prob.model(&pv, p).0).collect();
    let m = obs.iter().sum::<f64>() / obs.len() as f64;
    let ss_tot: f64 = obs.iter().map(|v| (v - m).powi(2)).sum();
    let ss_res: f64 = obs.iter().zip(&pred).map(|(o, p)| (o - p).powi(2)).sum();
    Ok(BrushFitResult {
        params: prob.params(&pv),
        r2_force: 1.0 - ss_res / ss_tot,
        rms_force: (ss_res / obs.len() as f64).sqrt(),
        n_points: obs.len(),
        fit: res,
    })
}
