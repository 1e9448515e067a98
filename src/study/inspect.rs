//! `vdyn inspect`: a MAT file's variables, and for a file that holds the handling channels,
//! its validation against the data contract with duration, sample rate and channel ranges.

use super::Warning;
use crate::error::Result;
use crate::io::config::ChannelSpec;
use crate::io::handling::{self, ChannelSummary, FileKind};
use crate::io::mat;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// A variable of the file.
#[derive(Clone, Debug, Serialize)]
pub struct Variable {
    /// Name.
    pub name: String,
    /// Dimensions.
    pub size: Vec<usize>,
    /// "1000×1" and the like.
    pub size_text: String,
    /// MATLAB class.
    pub class: String,
    /// Complex data.
    pub complex: bool,
    /// Field names of a struct.
    pub fields: Vec<String>,
}

/// The validation of a handling file.
#[derive(Clone, Debug, Serialize)]
pub struct Handling {
    /// Steady-state or dynamic (serialised "steady_state", "dynamic").
    pub kind: FileKind,
    /// Always true: an invalid file is an error.
    pub valid: bool,
    /// Samples.
    pub samples: usize,
    /// Duration [s].
    pub duration_s: f64,
    /// Sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Range of every channel.
    pub channels: Vec<ChannelSummary>,
    /// Number of runs (steady-state files).
    pub runs: Option<usize>,
    /// Largest steering-wheel rate between two samples [deg/s].
    pub peak_steering_rate_deg_s: f64,
    /// Largest |a_y| [m/s²].
    pub peak_ay: f64,
    /// What looks implausible, with its number.
    pub warnings: Vec<Warning>,
}

/// Steering-wheel rates above this are beyond what a driver or a steering robot can do
/// [deg/s] (human drivers reach 400-800 °/s at most; steering robots about 1000 °/s at
/// the largest, and ISO 7401 asks for much less).
pub const PLAUSIBLE_STEERING_RATE_DEG_S: f64 = 800.0;

/// What `vdyn inspect` finds.
#[derive(Debug, Serialize)]
pub struct Inspection {
    /// The file.
    pub file: String,
    /// Its variables.
    pub variables: Vec<Variable>,
    /// The handling validation, when the file holds handling channels and passes the data
    /// contract.
    pub handling: Option<Handling>,
    /// Why a file that holds handling channels fails the data contract (its variables are
    /// still listed).
    #[serde(skip)]
    pub contract_error: Option<crate::error::Error>,
}

/// Lists `path` from its headers and, for a handling file unless `headers_only`, reads
/// and validates its channels with the mapping `map`.
pub fn inspect(
    path: &Path,
    map: &BTreeMap<String, ChannelSpec>,
    headers_only: bool,
) -> Result<Inspection> {
    let vars = mat::list(path)?;
    let variables = vars
        .iter()
        .map(|v| Variable {
            name: v.name.clone(),
            size: v.dims.clone(),
            size_text: v.size_string(),
            class: v.class.name(),
            complex: v.complex,
            fields: v.fields.clone(),
        })
        .collect();
    let name_of = |c: &str| map.get(c).map_or(c.to_string(), |s| s.name().to_string());
    let has = |c: &str| vars.iter().any(|v| v.name == name_of(c));
    let in_struct = |c: &str| vars.iter().any(|v| v.fields.contains(&name_of(c)));
    let handling_like = ["t", "ay", "r", "delta_s"]
        .iter()
        .any(|c| has(c) || in_struct(c));
    let validated = (handling_like && !headers_only).then(|| -> Result<Handling> {
        let contents = mat::read(path)?;
        let kind = if has("run") || has("beta") && path.to_string_lossy().contains("steady") {
            FileKind::SteadyState
        } else {
            FileKind::Dynamic
        };
        let d = handling::from_owned(contents, kind, map)?;
        let dt = d.dt();
        let rate = d
            .delta_s
            .windows(2)
            .map(|w| (w[1] - w[0]).abs() / dt)
            .fold(0.0, f64::max)
            .to_degrees();
        let mut warnings = Vec::new();
        if rate > PLAUSIBLE_STEERING_RATE_DEG_S {
            warnings.push(Warning::SteeringRate {
                deg_s: rate,
                plausible_deg_s: PLAUSIBLE_STEERING_RATE_DEG_S,
            });
        }
        Ok(Handling {
            peak_steering_rate_deg_s: rate,
            peak_ay: d.ay.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            warnings,
            kind,
            valid: true,
            samples: d.len(),
            duration_s: d.duration(),
            sample_rate_hz: d.fs,
            channels: d.summaries(),
            runs: d
                .run
                .as_ref()
                .map(|r| r.iter().fold(0.0f64, |m, v| m.max(*v)).round() as usize),
        })
    });
    let (handling, contract_error) = match validated {
        Some(Ok(h)) => (Some(h), None),
        Some(Err(e)) => (None, Some(e)),
        None => (None, None),
    };
    Ok(Inspection {
        file: path.display().to_string(),
        variables,
        handling,
        contract_error,
    })
}
