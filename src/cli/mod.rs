//! The command line: arguments into typed options, one call into [`crate::study`] per
//! command, output as a readable table or as the JSON of the typed result, then figures. No
//! numerics here.

mod fit;
mod frf;
mod halfcar;
mod inspect;
mod report;
mod sim;
mod synth;
mod tyre;

use crate::error::{Error, Result};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// vdyn — vehicle-dynamics parameter identification and simulation.
///
/// Identifies half-car, single-track and brush-tyre model parameters from MATLAB .mat
/// measurements, writes them to fits/<case>.toml, and runs the models with them.
#[derive(Parser, Debug)]
#[command(name = "vdyn", version, about, long_about = None)]
pub struct Cli {
    /// Folder with vehicle.toml, halfcar.toml, brush.toml and the measurement files.
    #[arg(long, global = true, default_value = "data")]
    pub data_dir: PathBuf,
    /// Folder where fitted parameter sets (<case>.toml) are read and written.
    #[arg(long, global = true, default_value = "fits")]
    pub fits_dir: PathBuf,
    /// Folder where figures and reports are written.
    #[arg(long, global = true, default_value = "results")]
    pub results_dir: PathBuf,
    /// Print the numbers as JSON on stdout instead of a table.
    #[arg(long, global = true)]
    pub json: bool,
    /// Also write every figure as PNG beside its SVG.
    #[arg(long, global = true)]
    pub png: bool,
    /// Refuse (exit 2) to use a fit file whose inputs changed since the fit, instead of
    /// warning: a measurement file whose SHA-256 differs from `[meta.inputs]`, or a vehicle.toml
    /// value that differs from `[vehicle]`.
    #[arg(long, global = true)]
    pub strict: bool,
    /// Largest size one MAT file may hold or inflate to, e.g. 512MiB, 2GiB (default 2GiB, or
    /// [limits] max_input_bytes of vehicle.toml).
    #[arg(long, global = true, value_parser = parse_size)]
    pub max_input: Option<u64>,
    /// Largest number of elements of one MAT variable (default 50000000, or [limits]
    /// max_samples of vehicle.toml).
    #[arg(long, global = true)]
    pub max_samples: Option<u64>,
    #[command(subcommand)]
    pub command: Command,
}

/// The command groups.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// List a MAT file's variables and validate a handling file against the data contract.
    ///
    /// A file that fails the contract is listed, then its one-line error follows (exit 2).
    Inspect(inspect::Args),
    /// Regenerate the synthetic sample data with the virtual proving ground (a nonlinear
    /// reference vehicle and an ISO 8608 road); writes the .mat files and truth.toml.
    ///
    /// A car that cannot drive the standard programme is driven to its limits, each
    /// departure printed and recorded in truth.toml, or refused (exit 2, nothing written).
    Synth(synth::Args),
    /// Identify model parameters from measurements and write them to fits/<case>.toml.
    Fit(fit::Args),
    /// The brush tyre model: contact length, forces at given slips, characteristics.
    Tyre(tyre::Args),
    /// The half-car ride model: parameters, flat road, road step, measured road, modes.
    Halfcar(halfcar::Args),
    /// Measured road profiles: PSD, ISO 8608 class, IRI.
    Road(halfcar::RoadArgs),
    /// Eigenvalues, natural frequencies and damping of the single-track models against speed.
    Eigen(frf::EigenArgs),
    /// Simulate the manoeuvres with the fitted models against the measurement.
    Sim(sim::Args),
    /// Run the whole study on the data folder and write results/index.html, report.md and
    /// summary.json (and fits/<case>.toml).
    Report(report::Args),
    /// Print a shell-completion script, e.g. `vdyn completions bash > ~/.local/share/bash-completion/completions/vdyn`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// Global options every command sees.
#[derive(Clone, Debug)]
pub struct Globals {
    /// Input folder.
    pub data_dir: PathBuf,
    /// Fit-file folder.
    pub fits_dir: PathBuf,
    /// Output folder.
    pub results_dir: PathBuf,
    /// JSON output.
    pub json: bool,
    /// PNG figures too.
    pub png: bool,
}

impl Globals {
    /// The study's folders.
    pub fn folder(&self) -> crate::study::Folder {
        crate::study::Folder {
            data_dir: self.data_dir.clone(),
            fits_dir: self.fits_dir.clone(),
        }
    }
}

