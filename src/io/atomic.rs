//! Atomic file writes: a temporary file with a unique name in the same folder, written,
//! then renamed over the target, so that a reader never sees half a file and an interrupted
//! run leaves the old file in place. The temporary name `.<name>.<pid>-<n>-<nanos>.tmp`
//! holds the process id, a per-process counter and the time, and is created exclusively,
//! so that two writers (threads or processes) never share one.
//!
//! Durability is chosen per file ([`Durability`]): fit files, the three report documents
//! (index.html, report.md, summary.json), generated data and exports are [`write`]n
//! durably (the temporary file fsynced before the rename, the folder after it, so that a
//! power loss after the call returns keeps the new file); figures and case pages, which any
//! report regenerates, are [`write_fast`] (atomic, no fsync).
//!
//! What is kept and refused:
//! - an existing target keeps its permission bits (a fit file of mode 0600 stays 0600);
//! - a target that exists but is not a regular file (a device, a FIFO, a folder) is refused
//!   rather than replaced;
//! - [`write_export`] (the user's `--export FILE`) also requires the folder to exist;
//! - the temporary files of processes that no longer run (killed with `kill -9`, or a power
//!   loss) are removed before this process first writes into a folder (and by the `vdyn`
//!   binary at its start, [`clear_dead_temps_at_start`], from its fits, results and data
//!   folders);
//! - with [`install_signal_handlers`] (the `vdyn` binary calls it first), SIGINT, SIGTERM
//!   and SIGHUP remove this process's temporary files before it exits (code 128 + signal),
//!   and SIGXFSZ (a `ulimit -f` reached) turns into a failed write, an error line and the
//!   temporary file removed, instead of a kill.

use crate::error::{Error, Result};
use std::collections::{BTreeSet, HashSet};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Whether a write is fsynced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Durability {
    /// fsync the file before the rename and the folder after it.
    Durable,
    /// Atomic, but left to the operating system's write-back.
    Fast,
}

/// Writes `bytes` to `path` atomically and durably, creating the parent folder when needed.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    commit(path, bytes, Durability::Durable, true)
}

/// Writes a string atomically and durably.
pub fn write_str(path: &Path, text: &str) -> Result<()> {
    write(path, text.as_bytes())
}

/// Writes `bytes` atomically without fsync (figures, case pages: anything a report
/// regenerates), creating the parent folder when needed.
pub fn write_fast(path: &Path, bytes: &[u8]) -> Result<()> {
    commit(path, bytes, Durability::Fast, true)
}

/// Writes a string atomically without fsync.
pub fn write_fast_str(path: &Path, text: &str) -> Result<()> {
    write_fast(path, text.as_bytes())
}

/// Writes a file the user named (`--export FILE`): durably, to a regular file or a new
/// one, in a folder that must exist.
pub fn write_export(path: &Path, bytes: &[u8]) -> Result<()> {
    commit(path, bytes, Durability::Durable, false)
}

/// The temporary files this process has created and not yet renamed, and whether a signal
/// has begun the exit (after which no new one is created).
struct Registry {
    temps: BTreeSet<PathBuf>,
    exiting: bool,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    temps: BTreeSet::new(),
    exiting: false,
});

fn registry() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(|p| p.into_inner())
}

/// Folders already cleared of dead processes' temporary files by this process.
static CLEARED: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

/// Catches SIGINT, SIGTERM and SIGHUP (remove this process's temporary files, then exit
/// with 128 + the signal) and SIGXFSZ (a write past `ulimit -f` then fails with an error
/// instead of killing the process). Call once, early; later calls do nothing.
pub fn install_signal_handlers() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let Ok(mut signals) =
            signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP, SIGXFSZ])
        else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("vdyn-signals".into())
            .spawn(move || {
                for sig in signals.forever() {
                    if sig == SIGXFSZ {
                        continue;
                    }
                    // Held until the exit: no writer creates a temporary file after this.
                    let mut r = registry();
                    r.exiting = true;
                    for t in std::mem::take(&mut r.temps) {
                        let _ = std::fs::remove_file(&t);
                    }
                    std::process::exit(128 + sig);
                }
            });
    });
}

