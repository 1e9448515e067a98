//! The fitted single-track models of a case as a fit file holds them ([`CaseModels`]): what
//! `sim`, `eigen` and the time-domain items run.
//!
//! Each model holds the C1, C2 its fit held: `[yaw_inertia]` and `[relaxation]` record them
//! ([`HeldStiffness`], the small-signal values unless the estimate could not be made); a
//! section of an older vdyn without them held the secant C1, C2 of `[cornering]`.

use crate::error::{Error, Result};
use crate::ident::frf_uncertainty::{CSource, HeldStiffness};
use crate::io::fitfile::FitFile;
use crate::model::single_track::{Model, Params};
use crate::model::single_track_roll::{RollModel, RollParams};
use serde::Serialize;
use std::path::Path;

fn fit_file(path: &Path, case: &str) -> Result<FitFile> {
    if !path.exists() {
        return Err(Error::file(
            path,
            "fit file not found",
            format!("run `vdyn fit cornering --case {case}` first"),
        ));
    }
    let f = FitFile::load(path)?;
    crate::io::fitcheck::check_case(&f, path, case)?;
    Ok(f)
}

/// Single-track parameters (Izz = 1) from `[vehicle]` and `[cornering]` of a fit file.
pub fn base_params(path: &Path, case: &str) -> Result<Params> {
    let f = fit_file(path, case)?;
    let v = f.vehicle(path)?;
    let c = f.cornering(path)?;
    Ok(Params {
        m: v.mass,
        a: v.a,
        b: v.b,
        c1: c.c1.value,
        c2: c.c2.value,
        izz: 1.0,
        is: v.steering_ratio,
    })
}

/// The fitted models of a case: 2-state (Izz of `[yaw_inertia]`) and with relaxation (Izz
/// and k of `[relaxation]`).
#[derive(Clone, Debug, Serialize)]
pub struct CaseModels {
    /// Case.
    pub case: String,
    /// 2-state model.
    pub rigid: Params,
    /// 4-state model's parameters.
    pub relaxed: Params,
    /// Tyre lateral stiffness k [N/m].
    pub k: f64,
    /// Upper end of the steady-state fit's a_y range [m/s²].
    pub linear_range: f64,
    /// Covariance of C1, C2 of the steady-state fit [(N/rad)²], for what their uncertainty
    /// adds to fits that hold them fixed.
    pub c_cov: [[f64; 2]; 2],
    /// Where the relaxation model's C1, C2 (and `c_cov`) come from.
    pub c_source: CSource,
    /// The single-track roll model of `[roll]`, when the fit file has one.
    pub roll: Option<RollModel>,
    /// True when the FRF comparison selected a roll model (`chosen_by_data` of `[roll]` is
    /// roll or roll+relaxation): then `eigen` lists the roll model's modes.
    pub roll_chosen: bool,
}

impl CaseModels {
    /// Both models from a fit file; a missing section names the `vdyn fit` command that
    /// writes it, and a `[relaxation]` whose fit did not converge (`converged = false`) is
    /// refused ([`CaseModels::from_fit_allowing`]).
    pub fn from_fit(path: &Path, case: &str) -> Result<Self> {
        Self::from_fit_allowing(path, case, false)
    }

    /// [`CaseModels::from_fit`]; with `unconverged`, a `[relaxation]` marked
    /// `converged = false` is used as it stands (its values are the fit's starting point).
    pub fn from_fit_allowing(path: &Path, case: &str, unconverged: bool) -> Result<Self> {
        if !path.exists() {
            return Err(Error::file(path, "fit file not found", format!("run `vdyn fit cornering --case {case}` and `vdyn fit frf --case {case} --relaxation` first, or give --params FILE")));
        }
        let f = FitFile::load(path)?;
        let base = base_params(path, case)?;
        let y = f.yaw_inertia(path)?;
        let r = f.relaxation(path)?;
        if !r.converged && !unconverged {
            return Err(Error::file(
                path,
                "[relaxation] has converged = false: its k and Izz are the fit's starting point, not estimates",
                format!("refit with `vdyn fit frf --case {case} --relaxation` on a record where it converges, or pass --unconverged to use them as they stand"),
            ));
        }
        let c = f.cornering(path)?;
        let secant = HeldStiffness {
            source: CSource::Secant,
            c1: c.c1,
            c2: c.c2,
            covariance_c1_c2: c.covariance_c1_c2,
        };
        let held_rigid = y.stiffness.unwrap_or(secant);
        let held = r.stiffness.unwrap_or(secant);
        // `vdyn fit frf` writes [roll] with [yaw_inertia], from the same C1, C2.
        let roll = f.roll.as_ref().map(|s| {
            let mut p = held_rigid.apply(base);
            p.izz = s.izz.value;
            RollModel {
                p,
                roll: RollParams {
                    ms: s.sprung_mass,
                    h: s.h,
                    ixx: s.ixx,
                    k_phi: s.k_phi.value,
                    d_phi: s.d_phi.value,
                    e1: s.e1.value,
                    e2: s.e2,
                },
                k: s.k.map(|k| k.value),
            }
        });
        let mut rigid = held_rigid.apply(base);
        rigid.izz = y.izz.value;
        let mut relaxed = held.apply(base);
        relaxed.izz = r.izz.value;
        Ok(CaseModels {
            case: case.into(),
            rigid,
            relaxed,
            k: r.k.value,
            linear_range: c.ay_range[1],
            c_cov: held.covariance_c1_c2,
            c_source: held.source,
            roll,
            roll_chosen: f.roll.as_ref().is_some_and(|s| s.chosen_by_data.roll()),
        })
    }

    /// The 2-state model.
    pub fn rigid_model(&self) -> Model {
        Model::Rigid(self.rigid)
    }
    /// The relaxation model.
    pub fn relaxed_model(&self) -> Model {
        Model::Relaxed(self.relaxed, self.k)
    }
}
