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

    /// Summary of every channel present.
    pub fn summaries(&self) -> Vec<ChannelSummary> {
        let mut out = Vec::new();
        let mut add = |name: &str, x: &[f64]| {
            let min = x.iter().cloned().fold(f64::INFINITY, f64::min);
            let max = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            out.push(ChannelSummary {
                name: name.into(),
                min,
                max,
                mean,
                unit: unit(name).into(),
            });
        };
        add("t", &self.t);
        add("vx", &self.vx);
        add("ay", &self.ay);
        add("r", &self.r);
        add("delta_s", &self.delta_s);
        if let Some(b) = &self.beta {
            add("beta", b);
        }
        if let Some(r) = &self.run {
            add("run", r);
        }
        if let Some(r) = &self.roll {
            add("roll", r);
        }
        out
    }
}
