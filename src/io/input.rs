//! Opening an input file: regular files only, read through a bounded reader.
//!
//! Every file vdyn reads (vehicle.toml, halfcar.toml, brush.toml, fit files, MAT files, road
//! and tyre-curve files) comes through [`read_bounded`]:
//!
//! 1. the path is resolved (symlinks followed to their target) and the target's type
//!    checked: a FIFO, a character or block device, a socket or a directory is refused with
//!    "… is a FIFO, not a regular file", before anything is opened (opening a FIFO would
//!    wait for a writer for ever, and `/dev/zero` never ends);
//! 2. the file is opened non-blocking (so that a FIFO swapped in between the check and the
//!    open cannot hang it either) and its type checked again on the open handle;
//! 3. it is read through `Read::take(limit + 1)`: the size in the metadata is never trusted,
//!    and a file that grows while it is read, or lies about its size, stops at the limit.

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// Why a bounded read failed.
#[derive(Debug)]
pub enum ReadError {
    /// The operating system's error (not found, permission denied, ...).
    Io(std::io::Error),
    /// The path (or the target of its symlink) is not a regular file: its kind in words.
    NotRegular(&'static str),
    /// The file holds more than the limit: at least `at_least` bytes.
    TooLarge {
        /// Bytes read before the reader stopped (limit + 1).
        at_least: u64,
    },
}

impl From<std::io::Error> for ReadError {
    fn from(e: std::io::Error) -> Self {
        ReadError::Io(e)
    }
}

/// The kind of a file that is not regular, in words ("a FIFO", "a character device", …);
/// None for a regular file.
pub fn irregular_kind(ft: std::fs::FileType) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_file() {
        None
    } else if ft.is_fifo() {
        Some("a FIFO")
    } else if ft.is_char_device() {
        Some("a character device")
    } else if ft.is_block_device() {
        Some("a block device")
    } else if ft.is_socket() {
        Some("a socket")
    } else if ft.is_dir() {
        Some("a directory")
    } else {
        Some("not a file")
    }
}

/// Opens `path` for reading if it (or its symlink's target) is a regular file.
pub fn open_regular(path: &Path) -> Result<File, ReadError> {
    use std::os::unix::fs::OpenOptionsExt;
    // `metadata` follows symlinks: the target's type is what counts.
    if let Some(kind) = irregular_kind(std::fs::metadata(path)?.file_type()) {
        return Err(ReadError::NotRegular(kind));
    }
    let f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    if let Some(kind) = irregular_kind(f.metadata()?.file_type()) {
        return Err(ReadError::NotRegular(kind));
    }
    Ok(f)
}

/// The bytes of the regular file `path`, at most `limit` of them (more is
/// [`ReadError::TooLarge`]).
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let f = open_regular(path)?;
    let hint = f.metadata().map(|m| m.len()).unwrap_or(0).min(limit);
    let mut bytes = Vec::with_capacity(usize::try_from(hint).unwrap_or(0));
    f.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            at_least: bytes.len() as u64,
        });
    }
    Ok(bytes)
}

/// The one-line text of a refused non-regular file: "is a FIFO, not a regular file".
pub fn not_regular_text(kind: &str) -> String {
    format!("is {kind}, not a regular file")
}

/// What to do about a non-regular input.
pub const NOT_REGULAR_TODO: &str =
    "give the path of a regular file (a FIFO or device is never read: it could hang or never end)";
