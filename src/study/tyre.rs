//! Part 3 of the study: the brush tyre model (items 3a-3d) and the brush fit to measured
//! curves.
//!
//! Everything quoted about the model at the study load (item 3c's 4000 N by default) is
//! evaluated from the parameters of brush.toml: the contact half-length, the slip stiffness
//! 2·c_p·a², θ, the slips of full sliding, the initial pneumatic trail a/3, the locked-wheel
//! forces and the 90° combined-slip values.

use super::{Folder, InputFile, Warning};
use crate::error::{Error, Result};
use crate::ident::tyre::{self as tfit, BrushFitResult, Sweep, TyrePoint};
use crate::io::fitfile::{self, BrushSection, EstimateSection, Section};
use crate::io::tyre_curve;
use crate::model::brush::{self, BrushParams, Forces};
use crate::plausible;
use serde::Serialize;
use std::path::{Path, PathBuf};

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
    plausible::WHEEL_LOAD_MAX.check_option("--fz-max", fz_max)?;
    plausible::WHEEL_LOAD_MAX.check_option("--step", step)?;
    let n = plausible::work_size("--fz-max/--step", fz_max, step)? - 1;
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

/// `vdyn tyre contact-length`: the table and the curve of figure 3a.
#[derive(Clone, Debug)]
pub struct ContactLength {
    /// The table from 0 to the largest load.
    pub rows: Vec<ContactRow>,
    /// The curve of figure 3a.
    pub curve: ContactCurve,
}

/// The contact-length table from 0 to `fz_max` in steps of `step` [N], and figure 3a's curve.
pub fn contact_length(p: &BrushParams, fz_max: f64, step: f64) -> Result<ContactLength> {
    Ok(ContactLength {
        rows: contact_table(p, fz_max, step)?,
        curve: contact_curve(p),
    })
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
    for (opt, range, values) in [
        // α's range, ±90°, is the brush model's own check (below).
        ("--kappa", &plausible::SLIP_RATIO, kappas),
        ("--fz", &plausible::WHEEL_LOAD, fzs),
    ] {
        for &v in values {
            range.check_option(opt, v)?;
        }
    }
    let total = kappas
        .len()
        .saturating_mul(alphas_deg.len())
        .saturating_mul(fzs.len());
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
                if ![r.fx, r.fy, r.mz].iter().all(|v| v.is_finite()) {
                    return Err(Error::input(
                        "--kappa/--alpha/--fz",
                        format!("the brush model gives no finite force at κ = {k}, α = {a}°, Fz = {fz} N"),
                        "use κ ≥ −1, |α| ≤ 90°, Fz ≥ 0 within the plausible ranges",
                    ));
                }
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
    /// The series of the figures of 3a, 3c and 3d (not in the JSON: the model on fixed
    /// grids, reproducible from `params`).
    #[serde(skip)]
    pub curves: TyreCurves,
}

/// Loads of the pure-slip figures (3c) [N].
pub const PURE_SLIP_LOADS: [f64; 3] = [2000.0, 4000.0, 6000.0];
/// Side-slip angles of the combined-slip figures (3d) [deg].
pub const COMBINED_ALPHAS_DEG: [f64; 4] = [0.0, 5.0, 20.0, 90.0];
/// Load of the combined-slip figures (3d) [N].
pub const COMBINED_FZ: f64 = 4000.0;

/// Contact half-length against load (figure 3a).
#[derive(Clone, Debug, Default)]
pub struct ContactCurve {
    /// Loads, 0-10 kN in 50 N steps [N].
    pub fz: Vec<f64>,
    /// Contact half-length a [m].
    pub a_m: Vec<f64>,
}

/// The pure-slip characteristics at one load (figures 3c): Fx(κ) at α = 0 and Fy(α),
/// Mz(α) at κ = 0.
#[derive(Clone, Debug, Default)]
pub struct PureSlip {
    /// Load [N].
    pub fz: f64,
    /// κ from −1 to 1 [-].
    pub kappa: Vec<f64>,
    /// Fx(κ) [N].
    pub fx: Vec<f64>,
    /// α from −30° to 30° [deg].
    pub alpha_deg: Vec<f64>,
    /// Fy(α) [N].
    pub fy: Vec<f64>,
    /// Mz(α) [N m].
    pub mz: Vec<f64>,
}

/// The forces over κ from −1 to 1 at one side-slip angle (figures 3d).
#[derive(Clone, Debug, Default)]
pub struct CombinedSlip {
    /// Side-slip angle [deg].
    pub alpha_deg: f64,
    /// Fx(κ) [N].
    pub fx: Vec<f64>,
    /// Fy(κ) [N].
    pub fy: Vec<f64>,
    /// Mz(κ) [N m].
    pub mz: Vec<f64>,
}

