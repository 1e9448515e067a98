//! `vdyn report`: runs the whole study ([`crate::study::all`]), writes the fit files and
//! renders results/index.html, report.md and summary.json ([`crate::report`]).

use super::{to_json, Globals, Output};
use crate::error::Result;
use crate::study::all::StudyOptions;
use std::time::Instant;

/// Arguments of `vdyn report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Load cases (default: every case of vehicle.toml, in its order).
    #[arg(long)]
    pub case: Vec<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the time of every stage.
    #[arg(long)]
    pub timings: bool,
    /// Threads (default: the machine's cores): part 1 and each case's handling chain are
    /// shared out over them, then the figures. The output is the same byte for byte.
    #[arg(long)]
    pub jobs: Option<usize>,
}

fn bar(n: u64, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let b =
        indicatif::ProgressBar::with_draw_target(Some(n), indicatif::ProgressDrawTarget::stderr());
    if let Ok(s) = indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}") {
        b.set_style(s);
    }
    b
}

/// Runs `vdyn report`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let folder = g.folder();
    let jobs = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if jobs == 0 {
        return Err(crate::error::Error::input(
            "--jobs",
            "0 threads",
            "give at least 1",
        ));
    }
    let opts = StudyOptions {
        cases: a.case.clone(),
        jobs,
        ..StudyOptions::default()
    };
    let pb = bar(9, a.quiet);
    let t0 = Instant::now();
    let mut times: Vec<(String, f64)> = Vec::new();
    let mut stage = |name: &str, d: std::time::Duration| {
        times.push((name.into(), d.as_secs_f64()));
        pb.set_message(name.to_string());
        pb.inc(1);
    };
    let w = crate::report::run(&folder, &opts, &g.results_dir, g.png, &mut stage)?;
    pb.finish_and_clear();
    let total = t0.elapsed().as_secs_f64();
    let mut text = format!("wrote {}, {}, {}\n", w.index, w.markdown, w.summary);
    if w.case_pages > 0 {
        text.push_str(&format!(
            "wrote {} case pages in {}\n",
            w.case_pages,
            g.results_dir.join("cases").display()
        ));
    }
    if a.timings {
        for (n, t) in &times {
            text.push_str(&format!("  {:>8.1} ms  {n}\n", 1e3 * t));
        }
        text.push_str(&format!("  {:>8.1} ms  total\n", 1e3 * total));
    }
    Ok(Output {
        text,
        json: to_json(&w)?,
    })
}
