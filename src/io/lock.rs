//! Advisory locks between vdyn processes: an exclusive `flock` on a lock file, held while
//! the returned [`Lock`] lives and released when its handle closes, also when the process
//! dies (so no lock is ever left behind). The lock file itself stays: deleting it would let
//! a second process lock a new file while a third still holds the old one.
//!
//! The lock file is opened with `O_NOFOLLOW`: a symbolic link in its place is refused, never
//! followed (a link must not make vdyn create or lock a file outside its folders).
//!
//! Two locks exist: `<case>.toml.lock` beside a fit file, for its read-modify-write
//! ([`crate::io::fitfile`]), and `.vdyn.lock` in the results folder ([`results`]), taken by a
//! command at its first write there and held until it ends ([`guard_results`]), so that two
//! reports into one folder take turns and the folder holds one coherent set.

use crate::error::{Error, Result};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A held lock; dropping it releases the lock.
#[derive(Debug)]
pub struct Lock {
    _file: std::fs::File,
    /// The lock file.
    pub path: PathBuf,
}

/// The lock file of the results folder.
pub const RESULTS_LOCK: &str = ".vdyn.lock";

/// Locks `lock_path` (created in its folder, which must exist), waiting up to `wait` for
/// another process to release it. `what` names the thing locked in the messages.
pub fn acquire(lock_path: &Path, what: &Path, wait: Duration) -> Result<Lock> {
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(lock_path)
        .map_err(|e| {
            if e.raw_os_error() == Some(libc::ELOOP) {
                Error::file(
                    lock_path,
                    "the lock file is a symbolic link, which vdyn does not follow",
                    "remove the link (vdyn creates the lock file itself)",
                )
            } else {
                Error::file(
                    lock_path,
                    format!("cannot open the lock ({e})"),
                    "check the folder and its permissions",
                )
            }
        })?;
    let t0 = Instant::now();
    loop {
        match f.try_lock() {
            Ok(()) => {
                return Ok(Lock {
                    _file: f,
                    path: lock_path.to_path_buf(),
                })
            }
            Err(std::fs::TryLockError::WouldBlock) => {
                if t0.elapsed() > wait {
                    return Err(Error::file(
                        what,
                        format!(
                            "another vdyn process has held its lock ({}) for {} s",
                            lock_path.display(),
                            wait.as_secs()
                        ),
                        "wait for it to finish, then run the command again",
                    ));
                }
                std::thread::sleep(Duration::from_millis(5));
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(Error::file(
                    lock_path,
                    format!("cannot lock ({e})"),
                    "use a folder on a local file system",
                ))
            }
        }
    }
}

/// Creates `dir` when needed, or an error naming it.
pub fn create_folder(dir: &Path, option: &str) -> Result<()> {
    if dir.is_dir() {
        return Ok(());
    }
    if std::fs::symlink_metadata(dir).is_ok() {
        return Err(Error::file(
            dir,
            "exists and is not a folder",
            format!("give {option} a folder"),
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        Error::file(
            dir,
            format!("cannot create folder ({e})"),
            format!("check {option} and its permissions"),
        )
    })
}

/// Locks the results folder `dir` (created when needed) for the writes of one command;
/// a second command waits for the first, up to `wait`.
pub fn results(dir: &Path, wait: Duration) -> Result<Lock> {
    create_folder(dir, "--results-dir")?;
    acquire(&dir.join(RESULTS_LOCK), dir, wait)
}

/// The results folder of this process, its wait and, once taken, its lock.
struct Guarded {
    dir: PathBuf,
    wait: Duration,
    lock: Option<Lock>,
}

static GUARDED: std::sync::Mutex<Option<Guarded>> = std::sync::Mutex::new(None);

/// Declares the results folder of this process: the first write below it
/// ([`before_write`]) takes its lock, held until the process ends, so that a command that
/// fails before writing a result creates nothing (not even the folder), and two commands
/// that write results take turns for their whole set.
pub fn guard_results(dir: &Path, wait: Duration) {
    *GUARDED.lock().unwrap_or_else(|p| p.into_inner()) = Some(Guarded {
        dir: dir.to_path_buf(),
        wait,
        lock: None,
    });
}

/// Called by every atomic write before it writes `path`: takes the results folder's lock
/// when `path` lies below it and the lock is not yet held.
pub fn before_write(path: &Path) -> Result<()> {
    let mut g = GUARDED.lock().unwrap_or_else(|p| p.into_inner());
    let Some(guarded) = g.as_mut() else {
        return Ok(());
    };
    if guarded.lock.is_none() && path.starts_with(&guarded.dir) {
        guarded.lock = Some(results(&guarded.dir, guarded.wait)?);
    }
    Ok(())
}
