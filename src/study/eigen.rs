//! Item 2i: the eigenvalues of the fitted models against speed.

use super::case_models::CaseModels;
use crate::error::{Error, Result};
use crate::lti::Mode;
use crate::units::kmh_to_ms;
use serde::Serialize;

/// One row of the eigenvalue table.
#[derive(Clone, Debug, Serialize)]
pub struct EigenRow {
    /// Case.
    pub case: String,
    /// With relaxation.
    pub relaxation: bool,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Modes.
    pub modes: Vec<Mode>,
}

/// The yaw/side-slip mode of one model against speed.
#[derive(Clone, Debug, Serialize)]
pub struct EigenCurve {
    /// Case.
    pub case: String,
    /// With relaxation.
    pub relaxation: bool,
    /// Speeds [km/h].
    pub speeds_kmh: Vec<f64>,
    /// The yaw mode at each speed.
    pub yaw_mode: Vec<Mode>,
    /// Critical speed within the sweep: the first speed with an unstable mode [km/h].
    pub critical_kmh: Option<f64>,
}

/// The sweep of item 2i [km/h]: from, to, step.
pub const SWEEP_KMH: (f64, f64, f64) = (20.0, 200.0, 5.0);

/// Item 2i.
#[derive(Clone, Debug, Serialize)]
pub struct EigenStudy {
    /// Speeds of the table [km/h].
    pub speeds_kmh: Vec<f64>,
    /// Sweep of the figure [km/h]: from, to, step.
    pub sweep_kmh: (f64, f64, f64),
    /// Table rows.
    pub rows: Vec<EigenRow>,
    /// Yaw mode against speed, per case and model.
    pub curves: Vec<EigenCurve>,
    /// The roll models of the cases whose fit file has `[roll]`, at the table's speeds.
    pub roll_rows: Vec<RollEigenRow>,
}

/// One row of the roll model's eigenvalue table.
#[derive(Clone, Debug, Serialize)]
pub struct RollEigenRow {
    /// Case.
    pub case: String,
    /// With tyre relaxation.
    pub relaxation: bool,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Modes.
    pub modes: Vec<Mode>,
    /// The roll mode: the mode nearest the roll frequency √((K_φ − m_s g h)/I_xx)/2π.
    pub roll_mode: Option<Mode>,
}

/// The roll mode of `ms`: nearest in natural frequency to `f_roll_hz`.
pub fn roll_mode(ms: &[Mode], f_roll_hz: f64) -> Option<Mode> {
    ms.iter()
        .min_by(|a, b| {
            (a.natural_frequency_hz - f_roll_hz)
                .abs()
                .total_cmp(&(b.natural_frequency_hz - f_roll_hz).abs())
        })
        .cloned()
}

/// The yaw/side-slip mode: the slowest mode (smallest |λ|).
pub fn yaw_mode(ms: &[Mode]) -> Option<Mode> {
    ms.iter()
        .min_by(|a, b| a.natural_frequency_hz.total_cmp(&b.natural_frequency_hz))
        .cloned()
}

/// Item 2i for the models of every case.
pub fn eigen(models: &[CaseModels], speeds_kmh: &[f64]) -> Result<EigenStudy> {
    if speeds_kmh.is_empty() || speeds_kmh.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(Error::input(
            "--speeds",
            "speeds must be positive",
            "e.g. --speeds 50,100,150",
        ));
    }
    let (s0, s1, ds) = SWEEP_KMH;
    let n = ((s1 - s0) / ds).round() as usize;
    let sweep: Vec<f64> = (0..=n).map(|i| s0 + i as f64 * ds).collect();
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    for m in models {
        for relax in [false, true] {
            let modes_at = |kmh: f64| {
                let u = kmh_to_ms(kmh);
                if relax {
                    m.relaxed.state_space_relaxed(u, m.k).modes()
                } else {
                    m.rigid.state_space(u).modes()
                }
            };
            for &s in speeds_kmh {
                rows.push(EigenRow {
                    case: m.case.clone(),
                    relaxation: relax,
                    speed_kmh: s,
                    modes: modes_at(s),
                });
            }
            let all: Vec<Vec<Mode>> = sweep.iter().map(|s| modes_at(*s)).collect();
            let critical_kmh = all
                .iter()
                .position(|ms| ms.iter().any(|x| x.re > 0.0))
                .map(|i| sweep[i]);
            curves.push(EigenCurve {
                case: m.case.clone(),
                relaxation: relax,
                speeds_kmh: sweep.clone(),
                yaw_mode: all.iter().filter_map(|ms| yaw_mode(ms)).collect(),
                critical_kmh,
            });
        }
    }
    let mut roll_rows = Vec::new();
    for m in models {
        let Some(rm) = &m.roll else { continue };
        for &s in speeds_kmh {
            let modes = rm.state_space(kmh_to_ms(s)).modes();
            roll_rows.push(RollEigenRow {
                case: m.case.clone(),
                relaxation: rm.k.is_some(),
                speed_kmh: s,
                roll_mode: roll_mode(&modes, rm.roll.roll_frequency_hz()),
                modes,
            });
        }
    }
    Ok(EigenStudy {
        speeds_kmh: speeds_kmh.to_vec(),
        sweep_kmh: SWEEP_KMH,
        rows,
        curves,
        roll_rows,
    })
}

/// The yaw mode of a table row.
pub fn row_yaw_mode(r: &EigenRow) -> Option<Mode> {
    yaw_mode(&r.modes)
}