/// The JSON of a typed result.
pub fn to_json<T: serde::Serialize>(v: &T) -> Result<serde_json::Value> {
    serde_json::to_value(v).map_err(|e| Error::Internal(format!("json: {e}")))
}

/// What a command prints: a human-readable text and the same numbers as JSON.
pub struct Output {
    /// Table / text for a terminal.
    pub text: String,
    /// Machine-readable numbers.
    pub json: serde_json::Value,
}

/// A clap value parser for a fraction in [0, max).
fn fraction(max: f64) -> impl Fn(&str) -> std::result::Result<f64, String> + Clone {
    move |s: &str| match s.trim().parse::<f64>() {
        Ok(v) if (0.0..max).contains(&v) => Ok(v),
        Ok(v) => Err(format!("{v} is not in [0, {max})")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

/// Parses a byte count: a number with an optional unit (B, kB, MB, GB, KiB, MiB, GiB).
fn parse_size(s: &str) -> std::result::Result<u64, String> {
    let t = s.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let v: f64 = num
        .parse()
        .map_err(|_| format!("'{s}' is not a size: give e.g. 512MiB or 2GiB"))?;
    let k = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "kb" => 1e3,
        "mb" => 1e6,
        "gb" => 1e9,
        "kib" => 1024.0,
        "mib" => 1024.0 * 1024.0,
        "gib" => 1024.0 * 1024.0 * 1024.0,
        u => {
            return Err(format!(
                "unknown unit '{u}': use B, kB, MB, GB, KiB, MiB or GiB"
            ))
        }
    };
    let n = v * k;
    if !(n.is_finite() && (1.0..1.8e19).contains(&n)) {
        return Err(format!("'{s}' is out of range"));
    }
    Ok(n as u64)
}

/// The reading limits: the defaults, then `[limits]` of vehicle.toml, then the options.
fn set_limits(cli: &Cli) {
    use crate::io::mat::{self, Limits};
    let mut l = Limits::default();
    let vt = cli.data_dir.join("vehicle.toml");
    if let Ok(vf) = crate::io::config::VehicleFile::load(&vt) {
        if let Some(s) = vf.limits {
            l.max_input_bytes = s.max_input_bytes.unwrap_or(l.max_input_bytes);
            l.max_samples = s.max_samples.unwrap_or(l.max_samples);
        }
    }
    l.max_input_bytes = cli.max_input.unwrap_or(l.max_input_bytes);
    l.max_samples = cli.max_samples.unwrap_or(l.max_samples);
    mat::set_limits(l);
}

/// How long a command waits for another vdyn that writes the same results folder.
const RESULTS_LOCK_WAIT: std::time::Duration = std::time::Duration::from_secs(600);

/// Runs one command as one transaction of its outputs: the results folder locked from the
/// command's first write there to its end, the fit files written last and only when the
/// command succeeded ([`crate::io::fitfile::Transaction`]), the fits it uses
/// checked against the data folder ([`crate::io::fitfile_stale`]), and the temporary files
/// that dead processes left in its folders removed first.
fn run(cli: Cli) -> Result<Output> {
    use crate::io::{fitfile, fitfile_stale, lock};
    // `fit frf` refits the random-steer record: its change is no reason to warn.
    let refreshing = match &cli.command {
        Command::Fit(fit::Args {
            what: fit::What::Frf(_),
        }) => vec!["pseudo_random_".to_string()],
        _ => Vec::new(),
    };
    fitfile_stale::set_use_policy(fitfile_stale::UsePolicy {
        data_dir: cli.data_dir.clone(),
        strict: cli.strict,
        refreshing,
    });
    lock::guard_results(&cli.results_dir, RESULTS_LOCK_WAIT);
    for dir in [&cli.fits_dir, &cli.results_dir, &cli.data_dir] {
        crate::io::atomic::clear_dead_temps_at_start(dir);
    }
    let tx = fitfile::Transaction::begin();
    let out = dispatch(cli)?;
    tx.commit()?;
    Ok(out)
}

fn dispatch(cli: Cli) -> Result<Output> {
    set_limits(&cli);
    let g = Globals {
        data_dir: cli.data_dir,
        fits_dir: cli.fits_dir,
        results_dir: cli.results_dir,
        json: cli.json,
        png: cli.png,
    };
    match cli.command {
        Command::Inspect(a) => inspect::exec(&g, a),
        Command::Synth(a) => synth::exec(&g, a),
        Command::Fit(a) => fit::exec(&g, a),
        Command::Tyre(a) => tyre::exec(&g, a),
        Command::Halfcar(a) => halfcar::exec(&g, a),
        Command::Road(a) => halfcar::road_exec(&g, a),
        Command::Eigen(a) => frf::eigen_exec(&g, a),
        Command::Sim(a) => sim::exec(&g, a),
        Command::Report(a) => report::exec(&g, a),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut out = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "vdyn", &mut out);
            Ok(Output {
                text: String::from_utf8_lossy(&out).into_owned(),
                json: serde_json::json!({ "shell": shell.to_string() }),
            })
        }
    }
}

