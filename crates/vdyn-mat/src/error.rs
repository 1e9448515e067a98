//! The one error type of the crate.
//!
//! Every variant carries what a caller needs to tell a user what is wrong (the variable,
//! its dimensions or class, the byte offset, the numbers against the limit). The `Display`
//! text is one line saying *what* is wrong; it names neither the file (the caller knows it)
//! nor what to do about it (that depends on the caller's options and configuration).

use crate::array::{describe, MatClass, VarInfo};
use crate::limits::bytes_text;

/// The container a decoding error was found in: some checks are worded after it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// MAT-file Level 5 (v6, v7 with compressed variables).
    Level5,
    /// MAT v7.3 (HDF5 behind the MAT header), or Octave's HDF5 layout.
    Hdf5,
}

/// A format Octave or MATLAB writes that is not a MAT file this crate reads: recognised
/// from its first bytes so that the message names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OtherFormat {
    /// Octave's text format (`save` without options, `save -text`): `# Created by Octave`.
    OctaveText,
    /// Octave's binary format (`save -binary`): `Octave-1-L` or `Octave-1-B`.
    OctaveBinary,
    /// MAT-file Level 4 (`save -v4`, MATLAB 4): no text header, a 20-byte matrix header.
    Level4,
}

impl OtherFormat {
    /// What the format is, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            OtherFormat::OctaveText => {
                "Octave's text format ('# Created by Octave', what Octave's save writes by default)"
            }
            OtherFormat::OctaveBinary => "Octave's binary format (save -binary)",
            OtherFormat::Level4 => "a MAT-file Level 4 (save -v4)",
        }
    }
}

