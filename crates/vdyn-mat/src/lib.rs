//! A reader of MATLAB MAT files for untrusted input, and a small Level 5 writer.
//!
//! Reading lists every variable of a file (name, dimensions, class, complex flag, a
//! struct's field names) and decodes the real numeric ones as f64 in MATLAB's column-major
//! order, with the fields of a 1×1 struct as `struct.field` variables, so that a caller can
//! say exactly what is wrong with a file: a truncated one ([`Error::Truncated`] with the
//! offset and the last whole variable), a cell or char variable ([`Error::NotNumeric`]),
//! complex data ([`Error::Complex`]).
//!
//! Formats:
//! - MAT-file Level 5 (MATLAB `-v6`, `-v7` with zlib-compressed variables, either byte
//!   order), by the crate's own bounds-checked parser (`level5`);
//! - MAT v7.3 (HDF5 behind a 512-byte MAT header) and Octave's `save -hdf5`, through the
//!   pure-Rust `hdf5-pure` crate (`hdf5`). A file whose first bytes (or bytes 512..520)
//!   are the HDF5 signature, or whose text starts `MATLAB 7.3`, is read as HDF5.
//!
//! A file is untrusted input: its size and every variable's declared size are checked
//! against the [`Limits`] passed to each call before anything is read or inflated, each
//! compressed variable is inflated once and never beyond its declared size, and [`scan`]
//! lists a file from the headers alone.
//!
//! A file on disk is read in one streaming pass ([`read_open`], [`read_path`]): every
//! variable is read or inflated from the file in windows of 64 KiB straight into its final
//! vector, sized from its header, so that memory holds the decoded variables and not the
//! file; [`scan_open`] and [`scan_path`] read the headers only (HDF5: the metadata). The
//! in-memory [`read`] and [`scan`] walk the same way over bytes already held. The crate keeps no global state and does not panic
//! on any input (fuzzed: `tests/fuzz.rs` over the seed corpus in `tests/fuzz_corpus/`).
//!
//! Writing ([`encode`]) produces uncompressed Level 5 files holding real double matrices;
//! [`synthetic`] writes a large test record as MATLAB's compressed `-v7` and `-v7.3`, for
//! measuring the reader.
//!
//! ```
//! use vdyn_mat::{encode, read, Limits, MatArray};
//! let bytes = encode(&[MatArray::column("t", vec![0.0, 0.01, 0.02])], "example");
//! let file = read(&bytes, &Limits::default()).unwrap();
//! assert_eq!(file.get("t").unwrap().data, vec![0.0, 0.01, 0.02]);
//! assert!(matches!(file.get("r"), Err(vdyn_mat::Error::Missing { .. })));
//! ```

mod array;
mod error;
mod hdf5;
mod level5;
mod limits;
pub mod synthetic;
mod write;

#[cfg(test)]
mod stream_tests;

pub use array::{describe, printable, MatArray, MatClass, MatFile, VarInfo};
pub use error::{dims_text, Error, Format, OtherFormat, Result};
pub use hdf5::MAX_DEPTH as MAX_HDF5_DEPTH;
pub use level5::MAX_STRUCT_DEPTH;
pub use limits::{bytes_text, Limits, DEFAULT_MAX_INPUT_BYTES, DEFAULT_MAX_SAMPLES};
pub use write::encode;

use array::Scanned;
use std::path::Path;

const HDF5_SIGNATURE: &[u8] = b"\x89HDF\r\n\x1a\n";

/// Reads a file's bytes; a file larger than [`Limits::max_input_bytes`] is refused
/// ([`Error::FileTooLarge`]) before it is read. Any file, not only MAT files.
pub fn read_file(path: &Path, limits: &Limits) -> Result<Vec<u8>> {
    let mut f = open(path, limits)?;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut f, &mut bytes)?;
    Ok(bytes)
}

/// Opens a file to read; a file larger than [`Limits::max_input_bytes`] is refused
/// ([`Error::FileTooLarge`]). The one place the crate opens files.
fn open(path: &Path, limits: &Limits) -> Result<std::fs::File> {
    let len = std::fs::metadata(path)?.len();
    if len > limits.max_input_bytes {
        return Err(Error::FileTooLarge {
            bytes: len,
            limit: limits.max_input_bytes,
        });
    }
    Ok(std::fs::File::open(path)?)
}

