//! Measurement types: a validated handling record, in SI units, as the identification and
//! the studies take it. Reading and validating a file into one is `io::handling`'s job; this
//! module sits below `ident` so that identification does not depend on file formats.
//!
//! Channels: `t` [s], `vx` [m/s], `ay` [m/s²], `r` [rad/s], `delta_s` (steering-WHEEL angle)
//! [rad], and for the steady-state test `beta` [rad] and `run` (1..K, 0 = transient). Signs
//! follow ISO 8855 (x forward, y left, z up: a left turn gives positive delta_s, r, ay).

use serde::Serialize;
use std::path::PathBuf;

/// A validated handling measurement.
#[derive(Clone, Debug)]
pub struct HandlingData {
    /// The file read.
    pub path: PathBuf,
    /// Time [s].
    pub t: Vec<f64>,
    /// Forward speed [m/s].
    pub vx: Vec<f64>,
    /// Lateral acceleration [m/s²].
    pub ay: Vec<f64>,
    /// Yaw velocity [rad/s].
    pub r: Vec<f64>,
    /// Steering-wheel angle [rad].
    pub delta_s: Vec<f64>,
    /// Body side-slip angle at the CG [rad], when present.
    pub beta: Option<Vec<f64>>,
    /// Run index per sample (0 = transient), when present.
    pub run: Option<Vec<f64>>,
    /// Roll angle [rad] (ISO 8855: positive right side down), when present.
    pub roll: Option<Vec<f64>>,
    /// Sample rate [Hz].
    pub fs: f64,
}

/// Range and statistics of one channel, for `vdyn inspect`.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelSummary {
    /// Channel name.
    pub name: String,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Unit.
    pub unit: String,
}

impl ChannelSummary {
    /// The summary of channel `name` from its minimum, maximum, and the sum of its `n`
    /// samples (mean = sum / n), with the channel's unit.
    pub fn new(name: &str, min: f64, max: f64, sum: f64, n: usize) -> ChannelSummary {
        ChannelSummary {
            name: name.into(),
            min,
            max,
            mean: sum / n as f64,
            unit: unit(name).into(),
        }
    }
}

fn unit(name: &str) -> &'static str {
    match name {
        "t" => "s",
        "vx" => "m/s",
        "ay" => "m/s²",
        "r" => "rad/s",
        "delta_s" | "beta" | "roll" => "rad",
        _ => "-",
    }
}

impl HandlingData {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True when there are no samples (never after validation).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Duration [s].
    pub fn duration(&self) -> f64 {
        self.t[self.len() - 1] - self.t[0]
    }
    /// Sample interval [s].
    pub fn dt(&self) -> f64 {
        1.0 / self.fs
    }

    /// Summary of every channel present, by a pass over each channel. A record read from a
    /// file gets the same summaries from its validation pass, without this one (the handling
    /// reader's `validate`); this is for a record made otherwise.
    pub fn summaries(&self) -> Vec<ChannelSummary> {
        self.channels()
            .into_iter()
            .map(|(name, x)| {
                let min = x.iter().cloned().fold(f64::INFINITY, f64::min);
                let max = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                ChannelSummary::new(name, min, max, x.iter().sum::<f64>(), x.len())
            })
            .collect()
    }

    /// Every channel present with its name, in the order t, vx, ay, r, delta_s, beta, run,
    /// roll.
    pub fn channels(&self) -> Vec<(&'static str, &[f64])> {
        let mut all: Vec<(&'static str, &[f64])> = vec![
            ("t", &self.t),
            ("vx", &self.vx),
            ("ay", &self.ay),
            ("r", &self.r),
            ("delta_s", &self.delta_s),
        ];
        for (name, x) in [
            ("beta", &self.beta),
            ("run", &self.run),
            ("roll", &self.roll),
        ] {
            if let Some(x) = x {
                all.push((name, x));
            }
        }
        all
    }
}