/// Why a file could not be read, or a variable not returned.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be read from disk ([`crate::read_file`]).
    #[error("cannot read file ({source})")]
    Io {
        /// The operating system's error; `source.kind()` tells a missing file apart.
        #[from]
        source: std::io::Error,
    },
    /// The file is larger than [`crate::Limits::max_input_bytes`]; it was not read.
    #[error("the file holds {} (limit {})", bytes_text(*bytes), bytes_text(*limit))]
    FileTooLarge {
        /// Size of the file in bytes.
        bytes: u64,
        /// The limit in bytes.
        limit: u64,
    },
    /// Zero bytes.
    #[error("empty file (0 bytes), not a MAT file")]
    Empty,
    /// Neither an HDF5 signature nor the Level 5 header text.
    #[error("not a MAT-file Level 5 (no 'MATLAB 5.0 MAT-file' header)")]
    NotMat,
    /// A format recognised from its first bytes that is not read ([`OtherFormat`]).
    #[error("{}, not a MAT-file Level 5 or v7.3", format.name())]
    NotMatFormat {
        /// The format found.
        format: OtherFormat,
    },
    /// The Level 5 header's endian indicator (bytes 126..128) is neither `IM` nor `MI`.
    #[error("MAT header has no valid endian indicator")]
    NoEndian,
    /// A Level 5 data element runs past the end of the file or is malformed.
    #[error("truncated or corrupt MAT file{}", after.as_ref().map(|v| format!(" after variable '{v}'")).unwrap_or_default())]
    Truncated {
        /// The last variable read whole before the damage, if any.
        after: Option<String>,
        /// Byte offset in the file of the element that could not be read.
        offset: usize,
    },
    /// A field of a Level 5 struct variable is malformed.
    #[error("struct field '{name}' is truncated or corrupt")]
    StructField {
        /// Dotted name of the field (`struct.field`).
        name: String,
        /// Byte offset of the field within its (inflated) struct element.
        offset: usize,
    },
    /// The declared dimensions multiply beyond the machine's address space.
    #[error("{}", overflow_text(name, dims, *format))]
    DimensionsOverflow {
        /// Variable name.
        name: String,
        /// The declared dimensions.
        dims: Vec<usize>,
        /// Where it was found.
        format: Format,
    },
    /// A variable declares more elements than [`crate::Limits::max_samples`].
    #[error("variable '{name}' declares {elements} elements (limit {limit} elements)")]
    TooManyElements {
        /// Variable name.
        name: String,
        /// Declared number of elements.
        elements: u64,
        /// The limit.
        limit: u64,
        /// Where it was found.
        format: Format,
    },
    /// A variable would take the file over [`crate::Limits::max_input_bytes`] (Level 5:
    /// its declared, possibly compressed, size; HDF5: 8 bytes per element).
    #[error("{}", too_large_text(name, *bytes, *limit, *format))]
    VariableTooLarge {
        /// Variable name.
        name: String,
        /// Bytes it would take.
        bytes: u64,
        /// The limit over the whole file, in bytes.
        limit: u64,
        /// Where it was found.
        format: Format,
    },
    /// The HDF5 layer refused the file (its message, made printable).
    #[error("corrupt or unsupported MATLAB v7.3 (HDF5) file ({message})")]
    Hdf5 {
        /// hdf5-pure's message.
        message: String,
    },
    /// An HDF5 dataset holds another number of values than its shape declares.
    #[error("corrupt or unsupported MATLAB v7.3 (HDF5) file (variable '{name}' holds {values} values for dimensions of {declared})")]
    ValueCount {
        /// Variable name.
        name: String,
        /// Values read.
        values: usize,
        /// Elements declared by the shape.
        declared: usize,
    },
    /// [`crate::MatFile::get`]: no variable of that name.
    #[error(
        "required variable '{name}' missing (the file has: {})",
        describe(available)
    )]
    Missing {
        /// The name asked for.
        name: String,
        /// Every variable the file holds.
        available: Vec<VarInfo>,
    },
    /// [`crate::MatFile::get`]: the variable is complex.
    #[error("variable '{name}' is complex")]
    Complex {
        /// Variable name.
        name: String,
    },
    /// [`crate::MatFile::get`]: the variable is not a real numeric array (struct, cell,
    /// char, sparse, ...).
    #[error("variable '{name}' is a {} {}", dims_text(dims), class.name())]
    NotNumeric {
        /// Variable name.
        name: String,
        /// Its dimensions.
        dims: Vec<usize>,
        /// Its class.
        class: MatClass,
    },
    /// [`crate::MatFile::get`]: the name is (a field of) a struct array, whose fields are not
    /// arrays of their own: one value per element.
    #[error("variable '{name}' is a {} struct array (one element per record), not a 1x1 struct of channels", dims_text(dims))]
    StructArray {
        /// The struct array's name.
        name: String,
        /// Its dimensions.
        dims: Vec<usize>,
    },
    /// [`crate::MatFile::resolve`]: the name is a field of several top-level structs.
    #[error("'{name}' is a field of several structs ({})", holders.join(", "))]
    Ambiguous {
        /// The field name asked for.
        name: String,
        /// The dotted candidates (`left.t`, `right.t`), at least two.
        holders: Vec<String>,
    },
}

/// `3000x1` style dimensions (`900x1x2`: every dimension).
pub fn dims_text(dims: &[usize]) -> String {
    dims.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("x")
}

fn overflow_text(name: &str, dims: &[usize], format: Format) -> String {
    match format {
        Format::Level5 => format!(
            "variable '{name}' declares dimensions {} whose product overflows",
            dims_text(dims)
        ),
        Format::Hdf5 => format!("corrupt or unsupported MATLAB v7.3 (HDF5) file (variable '{name}' declares dimensions whose product overflows)"),
    }
}