/// True for an HDF5 file: MATLAB v7.3 or Octave's `-hdf5`.
fn is_hdf5(bytes: &[u8]) -> bool {
    bytes.starts_with(HDF5_SIGNATURE)
        || bytes.get(512..520) == Some(HDF5_SIGNATURE)
        || bytes.starts_with(b"MATLAB 7.3")
}

/// Lists the variables of a MAT file on disk from their headers ([`scan`]), in one pass
/// that reads only the headers (see [`scan_open`]).
pub fn scan_path(path: &Path, limits: &Limits) -> Result<Vec<VarInfo>> {
    scan_open(open(path, limits)?, limits)
}

/// Reads a MAT file on disk in one streaming pass ([`read_open`]).
pub fn read_path(path: &Path, limits: &Limits) -> Result<MatFile> {
    read_open(open(path, limits)?, limits)
}

/// Reads an open MAT file in one streaming pass: each variable's numbers are read (or
/// inflated) from the file straight into their final vector, so that memory holds the
/// decoded variables and buffers of 64 KiB, never the file's bytes. A Level 5 file is
/// walked element by element; an HDF5 file through a bounded source, its contiguous
/// datasets read into their vectors, its chunked ones (deflate, shuffle) chunk by chunk
/// into their vectors, and other layouts by `hdf5-pure`. Nothing beyond the
/// file's length (at most [`Limits::max_input_bytes`]) is read.
pub fn read_open(file: std::fs::File, limits: &Limits) -> Result<MatFile> {
    Ok(MatFile::from_scanned(walk_file(file, true, limits)?))
}

/// Lists the variables of an open MAT file from their headers: a Level 5 file's elements
/// are read as far as their headers and seeked past (a compressed struct is inflated to
/// list its fields, discarding the data), an HDF5 file's metadata (groups, dataspaces,
/// datatypes, attributes, Octave's `type` strings) is read and no dataset's data. Memory
/// does not grow with the file.
pub fn scan_open(file: std::fs::File, limits: &Limits) -> Result<Vec<VarInfo>> {
    Ok(walk_file(file, false, limits)?
        .into_iter()
        .map(|s| s.info)
        .collect())
}

/// Walks an open file of either format in one pass; with `data`, decodes the real numeric
/// variables too.
fn walk_file(mut f: std::fs::File, data: bool, limits: &Limits) -> Result<Vec<Scanned>> {
    use std::io::{Read, Seek};
    let len = f.metadata()?.len();
    if len > limits.max_input_bytes {
        return Err(Error::FileTooLarge {
            bytes: len,
            limit: limits.max_input_bytes,
        });
    }
    if len == 0 {
        return Err(Error::Empty);
    }
    // The first bytes name the format.
    let mut prefix = Vec::with_capacity(PREFIX);
    (&mut f).take(PREFIX as u64).read_to_end(&mut prefix)?;
    if is_hdf5(&prefix) {
        return hdf5::read_file(f, len, data, limits);
    }
    if let Some(format) = other_format(&prefix) {
        return Err(Error::NotMatFormat { format });
    }
    f.rewind()?;
    let r = std::io::BufReader::with_capacity(1 << 16, f);
    level5::read_from(r, len, data, limits)
}

/// Bytes of a file's start that name its format (Octave's text format is recognised
/// within its first 4 KiB).
const PREFIX: usize = 8192;

/// Walks a file of either format; with `data`, decodes the real numeric variables too.
fn walk(bytes: &[u8], data: bool, limits: &Limits) -> Result<Vec<Scanned>> {
    if bytes.is_empty() {
        return Err(Error::Empty);
    }
    if is_hdf5(bytes) {
        // The HDF5 reader owns the bytes it reads: a borrowed file is copied once.
        return hdf5::read(bytes.to_vec(), data, limits);
    }
    if let Some(format) = other_format(bytes) {
        return Err(Error::NotMatFormat { format });
    }
    level5::read(bytes, data, limits)
}

/// Octave's text and binary formats and MAT Level 4, from a file's first bytes.
fn other_format(bytes: &[u8]) -> Option<OtherFormat> {
    if bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        return None;
    }
    if bytes.starts_with(b"Octave-1-L") || bytes.starts_with(b"Octave-1-B") {
        return Some(OtherFormat::OctaveBinary);
    }
    let text = bytes.starts_with(b"# Created by Octave")
        || bytes.starts_with(b"# name:")
        || (bytes.starts_with(b"# ") && bytes.windows(8).take(4096).any(|w| w == b"# name: "));
    if text {
        return Some(OtherFormat::OctaveText);
    }
    level4(bytes).then_some(OtherFormat::Level4)
}

