//! Part 3 of the study: the brush tyre model (items 3a-3d) and the brush fit to measured
//! curves.
//!
//! Everything quoted about the model at the study load (item 3c's 4000 N by default) is
//! evaluated from the parameters of brush.toml: the contact half-length, the slip stiffness
//! 2·c_p·a², θ, the slips of full sliding, the initial pneumatic trail a/3, the locked-wheel
//! forces and the 90° combined-slip values.

use super::{InputFile, Warning};
use crate::error::{Error, Result};
use crate::ident::tyre::{self as tfit, BrushFitResult, TyrePoint};
use crate::io::fitfile::{BrushSection, EstimateSection, Section};
use crate::model::brush::{self, BrushParams, Forces};
use serde::Serialize;

/// Options of part 3.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TyreOptions {
    /// Load of the pure- and combined-slip characteristics [N].
    pub fz: f64,
    /// Side-slip angle of the locked-wheel example [deg].
    pub lock_alpha_deg: f64,
    /// Longitudinal slip of the 90° example [-].
    pub kappa_at_90: f64,
}

impl Default for TyreOptions {
    fn default() -> Self {
        TyreOptions {
            fz: 4000.0,
            lock_alpha_deg: 5.0,
            kappa_at_90: 0.5,
        }
    }
}

/// One row of the contact-length table (item 3a).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ContactRow {
    /// Load [N].
    pub fz: f64,
    /// Contact half-length a [m].
    pub a_m: f64,
    /// Slip stiffness 2·c_p·a² [N/rad].
    pub slip_stiffness: f64,
    /// θ = 2 c_p a² / (3 μ Fz) [-].
    pub theta: f64,
}

/// The contact-length table from 0 to `fz_max` in steps of `step` [N].
pub fn contact_table(p: &BrushParams, fz_max: f64, step: f64) -> Result<Vec<ContactRow>> {
    if !(fz_max > 0.0 && step > 0.0 && fz_max.is_finite() && step.is_finite()) {
        return Err(Error::input(
            "--fz-max/--step",
            "must be positive",
            "e.g. --fz-max 10000 --step 1000",
        ));
    }
    let n = (fz_max / step).floor() as usize;
    if n > 1_000_000 {
        return Err(Error::input(
            "--fz-max/--step",
            format!("{n} rows (at most 1e6)"),
            "use a larger --step",
        ));
    }
    Ok((0..=n)
        .map(|i| {
            let fz = i as f64 * step;
            ContactRow {
                fz,
                a_m: brush::contact_half_length(fz, p),
                slip_stiffness: brush::slip_stiffness(fz, p),
                theta: brush::theta(fz, p),
            }
        })
        .collect())
}

/// One evaluation of the brush model.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct BrushPoint {
    /// κ [-].
    pub kappa: f64,
    /// α [deg].
    pub alpha_deg: f64,
    /// Fz [N].
    pub fz: f64,
    /// Fx [N].
    pub fx: f64,
    /// Fy [N].
    pub fy: f64,
    /// Mz [N m].
    pub mz: f64,
}

/// The brush model over every combination of the lists (item 3b).
pub fn brush_table(
    p: &BrushParams,
    kappas: &[f64],
    alphas_deg: &[f64],
    fzs: &[f64],
) -> Result<Vec<BrushPoint>> {
    let total = kappas.len() * alphas_deg.len() * fzs.len();
    if total > 1_000_000 {
        return Err(Error::input(
            "--kappa/--alpha/--fz",
            format!("{total} points (at most 1e6)"),
            "use coarser ranges",
        ));
    }
    let mut rows = Vec::with_capacity(total);
    for &fz in fzs {
        let at = brush::AtLoad::new(fz, p);
        for &a in alphas_deg {
            for &k in kappas {
                let r = if fz < 0.0 {
                    brush::forces(k, a.to_radians(), fz, p)
                } else {
                    at.forces(k, a.to_radians())
                }
                .map_err(|e| {
                    Error::input(
                        "--kappa/--alpha/--fz",
                        e.to_string(),
                        "use κ ≥ −1, |α| ≤ 90°, Fz ≥ 0",
                    )
                })?;
                rows.push(BrushPoint {
                    kappa: k,
                    alpha_deg: a,
                    fz,
                    fx: r.fx,
                    fy: r.fy,
                    mz: r.mz,
                });
            }
        }
    }
    Ok(rows)
}

