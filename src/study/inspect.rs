//! `vdyn inspect`: a MAT file's variables, and for a file that holds the handling channels,
//! its validation against the data contract with duration, sample rate and channel ranges.

use super::Warning;
use crate::error::Result;
use crate::io::config::VehicleFile;
use crate::io::handling::{self, ChannelSummary, FileKind};
use crate::io::mat;
use serde::Serialize;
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
    /// The `[sensors]` mounting in use.
    pub mounting_in_use: super::mounting::InUse,
    /// The case the file belongs to by its name (`<test>_<case>.mat`), when it names one.
    pub case: Option<String>,
    /// The record's corrections (with `[sensors]` and a known case) or its uncorrected
    /// effects and kinematic check.
    pub mounting: Option<super::mounting::RecordMounting>,
}

/// The case of vehicle.toml a file's name ends in (`pseudo_random_loaded.mat` → `loaded`;
/// the longest such name), and the test it is when its name is the test programme's.
pub fn case_of(path: &Path, vf: &VehicleFile) -> Option<(String, Option<super::Test>)> {
    use super::Test;
    let stem = path.file_stem()?.to_string_lossy().to_string();
    let file = path.file_name()?.to_string_lossy().to_string();
    let case = vf
        .case_names()
        .into_iter()
        .filter(|c| stem.ends_with(&format!("_{c}")))
        .max_by_key(|c| c.len())?;
    let test = [
        Test::SteadyState,
        Test::PseudoRandom,
        Test::Jturn,
        Test::LaneChange,
    ]
    .into_iter()
    .find(|t| t.file_name(&case) == file);
    Some((case, test))
}

/// Steering-wheel rates above this are beyond what a driver or a steering robot can do
/// [deg/s] (human drivers reach 400-800 °/s at most; steering robots about 1000 °/s at
/// the largest, and ISO 7401 asks for much less).
pub const PLAUSIBLE_STEERING_RATE_DEG_S: f64 = 800.0;

/// A remark of `vdyn inspect` on a file none of whose variables is a handling channel (a
/// road profile, or a handling file whose names the data contract does not know).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "note", rename_all = "snake_case")]
pub enum Note {
    /// No variable is t, ay, r or delta_s (in any letter case, or as mapped by [channels]).
    NotHandling,
    /// A `[channels]` mapping names a variable the file does not have.
    Unresolved {
        /// The channel mapped.
        channel: String,
        /// The variable it is mapped to.
        name: String,
    },
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Note::NotHandling => write!(f, "not validated as a handling file: no variable is t, ay, r or delta_s (the data contract's names, or a [channels] mapping of vehicle.toml); `fit` would refuse it"),
            Note::Unresolved { channel, name } => write!(f, "[channels] {channel} = '{name}' does not resolve: the file has no variable '{name}'"),
        }
    }
}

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
    /// What the listing alone says about a file that is not a handling file.
    pub notes: Vec<Note>,
    /// Why a file that holds handling channels fails the data contract (its variables are
    /// still listed).
    #[serde(skip)]
    pub contract_error: Option<crate::error::Error>,
}

/// The delay of δ_s the FRF fit of `case` found (`[relaxation] delay_s` of its fit file in
/// `fits_dir`). Only that key is read: a fit file whose other sections a fit command would
/// refuse still says what its delay test found; one that is not TOML, or whose
/// `[relaxation]` has no readable `delay_s`, is named as unreadable.
pub fn fitted_delay(fits_dir: &Path, case: &str) -> super::mounting::FittedDelay {
    use super::mounting::FittedDelay;
    #[derive(serde::Deserialize)]
    struct Only {
        relaxation: Option<Relaxation>,
    }
    #[derive(serde::Deserialize)]
    struct Relaxation {
        delay_s: Option<crate::stats::Interval>,
    }
    let path = crate::io::fitfile::path(fits_dir, case);
    let file = path.display().to_string();
    let Ok(text) = std::fs::read_to_string(&path) else {
        return FittedDelay::NoFile { file };
    };
    match toml::from_str::<Only>(&text) {
        Err(e) => FittedDelay::Unreadable {
            file,
            reason: e.message().to_string(),
        },
        Ok(Only { relaxation: None }) => FittedDelay::NotFitted { file },
        Ok(Only {
            relaxation: Some(Relaxation { delay_s: None }),
        }) => FittedDelay::NoneFound { file },
        Ok(Only {
            relaxation: Some(Relaxation {
                delay_s: Some(delay_s),
            }),
        }) => FittedDelay::Found { file, delay_s },
    }
}

