//! The fitted single-track models of a case as a fit file holds them ([`CaseModels`]): what
//! `sim`, `eigen` and the time-domain items run.
//!
//! Each model holds the C1, C2 its fit held: `[yaw_inertia]` and `[relaxation]` record them
//! ([`HeldStiffness`], the small-signal values unless the estimate could not be made); a
//! section of an older vdyn without them held the secant C1, C2 of `[cornering]`.
//!
//! **Draws** ([`CaseModels::drawn`], [`CaseModels::drawn_roll`]), for the intervals of what
//! is derived from the models: each model's held C1, C2 and fitted parameters are drawn
//! jointly from the section's [`Joint`] (`[yaw_inertia.joint]`, `[relaxation.joint]`,
//! `[roll.joint]`): x = x̂ + s ⊙ (L z) with L the Cholesky factor of the correlation matrix,
//! s the standard deviations and z standard normal, C1, C2 (and the roll steer e1, which may
//! be negative) normal, the positive fitted parameters log-normal, x̂·exp(s/x̂ ⊙ L z). A
//! section without a joint (older vdyn) draws C1, C2 from their covariance and Izz, k
//! log-normal with the spread of their intervals, independent of C1, C2 and of each other;
//! a roll section without one gives no draws.

use crate::error::{Error, Result};
use crate::ident::frf_uncertainty::{CSource, HeldStiffness, Joint, JOINT_C, ROLL_KEYS};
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
    /// The spread of the fitted Izz and k, for the intervals of what is derived from them.
    pub spread: Spread,
    /// The joint distribution of C1, C2 and the 2-state model's Izz (`[yaw_inertia.joint]`).
    pub joint_rigid: Option<Joint>,
    /// The joint distribution of C1, C2 and the relaxation model's Izz, k
    /// (`[relaxation.joint]`).
    pub joint_relaxed: Option<Joint>,
    /// The joint distribution of C1, C2 and the roll model's fitted parameters (`[roll.joint]`).
    pub roll_joint: Option<Joint>,
}

/// The standard deviations of the logs of the fitted positive parameters [-] (their 95%
/// intervals are on the log scale: sd = ln(high/estimate)/1.96); 0 where no interval is
/// known: the draws of a section without a [`Joint`] (files of older vdyn).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Izz of the 2-state model.
    pub izz_rigid: f64,
    /// Izz of the relaxation model.
    pub izz_relaxed: f64,
    /// k of the relaxation model.
    pub k: f64,
}

