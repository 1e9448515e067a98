//! `vdyn inspect FILE.mat`: a MAT file's variables and, for a handling file, its validation.

use super::{Globals, Output};
use crate::error::Result;
use crate::io::config::VehicleFile;
use crate::io::handling::{self, FileKind};
use crate::io::mat;
use serde_json::json;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `vdyn inspect`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The MAT file to list. A file with t, vx, ay, r and delta_s is validated as a handling
    /// measurement (with beta and run as a steady-state file); the [channels] mapping of
    /// <data-dir>/vehicle.toml applies when that file exists.
    pub file: PathBuf,
}

/// Runs the command.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let contents = mat::read(&a.file)?;
    let mut text = String::new();
    let _ = writeln!(text, "{}", a.file.display());
    let _ = writeln!(text, "  {:<16} {:>14}  class", "variable", "size");
    let mut vars = Vec::new();
    for v in &contents.vars {
        let class = if v.complex {
            format!("{} (complex)", v.class.name())
        } else {
            v.class.name()
        };
        let _ = writeln!(text, "  {:<16} {:>14}  {}", v.name, v.size_string(), class);
        vars.push(
            json!({"name": v.name, "size": v.dims, "class": v.class.name(), "complex": v.complex}),
        );
    }
    let vehicle_toml = g.data_dir.join("vehicle.toml");
    let map: BTreeMap<_, _> = if vehicle_toml.exists() {
        VehicleFile::load(&vehicle_toml)?.channels
    } else {
        BTreeMap::new()
    };
    let name_of = |c: &str| map.get(c).map_or(c.to_string(), |s| s.name().to_string());
    let has = |c: &str| contents.vars.iter().any(|v| v.name == name_of(c));
    let in_struct = |c: &str| contents.vars.iter().any(|v| v.fields.contains(&name_of(c)));
    let handling_like = ["t", "ay", "r", "delta_s"]
        .iter()
        .any(|c| has(c) || in_struct(c));
    let mut out = json!({"file": a.file.display().to_string(), "variables": vars});
    if handling_like {
        let kind = if has("run") || has("beta") && a.file.to_string_lossy().contains("steady") {
            FileKind::SteadyState
        } else {
            FileKind::Dynamic
        };
        let d = handling::from_contents(&contents, kind, &map)?;
        let _ = writeln!(
            text,
            "handling file ({}): valid\n  samples {}, duration {:.3} s, sample rate {:.3} Hz",
            if kind == FileKind::SteadyState {
                "steady-state"
            } else {
                "dynamic"
            },
            d.len(),
            d.duration(),
            d.fs
        );
        let _ = writeln!(
            text,
            "  {:<8} {:>12} {:>12} {:>12}  unit",
            "channel", "min", "max", "mean"
        );
        let sums = d.summaries();
        for s in &sums {
            let _ = writeln!(
                text,
                "  {:<8} {:>12.5} {:>12.5} {:>12.5}  {}",
                s.name, s.min, s.max, s.mean, s.unit
            );
        }
        if let Some(run) = &d.run {
            let k = run.iter().fold(0.0f64, |m, v| m.max(*v));
            let _ = writeln!(text, "  runs: {k}");
        }
        out["handling"] = json!({
            "kind": if kind == FileKind::SteadyState { "steady_state" } else { "dynamic" },
            "valid": true,
            "samples": d.len(),
            "duration_s": d.duration(),
            "sample_rate_hz": d.fs,
            "channels": sums,
        });
    }
    Ok(Output { text, json: out })
}