fn too_large_text(name: &str, bytes: u64, limit: u64, format: Format) -> String {
    match format {
        Format::Level5 => format!(
            "variable '{name}' would inflate to {} (limit {})",
            bytes_text(bytes),
            bytes_text(limit)
        ),
        Format::Hdf5 => format!("variable '{name}' would take {}", bytes_text(bytes)),
    }
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    fn info(name: &str, class: MatClass) -> VarInfo {
        VarInfo {
            name: name.into(),
            dims: vec![3, 1],
            class,
            complex: false,
            fields: Vec::new(),
        }
    }

    #[test]
    fn every_variant_prints_one_line_naming_what_is_wrong() {
        let overflow = format!(
            "variable 'x' declares dimensions {}x2 whose product overflows",
            usize::MAX
        );
        let cases: Vec<(Error, &str)> = vec![
            (std::io::Error::other("denied").into(), "cannot read file (denied)"),
            (Error::FileTooLarge { bytes: 3 << 30, limit: 1 << 30 }, "the file holds 3 GiB (limit 1 GiB)"),
            (Error::Empty, "empty file (0 bytes), not a MAT file"),
            (Error::NotMat, "not a MAT-file Level 5 (no 'MATLAB 5.0 MAT-file' header)"),
            (Error::NoEndian, "MAT header has no valid endian indicator"),
            (
                Error::NotMatFormat { format: OtherFormat::OctaveText },
                "Octave's text format ('# Created by Octave', what Octave's save writes by default), not a MAT-file Level 5 or v7.3",
            ),
            (
                Error::NotMatFormat { format: OtherFormat::OctaveBinary },
                "Octave's binary format (save -binary), not a MAT-file Level 5 or v7.3",
            ),
            (Error::NotMatFormat { format: OtherFormat::Level4 }, "a MAT-file Level 4 (save -v4), not a MAT-file Level 5 or v7.3"),
            (
                Error::StructArray { name: "meas".into(), dims: vec![1, 2] },
                "variable 'meas' is a 1x2 struct array (one element per record), not a 1x1 struct of channels",
            ),
            (Error::Truncated { after: None, offset: 128 }, "truncated or corrupt MAT file"),
            (Error::Truncated { after: Some("ay".into()), offset: 400 }, "truncated or corrupt MAT file after variable 'ay'"),
            (Error::StructField { name: "s.t".into(), offset: 96 }, "struct field 's.t' is truncated or corrupt"),
            (
                Error::DimensionsOverflow { name: "x".into(), dims: vec![usize::MAX, 2], format: Format::Level5 },
                &overflow,
            ),
            (
                Error::DimensionsOverflow { name: "x".into(), dims: vec![usize::MAX, 2], format: Format::Hdf5 },
                "corrupt or unsupported MATLAB v7.3 (HDF5) file (variable 'x' declares dimensions whose product overflows)",
            ),
            (
                Error::TooManyElements { name: "t".into(), elements: 100, limit: 10, format: Format::Level5 },
                "variable 't' declares 100 elements (limit 10 elements)",
            ),
            (
                Error::VariableTooLarge { name: "t".into(), bytes: 1_600_000_000, limit: 512 << 20, format: Format::Level5 },
                "variable 't' would inflate to 1.6 GB (limit 512 MiB)",
            ),
            (
                Error::VariableTooLarge { name: "t".into(), bytes: 32_000_000, limit: 8_000_000, format: Format::Hdf5 },
                "variable 't' would take 32.0 MB",
            ),
            (Error::Hdf5 { message: "bad superblock".into() }, "corrupt or unsupported MATLAB v7.3 (HDF5) file (bad superblock)"),
            (
                Error::ValueCount { name: "t".into(), values: 2, declared: 3 },
                "corrupt or unsupported MATLAB v7.3 (HDF5) file (variable 't' holds 2 values for dimensions of 3)",
            ),
            (
                Error::Missing { name: "r".into(), available: vec![info("t", MatClass::Double), info("c", MatClass::Char)] },
                "required variable 'r' missing (the file has: t 3x1 double, c 3x1 char)",
            ),
            (Error::Missing { name: "r".into(), available: Vec::new() }, "required variable 'r' missing (the file has: no variables)"),
            (Error::Complex { name: "ay".into() }, "variable 'ay' is complex"),
            (
                Error::NotNumeric { name: "c".into(), dims: vec![1, 4], class: MatClass::Cell },
                "variable 'c' is a 1x4 cell",
            ),
            (
                Error::Ambiguous { name: "t".into(), holders: vec!["left.t".into(), "right.t".into()] },
                "'t' is a field of several structs (left.t, right.t)",
            ),
        ];
        for (e, text) in cases {
            let line = e.to_string();
            assert_eq!(line, text);
            assert!(!line.contains('\n'));
        }
    }

    #[test]
    fn io_errors_keep_their_kind() {
        let e: Error = std::io::Error::from(std::io::ErrorKind::NotFound).into();
        assert!(
            matches!(e, Error::Io { ref source } if source.kind() == std::io::ErrorKind::NotFound)
        );
    }
}