/// Items 3a-3d at the study load.
#[derive(Clone, Debug, Serialize)]
pub struct TyreStudy {
    /// The parameters of brush.toml.
    pub params: BrushParams,
    /// The options.
    pub options: TyreOptions,
    /// Tyre deflection ρ = Fz/c_z at the study load [m].
    pub rho_m: f64,
    /// Contact half-length a [m].
    pub a_m: f64,
    /// Slip stiffness 2·c_p·a² [N/rad].
    pub slip_stiffness: f64,
    /// θ [-].
    pub theta: f64,
    /// Side-slip angle of full sliding, atan(1/θ) [deg].
    pub alpha_full_sliding_deg: f64,
    /// Longitudinal slip of full sliding in braking, −1/(1 + θ) [-].
    pub kappa_full_sliding_braking: f64,
    /// Initial pneumatic trail a/3 [m].
    pub initial_trail_m: f64,
    /// Forces at wheel lock (κ = −1) and the lock example's α.
    pub lock: Forces,
    /// Forces at α = 90° and the example's κ.
    pub at_90_deg: Forces,
    /// μ·Fz at the study load [N].
    pub mu_fz: f64,
}

/// Items 3a-3d.
pub fn study(p: &BrushParams, o: TyreOptions) -> Result<TyreStudy> {
    let fz = o.fz;
    let th = brush::theta(fz, p);
    let a = brush::contact_half_length(fz, p);
    let internal = |e: brush::BrushError| Error::Internal(e.to_string());
    Ok(TyreStudy {
        params: *p,
        options: o,
        rho_m: fz / p.c_z,
        a_m: a,
        slip_stiffness: brush::slip_stiffness(fz, p),
        theta: th,
        alpha_full_sliding_deg: (1.0 / th).atan().to_degrees(),
        kappa_full_sliding_braking: -1.0 / (1.0 + th),
        initial_trail_m: a / 3.0,
        lock: brush::forces(-1.0, o.lock_alpha_deg.to_radians(), fz, p).map_err(internal)?,
        at_90_deg: brush::forces(o.kappa_at_90, 90f64.to_radians(), fz, p).map_err(internal)?,
        mu_fz: p.mu * fz,
    })
}

/// The brush fit to measured curves.
#[derive(Clone, Debug, Serialize)]
pub struct TyreFitStudy {
    /// The input files.
    pub inputs: Vec<InputFile>,
    /// The fit.
    pub fit: BrushFitResult,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

impl TyreFitStudy {
    /// The `[brush]` section of fits/tyre.toml.
    pub fn section(&self) -> Section {
        let r = &self.fit;
        Section::Brush(BrushSection {
            model: "brush".into(),
            params: r.params,
            estimates: r
                .fit
                .estimates
                .iter()
                .map(|e| EstimateSection {
                    name: e.name.clone(),
                    value: crate::stats::Interval {
                        value: e.value,
                        ci95: e.ci95,
                    },
                    at_bound: e.at_bound,
                })
                .collect(),
            r2: r.r2_force,
            rms_force_n: r.rms_force,
            points: r.n_points,
            dof: r.fit.dof,
            warnings: r.fit.warnings.clone(),
        })
    }
}

/// Fits c_p and μ (and the contact scale) of the brush model to measured points.
pub fn fit(
    points: Vec<TyrePoint>,
    base: BrushParams,
    fit_scale: bool,
    inputs: Vec<InputFile>,
) -> Result<TyreFitStudy> {
    if points.is_empty() {
        return Err(Error::Usage(
            "no curve given — use --lateral FILE and/or --longitudinal FILE".into(),
        ));
    }
    let what = inputs
        .iter()
        .map(|i| i.name.clone())
        .collect::<Vec<_>>()
        .join(", ");
    let fit = tfit::fit(points, base, fit_scale, &what)?;
    Ok(TyreFitStudy {
        inputs,
        warnings: fit.fit.warnings.clone(),
        fit,
    })
}
