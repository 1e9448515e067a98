//! MAT files for vdyn: the `vdyn-mat` crate's reader and writer, with vdyn's one-line
//! errors (the file, what is wrong, what to do — the options and vehicle.toml tables that
//! fix it) and the reading limits the command line sets.
//!
//! The decoding itself (Level 5 and v7.3 HDF5, bounds-checked against the limits, fuzzed,
//! compared with the independent `matfile` crate in the tests) is `vdyn_mat`'s; it knows
//! nothing of vehicles. vdyn writes uncompressed Level 5 files of real doubles, the format
//! MATLAB `-v6`, Octave and scipy `savemat` read.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};
use vdyn_mat::Format;

pub use vdyn_mat::{
    bytes_text, describe, dims_text, printable, Limits, MatArray, MatClass, VarInfo,
    DEFAULT_MAX_INPUT_BYTES, DEFAULT_MAX_SAMPLES,
};

/// The limits of this process: set once by the command line from `--max-input`,
/// `--max-samples` or `[limits]` of vehicle.toml, and passed to every read.
static LIMITS: std::sync::RwLock<Limits> = std::sync::RwLock::new(Limits {
    max_input_bytes: DEFAULT_MAX_INPUT_BYTES,
    max_samples: DEFAULT_MAX_SAMPLES,
});

/// Sets the limits every later read of this process uses.
pub fn set_limits(l: Limits) {
    if let Ok(mut g) = LIMITS.write() {
        *g = l;
    }
}

/// The limits in force.
pub fn limits() -> Limits {
    LIMITS.read().map(|g| *g).unwrap_or_default()
}

/// The fix for a MAT file vdyn cannot read as Level 5 (v6/v7): the hint of its error.
pub const RESAVE: &str = "re-save it from MATLAB/Octave with save(..., '-v7') or scipy.io.savemat";
/// The fix for a MAT file whose v7.3 (HDF5) structure or value count vdyn cannot read: the
/// hint of its error.
pub const RESAVE_HDF5: &str =
    "re-save it from MATLAB/Octave with save(..., '-v7') or check that it was copied completely";

/// What to do about an error of the MAT reader: the hint of vdyn's one-line message.
fn hint(e: &vdyn_mat::Error) -> String {
    use vdyn_mat::Error::*;
    let raise = |option: &str, key: Option<&str>| {
        let table = key.map_or("[limits]".to_string(), |k| format!("[limits] {k}"));
        format!("raise it with {option} or {table} in vehicle.toml if the file is trusted")
    };
    match e {
        Io { source } if source.kind() == std::io::ErrorKind::NotFound => {
            "check the path (or --data-dir); `vdyn synth` regenerates the sample data".into()
        }
        Io { .. } => "check its permissions".into(),
        Empty | NotMat | NoEndian | Truncated { .. } | StructField { .. } => RESAVE.into(),
        DimensionsOverflow {
            format: Format::Level5,
            ..
        } => RESAVE.into(),
        DimensionsOverflow {
            format: Format::Hdf5,
            ..
        }
        | Hdf5 { .. }
        | ValueCount { .. } => RESAVE_HDF5.into(),
        FileTooLarge { .. } => raise("--max-input", None),
        TooManyElements {
            format: Format::Level5,
            ..
        } => raise("--max-samples", None),
        TooManyElements {
            format: Format::Hdf5,
            ..
        } => raise("--max-samples N", Some("max_samples")),
        VariableTooLarge {
            format: Format::Level5,
            ..
        } => raise("--max-input", None),
        VariableTooLarge {
            format: Format::Hdf5,
            ..
        } => raise("--max-input", Some("max_input_bytes")),
        Missing { .. } => {
            "add it, or map another variable to it in the [channels] table of vehicle.toml".into()
        }
        Complex { .. } => "vdyn reads real signals; save real(x) instead".into(),
        NotNumeric { name, class, .. } => match class {
            MatClass::Char => format!("vdyn reads numbers, not text: save the numbers themselves (e.g. {name} = str2num({name}))"),
            MatClass::Cell => format!("save the vector itself, not a cell holding it (e.g. {name} = {name}{{1}} or cell2mat({name}))"),
            MatClass::Sparse => format!("save it as a full matrix ({name} = full({name}))"),
            _ => "vdyn reads plain numeric vectors; save each channel as its own double variable".into(),
        },
        NotMatFormat { .. } => "re-save it from Octave or MATLAB as a MAT file: save('-v7', 'file.mat', ...)".into(),
        StructArray { name, .. } => format!(
            "save one record per file as a 1x1 struct (e.g. s = {name}(1); save('-v7', 'file.mat', '-struct', 's'))"
        ),
        Ambiguous { name, holders } => format!(
            "choose one in the [channels] table of vehicle.toml, e.g. {name} = {{ name = \"{}\" }}",
            holders.first().map_or("", |h| h.as_str())
        ),
    }
}

/// vdyn's one-line input error for an error of the MAT reader on `path`.
pub fn error(path: &Path, e: vdyn_mat::Error) -> Error {
    let what = match &e {
        vdyn_mat::Error::Io { source } if source.kind() == std::io::ErrorKind::NotFound => {
            "file not found".to_string()
        }
        _ => e.to_string(),
    };
    Error::file(path, what, hint(&e))
}

/// Reads a file's bytes (any regular file, through [`crate::io::input::read_bounded`]),
/// mapping I/O errors to input errors that name the file; a file larger than the input
/// limit is refused, whatever its metadata says.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    use crate::io::input::{self, ReadError};
    let limit = limits().max_input_bytes;
    input::read_bounded(path, limit).map_err(|e| match e {
        ReadError::Io(source) => error(path, vdyn_mat::Error::Io { source }),
        ReadError::NotRegular(kind) => {
            Error::file(path, input::not_regular_text(kind), input::NOT_REGULAR_TODO)
        }
        ReadError::TooLarge { at_least } => error(
            path,
            vdyn_mat::Error::FileTooLarge {
                bytes: at_least,
                limit,
            },
        ),
    })
}

