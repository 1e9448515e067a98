//! `vdyn inspect FILE.mat`: a MAT file's variables and, for a handling file, its validation.

use super::{to_json, Globals, Output};
use crate::error::Result;
use crate::io::config::VehicleFile;
use crate::io::handling::FileKind;
use crate::study::inspect::{self, Inspection};
use crate::study::mounting::Uncorrected;
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `vdyn inspect`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = concat!(
    "Read: MAT-file Level 5 (MATLAB -v6/-v7, Octave -v7, scipy savemat), MATLAB -v7.3 and Octave -hdf5 ",
    "(by each variable's Octave type: structs, nested structs, ranges, int/single/logical arrays).\n\n",
    "Refused, naming them: Octave's text format (its default save), -binary and -v4; char, cell, sparse, ",
    "complex, empty, N-D and struct-array channels.\n\n",
    "Checked: equal lengths, finite values, uniform increasing t at 10 Hz or more, and units (degrees, km/h, ",
    "g, ft/s², mm/s², ms, a flipped sign) from each channel's range and from r·vx against a_y; run must be ",
    "whole numbers 1..K with 0 on transients. The whole contract: docs/data-contract.md."
))]
pub struct Args {
    /// The MAT file to list. A file with t, vx, ay, r and delta_s is validated as a handling
    /// measurement (with beta and run as a steady-state file), exactly as `vdyn fit` reads
    /// it; the [channels] mapping of <data-dir>/vehicle.toml applies when that file exists.
    /// A file with none of them is listed with a note.
    pub file: PathBuf,
    /// Only list names, classes and sizes from the variables' headers, reading no data
    /// (except that a compressed -v7 struct is inflated through, its data discarded, to
    /// reach its fields' headers); nothing validated.
    #[arg(long)]
    pub headers_only: bool,
}

/// Text of an inspection.
pub fn text(r: &Inspection) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}", r.file);
    // Columns as wide as the longest name and size, so that long dotted names line up.
    let wn = r
        .variables
        .iter()
        .map(|v| v.name.chars().count())
        .fold(16, usize::max);
    let ws = r
        .variables
        .iter()
        .map(|v| v.size_text.len())
        .fold(14, usize::max);
    let _ = writeln!(text, "  {:<wn$} {:>ws$}  class", "variable", "size");
    for v in &r.variables {
        let class = if v.complex {
            format!("{} (complex)", v.class)
        } else {
            v.class.clone()
        };
        let _ = writeln!(text, "  {:<wn$} {:>ws$}  {}", v.name, v.size_text, class);
    }
    for n in &r.notes {
        let _ = writeln!(text, "note: {n}");
    }
    if let Some(h) = &r.handling {
        let _ = writeln!(
            text,
            "handling file ({}): valid\n  samples {}, duration {:.3} s, sample rate {:.3} Hz",
            match h.kind {
                FileKind::SteadyState => "steady-state",
                FileKind::Dynamic => "dynamic",
            },
            h.samples,
            h.duration_s,
            h.sample_rate_hz
        );
        let _ = writeln!(
            text,
            "  {:<8} {:>12} {:>12} {:>12}  unit",
            "channel", "min", "max", "mean"
        );
        for s in &h.channels {
            let _ = writeln!(
                text,
                "  {:<8} {:>12.5} {:>12.5} {:>12.5}  {}",
                s.name, s.min, s.max, s.mean, s.unit
            );
        }
        if let Some(k) = h.runs {
            let _ = writeln!(text, "  runs: {k}");
        }
        let _ = writeln!(
            text,
            "  peak steering-wheel rate {:.0} °/s, peak |a_y| {:.2} m/s²",
            h.peak_steering_rate_deg_s, h.peak_ay
        );
        for w in &h.warnings {
            let _ = writeln!(text, "  warning: {w}");
        }
        let _ = writeln!(text, "  mounting: {}", h.mounting_in_use);
        match &h.mounting {
            Some(m) => {
                for c in &m.corrections {
                    let _ = writeln!(text, "  corrected: {c}");
                }
                for u in &m.uncorrected {
                    let head = match u {
                        Uncorrected::Kinematics(_) => "warning",
                        _ => "uncorrected",
                    };
                    let _ = writeln!(text, "  {head}: {u}");
                }
                // A corrected record's kinematics (the uncorrected one's is listed above).
                if let Some(k) = m
                    .kinematics
                    .filter(|k| k.disagrees() && m.uncorrected.is_empty())
                {
                    let _ = writeln!(text, "  warning: {k}");
                }
            }
            None => {
                let _ = writeln!(text, "  corrections not shown: the file's name ends in no case of vehicle.toml (<test>_<case>.mat)");
            }
        }
    }
    text
}

/// Runs the command.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let vehicle_toml = g.data_dir.join("vehicle.toml");
    let vf = if vehicle_toml.exists() {
        Some(VehicleFile::load(&vehicle_toml)?)
    } else {
        None
    };
    let vehicle = vf.as_ref().map(|v| (v, vehicle_toml.as_path()));
    let mut r = inspect::inspect(&a.file, vehicle, &g.fits_dir, a.headers_only)?;
    let contract_error = r.contract_error.take();
    let out = Output {
        text: text(&r),
        json: to_json(&r)?,
    };
    match contract_error {
        // The listing helps to see what the file holds; the contract's error follows it.
        Some(e) => {
            super::print(g.json, &out);
            Err(e)
        }
        None => Ok(out),
    }
}
