//! Staleness of a fit file: are the inputs it was fitted from still the inputs of the data
//! folder? A fit file records in `[meta.inputs]` the SHA-256 of every measurement file it
//! was fitted from, and in `[vehicle]` the axle masses, wheelbase and steering ratio of
//! vehicle.toml it used. Before a command uses a fit (`sim`, `eigen`, `fit frf`,
//! `fit timedomain`: every [`FitFile::load`]), both are compared with the data folder:
//!
//! - a measurement file whose SHA-256 differs, or that is gone, makes the fit stale;
//! - a `[vehicle]` value that differs from vehicle.toml's case makes it stale;
//! - each stale input is named with the command that refreshes it, once per file and
//!   command: a warning by default, with `--strict` an error (exit 2).
//!
//! `vdyn report` recomputes every section from the inputs, so its fits are fresh by
//! construction. The check runs only when the command set a [`UsePolicy`] (the `vdyn`
//! binary always does; a library caller without one is not checked).

use crate::error::{Error, Result};
use crate::io::fitfile::FitFile;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// What the fit files a command uses are checked against.
#[derive(Clone, Debug)]
pub struct UsePolicy {
    /// The data folder whose files the recorded hashes are compared with.
    pub data_dir: PathBuf,
    /// A stale fit is an error (`--strict`) rather than a warning.
    pub strict: bool,
    /// Name prefixes of the inputs the command itself refits (`pseudo_random_` for
    /// `vdyn fit frf`): their change is what the command is run for, not a stale fit.
    pub refreshing: Vec<String>,
}

struct State {
    policy: Option<UsePolicy>,
    checked: BTreeSet<PathBuf>,
    warnings: Vec<String>,
}

static STATE: Mutex<State> = Mutex::new(State {
    policy: None,
    checked: BTreeSet::new(),
    warnings: Vec::new(),
});

fn state() -> std::sync::MutexGuard<'static, State> {
    STATE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Sets the policy of this command (and forgets which files were checked).
pub fn set_use_policy(p: UsePolicy) {
    let mut s = state();
    s.policy = Some(p);
    s.checked.clear();
}

/// The staleness warnings gathered so far, for the command to print (stderr), emptied.
pub fn take_warnings() -> Vec<String> {
    std::mem::take(&mut state().warnings)
}

/// One input that changed since the fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Stale {
    /// The input: a file name of the data folder, or `vehicle.toml [cases.<case>] <key>`.
    pub input: String,
    /// What changed.
    pub what: String,
    /// The command that refreshes the sections fitted from it, in backticks.
    pub refresh: String,
}

/// The command that refreshes the sections of `case` fitted from `input` (the file names
/// of [`crate::io::handling`]'s tests).
pub fn refresh_command(case: &str, input: &str) -> String {
    if input.starts_with("pseudo_random_") {
        format!("`vdyn fit frf --case {case} --relaxation`")
    } else if input.starts_with("steady_state_circular_") || input.starts_with("vehicle.toml") {
        format!("`vdyn fit cornering --case {case}`, then `vdyn fit axle --case {case}` and `vdyn fit frf --case {case} --relaxation` (or `vdyn report`)")
    } else {
        "`vdyn report`".into()
    }
}

fn short(h: &str) -> &str {
    h.get(..12).unwrap_or(h)
}

/// The inputs of `fit` that differ from the data folder `data_dir`.
pub fn stale_inputs(fit: &FitFile, data_dir: &Path) -> Vec<Stale> {
    let case = &fit.meta.case;
    let mut out = Vec::new();
    for (name, recorded) in &fit.meta.inputs {
        // Only a plain file name of the data folder is looked up.
        if Path::new(name)
            .file_name()
            .map(|n| n.to_string_lossy() == name.as_str())
            != Some(true)
        {
            continue;
        }
        let what = match crate::io::fitfile::sha256(&data_dir.join(name)) {
            Ok(now) if &now == recorded => continue,
            Ok(now) => format!(
                "{name} changed since the fit (SHA-256 {}… recorded, {}… now)",
                short(recorded),
                short(&now)
            ),
            Err(_) => format!("{name} is not in {} any more", data_dir.display()),
        };
        out.push(Stale {
            input: name.clone(),
            what,
            refresh: refresh_command(case, name),
        });
    }
    if let Some(v) = &fit.vehicle {
        let vt = data_dir.join("vehicle.toml");
        let now = crate::io::config::VehicleFile::load(&vt)
            .ok()
            .and_then(|vf| vf.case(&vt, case).ok());
        if let Some(now) = now {
            let pairs = [
                ("front_axle_mass", v.front_axle_mass, now.front_axle_mass),
                ("rear_axle_mass", v.rear_axle_mass, now.rear_axle_mass),
                ("wheelbase", v.wheelbase, now.wheelbase),
                ("steering_ratio", v.steering_ratio, now.steering_ratio),
            ];
            for (key, fitted, current) in pairs {
                // The fit copies these values: any difference beyond rounding is a change.
                if (fitted - current).abs() > 1e-9 * current.abs().max(1.0) {
                    let input = format!("vehicle.toml {key}");
                    out.push(Stale {
                        what: format!("{input} of case {case} is {current}, the fit used {fitted}"),
                        refresh: refresh_command(case, &input),
                        input,
                    });
                }
            }
        }
    }
    out
}

/// The check of [`FitFile::load`]: nothing without a policy or for a file already checked
/// by this command; else a warning per stale input, or with `strict` an error naming the
/// first.
pub(crate) fn check_use(path: &Path, fit: &FitFile) -> Result<()> {
    let policy = {
        let mut s = state();
        let Some(p) = s.policy.clone() else {
            return Ok(());
        };
        if !s.checked.insert(path.to_path_buf()) {
            return Ok(());
        }
        p
    };
    let mut stale = stale_inputs(fit, &policy.data_dir);
    stale.retain(|st| {
        !policy
            .refreshing
            .iter()
            .any(|r| st.input.starts_with(r.as_str()))
    });
    if let (true, Some(first)) = (policy.strict, stale.first()) {
        // Checked again by a later load of this command.
        state().checked.remove(path);
        return Err(Error::file(
            path,
            format!("stale fit: {}", first.what),
            format!(
                "refresh it with {} (or drop --strict to use it anyway)",
                first.refresh
            ),
        ));
    }
    let mut s = state();
    for st in stale {
        s.warnings.push(format!(
            "{} is stale: {}; refresh it with {}",
            path.display(),
            st.what,
            st.refresh
        ));
    }
    Ok(())
}