/// The SHA-256 of a file's bytes as lowercase hex, read in blocks of 64 KiB (the file is never
/// held whole: the hash of a 190 MB record used to add its 190 MB to `vdyn fit`'s peak), with
/// the checks of [`read_bytes`]: a regular file, no larger than the input limit.
pub fn sha256_hex(path: &Path) -> Result<String> {
    use sha2::{Digest, Sha256};
    use std::io::Read;
    let limit = limits().max_input_bytes;
    let mut f = open(path)?.take(limit.saturating_add(1));
    let mut hash = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut total = 0u64;
    loop {
        let n = match f.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(source) => return Err(error(path, vdyn_mat::Error::Io { source })),
        };
        total += n as u64;
        hash.update(&buf[..n]);
    }
    if total > limit {
        let e = vdyn_mat::Error::FileTooLarge {
            bytes: total,
            limit,
        };
        return Err(error(path, e));
    }
    Ok(format!("{:x}", hash.finalize()))
}

/// Lists the variables of a MAT file from their headers (`path` only names them in
/// errors).
pub fn scan(path: &Path, bytes: &[u8]) -> Result<Vec<VarInfo>> {
    vdyn_mat::scan(bytes, &limits()).map_err(|e| error(path, e))
}

/// Opens `path` to read if it is a regular file ([`crate::io::input::open_regular`]): a
/// FIFO or device is refused before it is opened.
fn open(path: &Path) -> Result<std::fs::File> {
    use crate::io::input::{self, ReadError};
    input::open_regular(path).map_err(|e| match e {
        ReadError::NotRegular(kind) => {
            Error::file(path, input::not_regular_text(kind), input::NOT_REGULAR_TODO)
        }
        ReadError::Io(source) => error(path, vdyn_mat::Error::Io { source }),
        ReadError::TooLarge { at_least } => error(
            path,
            vdyn_mat::Error::FileTooLarge {
                bytes: at_least,
                limit: limits().max_input_bytes,
            },
        ),
    })
}

/// Lists the variables of a file on disk from their headers alone, in one pass that reads
/// no data ([`vdyn_mat::scan_open`]); the path is checked to be a regular file first.
pub fn list(path: &Path) -> Result<Vec<VarInfo>> {
    vdyn_mat::scan_open(open(path)?, &limits()).map_err(|e| error(path, e))
}

/// Reads a MAT file in one streaming pass ([`vdyn_mat::read_open`]): each variable is read
/// or inflated from the file straight into its vector, and the file's bytes are never held
/// beside them; nothing beyond the input limit is read.
pub fn read(path: &Path) -> Result<MatContents> {
    let file = vdyn_mat::read_open(open(path)?, &limits()).map_err(|e| error(path, e))?;
    Ok(MatContents {
        path: path.to_path_buf(),
        vars: file.vars.clone(),
        file,
    })
}

/// [`read`] on bytes already in memory (`path` only names them in errors).
pub fn read_from_bytes(path: &Path, bytes: &[u8]) -> Result<MatContents> {
    let file = vdyn_mat::read(bytes, &limits()).map_err(|e| error(path, e))?;
    Ok(MatContents {
        path: path.to_path_buf(),
        vars: file.vars.clone(),
        file,
    })
}

/// The contents of a MAT file and where they came from: every variable the file holds
/// (`vars`) and the real numeric ones, asked for by name with vdyn's errors.
#[derive(Clone, Debug)]
pub struct MatContents {
    /// The file the contents came from.
    pub path: PathBuf,
    /// All variables the file holds, readable or not.
    pub vars: Vec<VarInfo>,
    file: vdyn_mat::MatFile,
}

impl MatContents {
    /// The numeric variable `name` (or the field of the file's one struct that has it), or
    /// a clear error when it is absent or not plain numeric.
    pub fn get(&self, name: &str) -> Result<&MatArray> {
        self.file.get(name).map_err(|e| error(&self.path, e))
    }

    /// The variable that holds `name`: `name` itself, or the field `s.name` of the file's one
    /// top-level struct `s` that has such a field. None: neither exists. Several structs
    /// with the field are an error: the choice is the user's, through [channels] with a
    /// dotted name.
    pub fn resolve(&self, name: &str) -> Result<Option<String>> {
        self.file.resolve(name).map_err(|e| error(&self.path, e))
    }

    /// A variable whose name differs from `name` only in letter case (`AY` for `ay`): what
    /// the user probably meant.
    pub fn similar(&self, name: &str) -> Option<String> {
        self.file.similar(name).map(str::to_string)
    }

    /// The readable numeric arrays.
    pub fn arrays(&self) -> &[MatArray] {
        self.file.arrays()
    }

    /// Takes the numbers of the numeric variable `name` out (leaving it empty), so that a
    /// reader keeps one copy of them.
    pub fn take(&mut self, name: &str) -> Option<Vec<f64>> {
        self.file.take(name)
    }
}

/// Encodes arrays as an uncompressed MAT-file Level 5 whose header says vdyn wrote it.
pub fn encode(arrays: &[MatArray], description: &str) -> Vec<u8> {
    vdyn_mat::encode(arrays, &format!("written by vdyn: {description}"))
}

/// Writes arrays to a MAT file atomically.
pub fn write(path: &Path, arrays: &[MatArray], description: &str) -> Result<()> {
    crate::io::atomic::write(path, &encode(arrays, description))
}