/// Runs vdyn with the process arguments; returns the exit code.
pub fn main() -> i32 {
    crate::io::atomic::install_signal_handlers();
    std::panic::set_hook(Box::new(|info| {
        let loc = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        eprintln!("error: internal error{loc}: {msg} — this is a bug in vdyn, please report it");
    }));
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind::*;
            return match e.kind() {
                DisplayHelp | DisplayVersion | DisplayHelpOnMissingArgumentOrSubcommand => {
                    let _ = e.print();
                    if e.kind() == DisplayHelpOnMissingArgumentOrSubcommand {
                        2
                    } else {
                        0
                    }
                }
                _ => {
                    // Clap's whole message: the error, its tips ("a similar argument exists")
                    // and the usage line.
                    if json_requested() {
                        let text = e.render().to_string();
                        let first = text.lines().next().unwrap_or("bad usage");
                        let first = first.strip_prefix("error: ").unwrap_or(first);
                        let hint: Vec<&str> = text
                            .lines()
                            .skip(1)
                            .map(str::trim)
                            .filter(|l| !l.is_empty())
                            .collect();
                        eprintln!(
                            "{}",
                            serde_json::json!({"error": first, "file": null, "hint": hint.join(" ")})
                        );
                    } else {
                        let _ = e.print();
                    }
                    2
                }
            };
        }
    };
    let json = cli.json;
    let result = std::panic::catch_unwind(move || run(cli));
    for w in crate::io::fitfile_stale::take_warnings() {
        if json {
            eprintln!("{}", serde_json::json!({ "warning": w }));
        } else {
            eprintln!("warning: {w}");
        }
    }
    match result {
        Ok(Ok(out)) => {
            print(json, &out);
            0
        }
        Ok(Err(e)) => {
            if json {
                eprintln!("{}", error_json(&e));
            } else {
                eprintln!("error: {}", one_line(&e));
            }
            e.exit_code()
        }
        Err(_) => 1,
    }
}

/// Writes a command's output to stdout, as JSON with `json`. A closed pipe (`vdyn … | head`)
/// is not an error of vdyn's: the write's failure is ignored.
fn print(json: bool, out: &Output) {
    use std::io::Write;
    let mut so = std::io::stdout().lock();
    let _ = if json {
        writeln!(
            so,
            "{}",
            serde_json::to_string_pretty(&out.json).unwrap_or_else(|_| "{}".into())
        )
    } else {
        write!(so, "{}", out.text)
    };
    let _ = so.flush();
}

/// True when the process arguments ask for JSON output (also for errors clap reports
/// before the arguments are parsed).
fn json_requested() -> bool {
    std::env::args_os().skip(1).any(|a| a == "--json")
}

/// An error as one JSON object: `{"error": what, "file": the file or option, "hint": what
/// to do}` (file and hint null where the error has none).
fn error_json(e: &Error) -> serde_json::Value {
    match e {
        Error::Input {
            source_name,
            what,
            todo,
        } => serde_json::json!({"error": what, "file": source_name, "hint": todo}),
        Error::Usage(m) => {
            serde_json::json!({"error": m, "file": null, "hint": "see `vdyn --help`"})
        }
        Error::Internal(m) => serde_json::json!({
            "error": format!("internal error: {m}"),
            "file": null,
            "hint": "this is a bug in vdyn, please report it"
        }),
    }
}

fn one_line(e: &Error) -> String {
    e.to_string().replace('\n', " ")
}