/// The series of the part 3 figures, by figure.
#[derive(Clone, Debug, Default)]
pub struct TyreCurves {
    /// Figure 3a.1.
    pub contact_length: ContactCurve,
    /// Figures 3c.1-3: one entry per load of [`PURE_SLIP_LOADS`].
    pub pure_slip: Vec<PureSlip>,
    /// Load of figures 3d [N].
    pub combined_fz: f64,
    /// κ of figures 3d, −1 to 1 [-].
    pub combined_kappa: Vec<f64>,
    /// Figures 3d.1-4: one entry per angle of [`COMBINED_ALPHAS_DEG`].
    pub combined: Vec<CombinedSlip>,
    /// Figure 3d.4's friction circle |F| = μ·Fz at the 3d load, upper half: Fx [N].
    pub friction_circle_fx: Vec<f64>,
    /// Its Fy [N].
    pub friction_circle_fy: Vec<f64>,
}

/// The brush model at one point of a figure's grid, NaN outside the model's domain (the
/// grids here stay inside it).
fn eval(k: f64, a_deg: f64, fz: f64, p: &BrushParams) -> Forces {
    brush::forces(k, a_deg.to_radians(), fz, p).unwrap_or(Forces {
        fx: f64::NAN,
        fy: f64::NAN,
        mz: f64::NAN,
    })
}

/// The curve of figure 3a: 0-10 kN in 50 N steps.
pub fn contact_curve(p: &BrushParams) -> ContactCurve {
    let fz: Vec<f64> = (0..=200).map(|i| i as f64 * 50.0).collect();
    ContactCurve {
        a_m: fz
            .iter()
            .map(|f| brush::contact_half_length(*f, p))
            .collect(),
        fz,
    }
}

/// The series of figures 3a, 3c and 3d from the brush parameters.
pub fn curves(p: &BrushParams) -> TyreCurves {
    let contact_length = contact_curve(p);
    let kappa: Vec<f64> = (0..=200).map(|i| -1.0 + i as f64 * 0.01).collect();
    let alpha: Vec<f64> = (0..=240).map(|i| -30.0 + i as f64 * 0.25).collect();
    let pure_slip = PURE_SLIP_LOADS
        .iter()
        .map(|&fz| PureSlip {
            fz,
            fx: kappa.iter().map(|k| eval(*k, 0.0, fz, p).fx).collect(),
            fy: alpha.iter().map(|a| eval(0.0, *a, fz, p).fy).collect(),
            mz: alpha.iter().map(|a| eval(0.0, *a, fz, p).mz).collect(),
            kappa: kappa.clone(),
            alpha_deg: alpha.clone(),
        })
        .collect();
    let fz = COMBINED_FZ;
    let kappa: Vec<f64> = (0..=400).map(|i| -1.0 + i as f64 * 0.005).collect();
    let combined = COMBINED_ALPHAS_DEG
        .iter()
        .map(|&a| {
            let f: Vec<Forces> = kappa.iter().map(|k| eval(*k, a, fz, p)).collect();
            CombinedSlip {
                alpha_deg: a,
                fx: f.iter().map(|v| v.fx).collect(),
                fy: f.iter().map(|v| v.fy).collect(),
                mz: f.iter().map(|v| v.mz).collect(),
            }
        })
        .collect();
    let lim = p.mu * fz;
    let th: Vec<f64> = (0..=180)
        .map(|i| crate::units::deg_to_rad(i as f64))
        .collect();
    TyreCurves {
        contact_length,
        pure_slip,
        combined_fz: fz,
        combined_kappa: kappa,
        combined,
        friction_circle_fx: th.iter().map(|t| lim * t.cos()).collect(),
        friction_circle_fy: th.iter().map(|t| lim * t.sin()).collect(),
    }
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
        curves: curves(p),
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
            warnings: super::wording::lines(&r.fit.warnings),
        })
    }
}

/// Where `vdyn fit tyre` writes: `fits/tyre.toml`.
pub fn fit_path(folder: &Folder) -> PathBuf {
    folder.fit_path("tyre")
}

/// `vdyn fit tyre`: reads the measured sweeps (`(file, sweep)` pairs), fits c_p and μ (and
/// with `fit_scale` the contact scale) of the brush model starting from brush.toml, and
/// writes the `[brush]` section of [`fit_path`].
pub fn fit(folder: &Folder, sweeps: &[(&Path, Sweep)], fit_scale: bool) -> Result<TyreFitStudy> {
    let mut points = Vec::new();
    let mut inputs = Vec::new();
    for (path, sweep) in sweeps {
        points.extend(tyre_curve::read(path, *sweep)?);
        inputs.push(InputFile::of(path)?);
    }
    let base = folder.brush()?;
    let r = fit_points(points, base, fit_scale, inputs)?;
    let pairs: Vec<_> = r.inputs.iter().map(|i| i.pair()).collect();
    fitfile::update(&fit_path(folder), "tyre", &pairs, vec![r.section()])?;
    Ok(r)
}

/// Fits c_p and μ (and the contact scale) of the brush model to measured points.
fn fit_points(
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
        warnings: super::fit_warnings(&fit.fit.warnings),
        fit,
    })
}