/// True when a temporary file name of [`commit`]'s form belongs to a process that no
/// longer runs.
pub fn is_dead_temp(name: &str) -> bool {
    let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
        return false;
    };
    let Some((_, tail)) = stem.rsplit_once('.') else {
        return false;
    };
    let mut parts = tail.split('-');
    let (Some(pid), Some(n), Some(nanos), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return false;
    };
    let (Ok(pid), true, true) = (
        pid.parse::<i32>(),
        n.bytes().all(|b| b.is_ascii_digit()) && !n.is_empty(),
        nanos.bytes().all(|b| b.is_ascii_hexdigit()) && !nanos.is_empty(),
    ) else {
        return false;
    };
    pid > 0 && pid as u32 != std::process::id() && !alive(pid)
}

/// True while a process of this id runs (or exists but belongs to someone else).
fn alive(pid: i32) -> bool {
    // SAFETY: kill with signal 0 sends nothing; it only checks that the process exists.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// Removes the temporary files of dead processes from `dir`, once per folder and process;
/// returns how many were removed.
pub fn clear_dead_temps(dir: &Path) -> usize {
    {
        let mut c = CLEARED.lock().unwrap_or_else(|p| p.into_inner());
        if !c.get_or_insert_with(HashSet::new).insert(dir.to_path_buf()) {
            return 0;
        }
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut n = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let regular = e.file_type().is_ok_and(|t| t.is_file());
        if regular && is_dead_temp(&name) && std::fs::remove_file(e.path()).is_ok() {
            n += 1;
        }
    }
    n
}

/// [`clear_dead_temps`] of `dir` and of the folders directly in it (what a command does
/// at its start for its fit, results and data folders); returns how many were removed.
pub fn clear_dead_temps_at_start(dir: &Path) -> usize {
    let mut n = clear_dead_temps(dir);
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                n += clear_dead_temps(&e.path());
            }
        }
    }
    n
}

/// What an existing target is, when it is not a regular file (None: absent or regular, or
/// a symbolic link, which the rename replaces).
fn not_regular(path: &Path) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    let t = std::fs::symlink_metadata(path).ok()?.file_type();
    if t.is_file() || t.is_symlink() {
        None
    } else if t.is_dir() {
        Some("a folder")
    } else if t.is_fifo() {
        Some("a FIFO")
    } else if t.is_block_device() || t.is_char_device() {
        Some("a device")
    } else {
        Some("not a regular file")
    }
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn commit(path: &Path, bytes: &[u8], durability: Durability, create_parent: bool) -> Result<()> {
    crate::io::lock::before_write(path)?;
    let dir = folder_of(path);
    if create_parent {
        std::fs::create_dir_all(&dir).map_err(|e| {
            Error::file(
                &dir,
                format!("cannot create folder ({e})"),
                "check the path and its permissions",
            )
        })?;
    } else if !dir.is_dir() {
        return Err(Error::file(
            path,
            format!("folder {} does not exist", dir.display()),
            "create it first, or give a file in an existing folder",
        ));
    }
    if let Some(kind) = not_regular(path) {
        return Err(Error::file(
            path,
            format!("is {kind}, not a regular file"),
            "give the path of a regular file (vdyn never replaces anything else)",
        ));
    }
    clear_dead_temps(&dir);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "out".into());
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let tmp = dir.join(format!(
        ".{name}.{}-{n}-{nanos:08x}.tmp",
        std::process::id()
    ));
    let mode = std::fs::metadata(path)
        .ok()
        .filter(|m| m.is_file())
        .map(|m| m.permissions());
    let result = (|| -> std::io::Result<()> {
        let mut f = {
            // Registered and created under the registry's lock, so that a signal either
            // finds the file to remove or stops its creation.
            let mut r = registry();
            if r.exiting {
                return Err(std::io::Error::other("vdyn is exiting on a signal"));
            }
            r.temps.insert(tmp.clone());
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp)?
        };
        if let Some(p) = &mode {
            f.set_permissions(p.clone())?;
        }
        f.write_all(bytes)?;
        if durability == Durability::Durable {
            f.sync_all()?;
        }
        drop(f);
        std::fs::rename(&tmp, path)?;
        registry().temps.remove(&tmp);
        // The rename is durable once the folder's entry is on disk.
        if durability == Durability::Durable {
            std::fs::File::open(&dir)?.sync_all()?;
        }
        Ok(())
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        registry().temps.remove(&tmp);
        Error::file(
            path,
            format!("cannot write file ({e})"),
            "check the folder's permissions and free space",
        )
    })
}
