//! Fit files `fits/<case>.toml`: one section per identification (`[meta]`, `[vehicle]`,
//! `[cornering]`, `[yaw_inertia]`, `[relaxation]`), each written without disturbing the
//! others. An update takes a lock file (created exclusively, so two `vdyn fit` processes on
//! the same case take turns), reads the current file, replaces its sections and writes the
//! result atomically (temp file + rename).

use crate::error::{Error, Result};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The fit file of a case.
pub fn path(fits_dir: &Path, case: &str) -> PathBuf {
    fits_dir.join(format!("{case}.toml"))
}

/// Reads a fit file as a TOML table.
pub fn read(path: &Path) -> Result<toml::Table> {
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::file(
            path,
            "fit file not found",
            "run `vdyn fit cornering --case <case>` first (or give --params FILE)",
        ),
        _ => Error::file(path, format!("cannot read ({e})"), "check its permissions"),
    })?;
    crate::io::config::parse_toml(path, &text)
}

/// A required section of a fit file, or an error naming the command that writes it.
pub fn section<'a>(
    t: &'a toml::Table,
    path: &Path,
    name: &str,
    command: &str,
) -> Result<&'a toml::Table> {
    t.get(name).and_then(|v| v.as_table()).ok_or_else(|| {
        Error::file(
            path,
            format!("no [{name}] section"),
            format!("run `{command}` first"),
        )
    })
}

/// A required number of a section.
pub fn number(sec: &toml::Table, path: &Path, section: &str, key: &str) -> Result<f64> {
    match sec.get(key) {
        Some(toml::Value::Float(f)) if f.is_finite() => Ok(*f),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        Some(v) => Err(Error::file(
            path,
            format!("[{section}] {key} = {v} is not a finite number"),
            "re-run the fit that writes it instead of editing the file",
        )),
        None => Err(Error::file(
            path,
            format!("[{section}] has no '{key}'"),
            "re-run the fit that writes this section",
        )),
    }
}

/// SHA-256 of a file, hex.
pub fn sha256(path: &Path) -> Result<String> {
    let bytes = crate::io::mat::read_bytes(path)?;
    Ok(format!("{:x}", Sha256::digest(&bytes)))
}

struct Lock(PathBuf);

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn lock(path: &Path) -> Result<Lock> {
    let lp = path.with_extension("toml.lock");
    if let Some(d) = lp.parent() {
        std::fs::create_dir_all(d).map_err(|e| {
            Error::file(d, format!("cannot create folder ({e})"), "check --fits-dir")
        })?;
    }
    let t0 = Instant::now();
    loop {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&lp)
        {
            Ok(_) => return Ok(Lock(lp)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                // A lock older than a minute is a leftover of a killed process.
                let stale = std::fs::metadata(&lp)
                    .and_then(|m| m.modified())
                    .map(|m| m.elapsed().unwrap_or_default() > Duration::from_secs(60))
                    .unwrap_or(false);
                if stale {
                    let _ = std::fs::remove_file(&lp);
                    continue;
                }
                if t0.elapsed() > Duration::from_secs(20) {
                    return Err(Error::file(
                        path,
                        "another vdyn process holds the fit file's lock",
                        format!(
                            "wait for it, or remove {} if no vdyn is running",
                            lp.display()
                        ),
                    ));
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(e) => {
                return Err(Error::file(
                    path,
                    format!("cannot lock ({e})"),
                    "check --fits-dir",
                ))
            }
        }
    }
}

/// Replaces the given sections of the fit file (creating it if needed), keeping the others,
/// and records `inputs` (file name → SHA-256) in `[meta]`.
pub fn update(
    path: &Path,
    case: &str,
    inputs: &[(String, String)],
    sections: Vec<(String, toml::Table)>,
) -> Result<()> {
    let _lock = lock(path)?;
    let mut t = if path.exists() {
        read(path)?
    } else {
        toml::Table::new()
    };
    let mut meta = t
        .get("meta")
        .and_then(|m| m.as_table())
        .cloned()
        .unwrap_or_default();
    meta.insert("case".into(), toml::Value::String(case.into()));
    meta.insert(
        "vdyn_version".into(),
        toml::Value::String(env!("CARGO_PKG_VERSION").into()),
    );
    let mut ins = meta
        .get("inputs")
        .and_then(|m| m.as_table())
        .cloned()
        .unwrap_or_default();
    for (f, h) in inputs {
        ins.insert(f.clone(), toml::Value::String(h.clone()));
    }
    meta.insert("inputs".into(), toml::Value::Table(ins));
    t.insert("meta".into(), toml::Value::Table(meta));
    for (name, s) in sections {
        t.insert(name, toml::Value::Table(s));
    }
    let text = format!(
        "# vdyn fit file: one section per identification, written by `vdyn fit`.\n{}",
        toml::to_string(&t).map_err(|e| Error::Internal(format!("fit file: {e}")))?
    );
    crate::io::atomic::write_str(path, &text)
}

/// Converts a serialisable value to a TOML table (NaN and infinities dropped: TOML readers
/// elsewhere may not accept them).
pub fn to_table<T: serde::Serialize>(v: &T) -> Result<toml::Table> {
    let j = serde_json::to_value(v).map_err(|e| Error::Internal(format!("fit file: {e}")))?;
    fn conv(v: &serde_json::Value) -> Option<toml::Value> {
        Some(match v {
            serde_json::Value::Null => return None,
            serde_json::Value::Bool(b) => toml::Value::Boolean(*b),
            serde_json::Value::Number(n) => {
                if let Some(i) = n.as_i64() {
                    toml::Value::Integer(i)
                } else {
                    let f = n.as_f64()?;
                    if !f.is_finite() {
                        return None;
                    }
                    toml::Value::Float(f)
                }
            }
            serde_json::Value::String(s) => toml::Value::String(s.clone()),
            serde_json::Value::Array(a) => toml::Value::Array(a.iter().filter_map(conv).collect()),
            serde_json::Value::Object(o) => toml::Value::Table(
                o.iter()
                    .filter_map(|(k, v)| conv(v).map(|x| (k.clone(), x)))
                    .collect(),
            ),
        })
    }
    match conv(&j) {
        Some(toml::Value::Table(t)) => Ok(t),
        _ => Err(Error::Internal("fit file: not a table".into())),
    }
}