/// A MAT Level 4 matrix header: type MOPT (M: 0 little-, 1 big-endian IEEE; O: 0; P: the
/// data type 0..5; T: 0 full, 1 text, 2 sparse), rows, columns, imaginary flag 0/1 and a
/// name length, in either byte order, with the name NUL-terminated where its length says.
fn level4(bytes: &[u8]) -> bool {
    let Some(head) = bytes.get(..20) else {
        return false;
    };
    [false, true].iter().any(|&big| {
        let w = |k: usize| {
            let a = [
                head[4 * k],
                head[4 * k + 1],
                head[4 * k + 2],
                head[4 * k + 3],
            ];
            if big {
                u32::from_be_bytes(a)
            } else {
                u32::from_le_bytes(a)
            }
        };
        let mopt = w(0);
        let (m, o, p, t) = (mopt / 1000, mopt / 100 % 10, mopt / 10 % 10, mopt % 10);
        let namlen = w(4) as usize;
        m == u32::from(big)
            && o == 0
            && p <= 5
            && t <= 2
            && w(3) <= 1
            && (1..=64).contains(&namlen)
            && bytes.get(20 + namlen - 1) == Some(&0)
    })
}

/// Lists the variables of a MAT file from their headers: names, classes and sizes come
/// from the declared dimensions, and compressed variables are inflated only as far as
/// their headers.
pub fn scan(bytes: &[u8], limits: &Limits) -> Result<Vec<VarInfo>> {
    Ok(walk(bytes, false, limits)?
        .into_iter()
        .map(|s| s.info)
        .collect())
}

/// Reads a MAT file: lists it and decodes its real numeric variables, each inflated once.
pub fn read(bytes: &[u8], limits: &Limits) -> Result<MatFile> {
    Ok(MatFile::from_scanned(walk(bytes, true, limits)?))
}

/// [`read`] of a file's bytes handed over: an HDF5 file is read without a copy of its bytes
/// (they are freed when the variables are read), a Level 5 file as by [`read`].
pub fn read_owned(bytes: Vec<u8>, limits: &Limits) -> Result<MatFile> {
    if !bytes.is_empty() && is_hdf5(&bytes) {
        return Ok(MatFile::from_scanned(hdf5::read(bytes, true, limits)?));
    }
    read(&bytes, limits)
}

