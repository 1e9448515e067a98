//! `vdyn synth`: regenerate the synthetic sample data.

use super::{Globals, Output};
use crate::error::Result;
use crate::synth;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `vdyn synth`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Folder to write the measurement files and truth.toml into (default: the data folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Seed of the random steering, sensor noise and road.
    #[arg(long, default_value_t = synth::DEFAULT_SEED)]
    pub seed: u64,
    /// Generate a test campaign of N load and tyre variants of the reference vehicle as one
    /// new data folder (needs --out): vehicle.toml with cases c01..cN, every measurement file
    /// and truth.toml.
    #[arg(long, value_name = "N", requires = "out", value_parser = clap::value_parser!(u64).range(1..=synth::CAMPAIGN_MAX as u64))]
    pub campaign: Option<u64>,
    /// Record through ideal sensors (every channel at the CG, road-parallel, unfiltered, on
    /// time; noise and offsets kept), ignoring the mounting of `[sensors]`.
    #[arg(long)]
    pub ideal_sensors: bool,
}

/// Runs the command.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let out = a.out.unwrap_or_else(|| g.data_dir.clone());
    let made = match a.campaign {
        Some(n) => synth::campaign(&g.data_dir, &out, n as usize, a.seed, a.ideal_sensors)?,
        None => synth::generate_with(&g.data_dir, &out, a.seed, a.ideal_sensors)?,
    };
    let mut text = match a.campaign {
        Some(n) => format!(
            "synthetic test campaign of {n} cases (seed {}) from the reference vehicle of {}:\n",
            a.seed,
            g.data_dir.join("reference_vehicle.toml").display()
        ),
        None => format!(
            "synthetic data (seed {}) from the reference vehicle of {}:\n",
            a.seed,
            g.data_dir.join("reference_vehicle.toml").display()
        ),
    };
    for f in &made.files {
        text.push_str(&format!("  wrote {}\n", f.display()));
    }
    for (case, p) in &made.programmes {
        for d in &p.departures {
            text.push_str(&format!("  case {case}: {d}\n"));
        }
    }
    Ok(Output {
        text,
        json: json!({
            "seed": a.seed,
            "files": made.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
            "programmes": made.programmes.iter().map(|(c, p)| (c.clone(), p)).collect::<indexmap::IndexMap<_, _>>(),
        }),
    })
}
