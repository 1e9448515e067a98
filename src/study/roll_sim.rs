//! `vdyn sim --model roll`: the single-track roll model of the fit file's `[roll]` (roll, or
//! roll + relaxation, as `vdyn fit frf --model` wrote it) on a manoeuvre, at the same speed
//! as the linear models of [`super::manoeuvres`] (constant, the measured mean or the
//! measured vx sample by sample), against the record's a_y and r.
//!
//! The model is [`crate::model::single_track_roll`]: states (v, r, φ, φ̇) (and F1, F2 with
//! relaxation), input δ_s, outputs a_y [m/s²], r [rad/s], φ [rad] (ISO 8855: φ > 0 right
//! side down, as in a left turn). The record has no roll channel to compare with, so φ is
//! reported as the simulated peak only.

use super::case_models::CaseModels;
use super::manoeuvres::{ManoeuvreStudy, ModelMetrics, RunSpeed};
use crate::error::{Error, Result};
use crate::ident::frf_roll::FrfModel;
use crate::lti::drive::Speed;
use crate::model::single_track_roll::RollModel;
use crate::signal::compare;
use serde::Serialize;

/// The roll model on one manoeuvre.
#[derive(Clone, Debug, Serialize)]
pub struct RollRun {
    /// Roll or roll + relaxation.
    pub model: FrfModel,
    /// The parameters run.
    pub params: RollModel,
    /// a_y and r against the record.
    pub metrics: ModelMetrics,
    /// Largest simulated |φ| [rad].
    pub peak_roll_rad: f64,
    /// Simulated a_y, r, φ.
    #[serde(skip)]
    pub sims: [Vec<f64>; 3],
}

/// The speed the linear models of `m` ran at.
fn speed_of(m: &ManoeuvreStudy) -> Speed {
    match m.speed {
        RunSpeed::Constant { kmh } => Speed::Constant(crate::units::kmh_to_ms(kmh)),
        RunSpeed::MeasuredMean { .. } => Speed::Constant(m.speed_mean),
        RunSpeed::MeasuredVarying => Speed::Varying(m.data.vx.clone()),
    }
}

/// Runs the roll model of `models` (from the fit file `fit`) on the manoeuvre `m`; an
/// input error naming the command that writes `[roll]` when the fit file has none.
pub fn run(fit: &std::path::Path, models: &CaseModels, m: &ManoeuvreStudy) -> Result<RollRun> {
    let Some(rm) = models.roll else {
        return Err(Error::file(
            fit,
            "has no [roll]: there is no roll model to simulate",
            format!(
                "run `vdyn fit frf --case {} --model roll+relaxation` (or --model roll) first",
                models.case
            ),
        ));
    };
    let d = &m.data;
    let dt = d.dt();
    let [ay, r, phi] = rm.simulate(&d.delta_s, dt, &speed_of(m));
    let metrics = ModelMetrics {
        ay: compare::metrics(&d.ay, &ay, dt),
        r: compare::metrics(&d.r, &r, dt),
    };
    Ok(RollRun {
        model: if rm.k.is_some() {
            FrfModel::RollRelaxation
        } else {
            FrfModel::Roll
        },
        params: rm,
        metrics,
        peak_roll_rad: phi.iter().fold(0.0, |a, v| a.max(v.abs())),
        sims: [ay, r, phi],
    })
}