/// Lists `path` from its headers and, for a handling file unless `headers_only`, reads
/// and validates its channels with the mapping of `vehicle` (vehicle.toml and its path, when
/// it exists), and checks its mounting ([`super::mounting`]; a delay the FRF fit found is
/// read from the case's fit file in `fits_dir`).
pub fn inspect(
    path: &Path,
    vehicle: Option<(&VehicleFile, &Path)>,
    fits_dir: &Path,
    headers_only: bool,
) -> Result<Inspection> {
    let empty = Default::default();
    let map = vehicle.map_or(&empty, |(v, _)| &v.channels);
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
    // A channel present in any letter case (`AY`) or as a struct field makes the file a
    // handling file: its validation then says what is wrong.
    let found = |c: &str| {
        let n = name_of(c);
        let last = |v: &str| v.rsplit('.').next().unwrap_or(v).to_string();
        vars.iter().any(|v| {
            v.name.eq_ignore_ascii_case(&n)
                || last(&v.name).eq_ignore_ascii_case(&n)
                || v.fields.iter().any(|f| f.eq_ignore_ascii_case(&n))
        })
    };
    let handling_like = ["t", "ay", "r", "delta_s"].iter().any(|c| found(c));
    let mut notes = Vec::new();
    if !handling_like {
        notes.push(Note::NotHandling);
        for (channel, spec) in map {
            if !found(channel) {
                notes.push(Note::Unresolved {
                    channel: channel.clone(),
                    name: spec.name().to_string(),
                });
            }
        }
    }
    let validated = (handling_like && !headers_only).then(|| -> Result<Handling> {
        let contents = mat::read(path)?;
        let kind = if found("run") || found("beta") && path.to_string_lossy().contains("steady") {
            FileKind::SteadyState
        } else {
            FileKind::Dynamic
        };
        // The summaries and run count come from the validation's own passes; the record
        // is moved, not copied, into the mounting check.
        let handling::Validated {
            data: d,
            channels,
            runs,
        } = handling::validate(contents, kind, map)?;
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
        let ay = &channels[2];
        let (samples, duration_s, sample_rate_hz) = (d.len(), d.duration(), d.fs);
        let peak_ay = 0.0f64.max(-ay.min).max(ay.max);
        let case = vehicle.and_then(|(vf, _)| case_of(path, vf));
        let mounting = match (vehicle, &case) {
            (Some((vf, vpath)), Some((case, test))) => {
                let fitted = fitted_delay(fits_dir, case);
                Some(super::mounting::record(
                    vf,
                    vpath,
                    case,
                    *test,
                    d,
                    Some(fitted),
                )?)
            }
            (Some((vf, _)), None) if vf.sensors.is_some() => None,
            _ => Some(super::mounting::record_uncorrected(&d)),
        };
        Ok(Handling {
            mounting_in_use: super::mounting::InUse(vehicle.and_then(|(v, _)| v.sensors.clone())),
            case: case.map(|c| c.0),
            mounting,
            peak_steering_rate_deg_s: rate,
            peak_ay,
            warnings,
            kind,
            valid: true,
            samples,
            duration_s,
            sample_rate_hz,
            channels,
            runs,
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
        notes,
        contract_error,
    })
}