/// [`scan`] of a file's bytes handed over (no copy of an HDF5 file's bytes).
pub fn scan_owned(bytes: Vec<u8>, limits: &Limits) -> Result<Vec<VarInfo>> {
    if !bytes.is_empty() && is_hdf5(&bytes) {
        let s = hdf5::read(bytes, false, limits)?;
        return Ok(s.into_iter().map(|s| s.info).collect());
    }
    scan(&bytes, limits)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file() -> Vec<u8> {
        encode(
            &[
                MatArray::column("t", vec![0.0; 100]),
                MatArray::column("ay", vec![1.0; 100]),
            ],
            "limits test",
        )
    }

    #[test]
    fn two_limits_apply_at_once_in_one_process() {
        let bytes = file();
        let tight = Limits {
            max_input_bytes: 1 << 30,
            max_samples: 50,
        };
        let roomy = Limits::default();
        // Both readers run at the same time on threads of one process; each sees its own.
        let (a, b) = std::thread::scope(|s| {
            let a = s.spawn(|| (0..50).all(|_| read(&bytes, &tight).is_err()));
            let b = s.spawn(|| (0..50).all(|_| read(&bytes, &roomy).is_ok()));
            (a.join().unwrap(), b.join().unwrap())
        });
        assert!(a && b);
        let e = read(&bytes, &tight).unwrap_err();
        assert!(
            matches!(e, Error::TooManyElements { ref name, elements: 100, limit: 50, format: Format::Level5 } if name == "t"),
            "{e:?}"
        );
        assert_eq!(read(&bytes, &roomy).unwrap().arrays().len(), 2);
    }

    #[test]
    fn the_byte_limit_is_spent_over_the_whole_file() {
        let bytes = file();
        // Each variable's element is a little over 800 bytes: the first fits, the second not.
        let one = Limits {
            max_input_bytes: 1000,
            max_samples: 1000,
        };
        let e = read(&bytes, &one).unwrap_err();
        assert!(
            matches!(e, Error::VariableTooLarge { ref name, limit: 1000, .. } if name == "ay"),
            "{e:?}"
        );
        let both = Limits {
            max_input_bytes: 2000,
            max_samples: 1000,
        };
        assert_eq!(scan(&bytes, &both).unwrap().len(), 2);
    }

    #[test]
    fn a_file_over_the_limit_is_not_read() {
        let dir = std::env::temp_dir().join(format!("vdyn-mat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("big.mat");
        std::fs::write(&p, file()).unwrap();
        let small = Limits {
            max_input_bytes: 100,
            max_samples: 1000,
        };
        let e = read_file(&p, &small).unwrap_err();
        let len = file().len() as u64;
        assert!(
            matches!(e, Error::FileTooLarge { bytes, limit: 100 } if bytes == len),
            "{e:?}"
        );
        assert_eq!(read_file(&p, &Limits::default()).unwrap(), file());
        let e = read_file(&dir.join("absent.mat"), &Limits::default()).unwrap_err();
        assert!(
            matches!(e, Error::Io { ref source } if source.kind() == std::io::ErrorKind::NotFound)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn decoding_errors_name_the_damage() {
        let l = Limits::default();
        assert!(matches!(read(b"", &l), Err(Error::Empty)));
        assert!(matches!(read(b"t,ay\n0,1\n", &l), Err(Error::NotMat)));
        let text = b"# Created by Octave 7.3.0\n# name: t\n# type: scalar\n5\n";
        assert!(matches!(
            read(text, &l),
            Err(Error::NotMatFormat {
                format: OtherFormat::OctaveText
            })
        ));
        assert!(matches!(
            read(b"Octave-1-L\0\x02\0\0\0sc", &l),
            Err(Error::NotMatFormat {
                format: OtherFormat::OctaveBinary
            })
        ));
        // Octave's -v4 of sc = 5: type 0000, 1x1, real, name "sc".
        let mut v4 = [0u32, 1, 1, 0, 3]
            .iter()
            .flat_map(|w| w.to_le_bytes())
            .collect::<Vec<u8>>();
        v4.extend(b"sc\0");
        v4.extend(5.0f64.to_le_bytes());
        assert!(matches!(
            read(&v4, &l),
            Err(Error::NotMatFormat {
                format: OtherFormat::Level4
            })
        ));
        let mut v4be = [1000u32, 1, 1, 0, 3]
            .iter()
            .flat_map(|w| w.to_be_bytes())
            .collect::<Vec<u8>>();
        v4be.extend(b"sc\0");
        assert!(level4(&v4be));
        v4be[19] = 70;
        assert!(!level4(&v4be));
        let mut b = file();
        b[126] = b'X';
        assert!(matches!(read(&b, &l), Err(Error::NoEndian)));
        // Cut inside the second variable: the first was read whole.
        let b = file();
        let cut = &b[..b.len() - 20];
        let e = read(cut, &l).unwrap_err();
        assert!(
            matches!(e, Error::Truncated { after: Some(ref v), offset } if v == "t" && offset > 128),
            "{e:?}"
        );
        // Cut inside the first.
        let e = read(&b[..200], &l).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Truncated {
                    after: None,
                    offset: 128
                }
            ),
            "{e:?}"
        );
        // A corrupt HDF5 file.
        let mut h = HDF5_SIGNATURE.to_vec();
        h.extend([0u8; 64]);
        assert!(matches!(read(&h, &l), Err(Error::Hdf5 { .. })));
    }

    #[test]
    fn asking_for_an_unreadable_variable_says_why() {
        let b = encode(&[MatArray::column("t", vec![1.0, 2.0])], "x");
        let f = read(&b, &Limits::default()).unwrap();
        let e = f.get("r").unwrap_err();
        assert!(
            matches!(e, Error::Missing { ref name, ref available } if name == "r" && available.len() == 1)
        );
        assert_eq!(f.resolve("t").unwrap().as_deref(), Some("t"));
        assert_eq!(f.resolve("r").unwrap(), None);
    }

    #[test]
    fn the_writer_round_trips_and_keeps_the_description_in_the_header() {
        let m = MatArray::from_columns("m", &[&[1.0, 2.0], &[3.0, -4.5]]);
        let b = encode(std::slice::from_ref(&m), "written by a test");
        assert!(b.starts_with(b"MATLAB 5.0 MAT-file, written by a test"));
        assert_eq!(&b[126..128], b"IM");
        let f = read(&b, &Limits::default()).unwrap();
        assert_eq!(f.get("m").unwrap(), &m);
        assert_eq!(f.vars[0].class, MatClass::Double);
        assert_eq!(f.vars[0].dims, vec![2, 2]);
    }
}