impl Spread {
    /// The log-scale standard deviation of a positive parameter's 95% interval.
    pub fn log_sd(iv: &crate::stats::Interval) -> f64 {
        let s = (iv.ci95[1] / iv.value).ln() / 1.959_963_984_540_054;
        if s.is_finite() && s > 0.0 {
            s
        } else {
            0.0
        }
    }
    /// From the intervals of Izz (2-state), Izz (relaxation) and k.
    pub fn of(
        izz_rigid: &crate::stats::Interval,
        izz_relaxed: &crate::stats::Interval,
        k: &crate::stats::Interval,
    ) -> Self {
        Spread {
            izz_rigid: Self::log_sd(izz_rigid),
            izz_relaxed: Self::log_sd(izz_relaxed),
            k: Self::log_sd(k),
        }
    }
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
            spread: Spread::of(&y.izz, &r.izz, &r.k),
            joint_rigid: y.joint.clone(),
            joint_relaxed: r.joint.clone(),
            roll_joint: f.roll.as_ref().and_then(|s| s.joint.clone()),
        })
    }

    /// The models at one draw of their parameters, `z` standard normal deviates (at least
    /// four): each model's C1, C2, Izz and k from its [`Joint`] (see the module doc), or,
    /// without one, C1, C2 normal with the covariance `c_cov` (z0, z1 through its Cholesky
    /// factor) and Izz (z2) and k (z3) log-normal with the spread of their log-scale
    /// intervals, independent of C1, C2.
    pub fn drawn(&self, z: &[f64]) -> CaseModels {
        let c = self.c_cov;
        let l11 = c[0][0].max(0.0).sqrt();
        let l21 = if l11 > 0.0 { c[1][0] / l11 } else { 0.0 };
        let l22 = (c[1][1] - l21 * l21).max(0.0).sqrt();
        let (dc1, dc2) = (l11 * z[0], l21 * z[0] + l22 * z[1]);
        let mut d = self.clone();
        for (p, sd, joint) in [
            (&mut d.rigid, self.spread.izz_rigid, &self.joint_rigid),
            (&mut d.relaxed, self.spread.izz_relaxed, &self.joint_relaxed),
        ] {
            if let Some(j) = joint {
                let mut x = [p.c1, p.c2, p.izz, self.k];
                let names = ["c1_n_per_rad", "c2_n_per_rad", "izz_kgm2", "k_n_per_m"];
                draw_into(j, &names, &mut x, &[false, false, true, true], z);
                (p.c1, p.c2, p.izz) = (x[0], x[1], x[2]);
                if j.index("k_n_per_m").is_some() {
                    d.k = x[3];
                }
                continue;
            }
            p.c1 += dc1;
            p.c2 += dc2;
            p.izz *= (sd * z[2]).exp();
        }
        if self.joint_relaxed.is_none() {
            d.k *= (self.spread.k * z[3]).exp();
        }
        d
    }

    /// The roll model at one draw of its parameters from `[roll.joint]` (`z`: standard
    /// normal deviates, one per parameter of the joint, at most seven); `None` without a roll
    /// model or a joint.
    pub fn drawn_roll(&self, z: &[f64]) -> Option<RollModel> {
        let (m, j) = (self.roll.as_ref()?, self.roll_joint.as_ref()?);
        // The fit file's keys, as the roll fit names them: C1, C2, then Izz, k, K_φ, D_φ, e1.
        let names: Vec<&str> = JOINT_C
            .iter()
            .copied()
            .chain(ROLL_KEYS.iter().map(|(_, key)| *key))
            .collect();
        let mut x = [
            m.p.c1,
            m.p.c2,
            m.p.izz,
            m.k.unwrap_or(0.0),
            m.roll.k_phi,
            m.roll.d_phi,
            m.roll.e1,
        ];
        let log = [false, false, true, true, true, true, false];
        draw_into(j, &names, &mut x, &log, z);
        let mut d = *m;
        (d.p.c1, d.p.c2, d.p.izz) = (x[0], x[1], x[2]);
        d.k = m.k.map(|_| x[3]);
        (d.roll.k_phi, d.roll.d_phi, d.roll.e1) = (x[4], x[5], x[6]);
        Some(d)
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

/// Draws the parameters `x` (named `names`, `log`: drawn log-normal) that the joint `j` lists,
/// in place, from the standard normal deviates `z` in the joint's order (a missing deviate
/// counts as 0); a parameter the joint does not list keeps its value.
fn draw_into(j: &Joint, names: &[&str], x: &mut [f64], log: &[bool], z: &[f64]) {
    let n = j.parameters.len();
    let l = j.cholesky().unwrap_or_else(|| {
        (0..n)
            .map(|i| (0..n).map(|k| f64::from(u8::from(i == k))).collect())
            .collect()
    });
    for (i, (name, li)) in j.parameters.iter().zip(&l).enumerate() {
        let Some(q) = names.iter().position(|p| p == name) else {
            continue;
        };
        let e: f64 = (0..=i)
            .map(|k| li[k] * z.get(k).copied().unwrap_or(0.0))
            .sum();
        let s = j.std_dev[i] * e;
        x[q] = if log[q] && x[q] > 0.0 {
            x[q] * (s / x[q]).exp()
        } else {
            x[q] + s
        };
    }
}
