//! The fitted single-track models of a case as a fit file holds them ([`CaseModels`]): what
//! `sim`, `eigen` and the time-domain items run.

use crate::error::{Error, Result};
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
    FitFile::load(path)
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
    /// The single-track roll model of `[roll]`, when the fit file has one.
    pub roll: Option<RollModel>,
    /// True when the FRF comparison selected a roll model (`chosen_by_data` of `[roll]` is
    /// roll or roll+relaxation): then `eigen` lists the roll model's modes.
    pub roll_chosen: bool,
}

impl CaseModels {
    /// Both models from a fit file; a missing section names the `vdyn fit` command that
    /// writes it.
    pub fn from_fit(path: &Path, case: &str) -> Result<Self> {
        if !path.exists() {
            return Err(Error::file(path, "fit file not found", format!("run `vdyn fit cornering --case {case}` and `vdyn fit frf --case {case} --relaxation` first, or give --params FILE")));
        }
        let f = FitFile::load(path)?;
        let base = base_params(path, case)?;
        let y = f.yaw_inertia(path)?;
        let r = f.relaxation(path)?;
        let c = f.cornering(path)?;
        let roll = f.roll.as_ref().map(|s| {
            let mut p = base;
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
        let mut rigid = base;
        rigid.izz = y.izz.value;
        let mut relaxed = base;
        relaxed.izz = r.izz.value;
        Ok(CaseModels {
            case: case.into(),
            rigid,
            relaxed,
            k: r.k.value,
            linear_range: c.ay_range[1],
            c_cov: c.covariance_c1_c2,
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
