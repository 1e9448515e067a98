//! HDF5 MAT files: MATLAB v7.3 (`save -v7.3`, MATLAB's default for large data; HDF5 behind
//! a 512-byte MAT header) and Octave's `save -hdf5`, read with the pure-Rust `hdf5-pure`
//! crate.
//!
//! MATLAB's layout: every variable is a dataset of the root group with a `MATLAB_class`
//! attribute (`double`, `single`, `int32`, …, `char`, `logical`, `cell`); a struct is a
//! group with `MATLAB_class = "struct"` whose members are its fields; a sparse matrix is a
//! group with a `MATLAB_sparse` attribute (its row count) holding `data`, `ir` and `jc`.
//! HDF5 stores the dimensions in C order, so MATLAB's N×1 column is the HDF5 shape [1, N]:
//! the dimensions are reversed and the data, read in HDF5's row-major order, is already
//! MATLAB's column-major order.
//!
//! Octave's layout (module [`octave`]): every variable is a group holding a `type` string
//! dataset and a `value` (dataset or group); its class comes from `type`, never from how
//! `value` happens to be stored: `matrix`/`scalar` (double), `float matrix` (single),
//! `int16 matrix` and the like, `bool matrix` (logical), `double_range`/`range` (the range
//! object of `0:0.01:T`, stored as base, limit and increment and expanded here), `string`
//! and `sq_string` (char), `cell`, `scalar struct` (its fields are the groups of `value`),
//! `struct` (a struct array), `sparse matrix`; an empty matrix stores its dimensions in
//! `value` with the `OCTAVE_EMPTY_MATRIX` attribute. Octave reverses the dimensions as
//! MATLAB does.
//!
//! Fields of a struct are listed and read as `struct.field` (nested structs as `a.b.c`, at
//! most [`MAX_DEPTH`] deep). The [`Limits`] apply to every dataset's declared size (8 bytes
//! per element) before it is read, and to a range's element count before it is expanded.

mod chunked;
mod octave;

use crate::array::{MatClass, Scanned, VarInfo};
use crate::error::{Error, Format, Result};
use crate::limits::{Budget, Limits};
use crate::printable;
use hdf5_pure::{AttrValue, File, Group};
use std::collections::HashMap;

/// Deepest struct nesting read.
pub const MAX_DEPTH: usize = 4;

pub(crate) fn corrupt(e: impl std::fmt::Display) -> Error {
    Error::Hdf5 {
        message: printable(&e.to_string()),
    }
}

fn class_of(attrs: &HashMap<String, AttrValue>) -> Option<String> {
    match attrs.get("MATLAB_class")? {
        AttrValue::String(s) | AttrValue::AsciiString(s) => Some(s.clone()),
        other => Some(format!("{other:?}")),
    }
}

/// An integer attribute (MATLAB_sparse, OCTAVE_RANGE_NELEM, flags), whatever its width.
pub(crate) fn int_attr(attrs: &HashMap<String, AttrValue>, key: &str) -> Option<i64> {
    Some(match attrs.get(key)? {
        AttrValue::U8(v) => *v as i64,
        AttrValue::U16(v) => *v as i64,
        AttrValue::U32(v) => *v as i64,
        AttrValue::U64(v) => i64::try_from(*v).ok()?,
        AttrValue::I8(v) => *v as i64,
        AttrValue::I16(v) => *v as i64,
        AttrValue::I32(v) => *v as i64,
        AttrValue::I64(v) => *v,
        _ => return None,
    })
}

fn matlab_class(name: &str) -> MatClass {
    use MatClass::*;
    match name {
        "double" => Double,
        "single" => Single,
        "int8" => Int8,
        "uint8" => UInt8,
        "logical" => Logical,
        "int16" => Int16,
        "uint16" => UInt16,
        "int32" => Int32,
        "uint32" => UInt32,
        "int64" => Int64,
        "uint64" => UInt64,
        "char" => Char,
        "cell" => Cell,
        "struct" => Struct,
        _ => Other(0),
    }
}

/// Lists (and with `data` reads) every variable of an HDF5 MAT file held in `bytes`, which
/// the HDF5 reader takes over (no copy of the file is made).
pub(crate) fn read(bytes: Vec<u8>, data: bool, limits: &Limits) -> Result<Vec<Scanned>> {
    let file = File::from_bytes(bytes).map_err(corrupt)?;
    walk(&file, None, data, limits)
}

/// Lists (and with `data` reads) every variable of the HDF5 MAT file `f` of `len` bytes,
/// read through a bounded source: the metadata as the walk needs it, and each numeric
/// dataset's data into its final vector ([`FileSource`]). The file is never held whole.
pub(crate) fn read_file(
    f: std::fs::File,
    len: u64,
    data: bool,
    limits: &Limits,
) -> Result<Vec<Scanned>> {
    let source = std::sync::Arc::new(FileSource::new(f, len));
    read_source(source, data, limits)
}

/// [`read_file`] through a shared source (which a test may count the reads of).
pub(crate) fn read_source(
    source: std::sync::Arc<FileSource>,
    data: bool,
    limits: &Limits,
) -> Result<Vec<Scanned>> {
    let file = File::from_source(Shared(std::sync::Arc::clone(&source))).map_err(corrupt)?;
    walk(&file, Some(&source), data, limits)
}

fn walk(
    file: &File,
    source: Option<&std::sync::Arc<FileSource>>,
    data: bool,
    limits: &Limits,
) -> Result<Vec<Scanned>> {
    let mut out = Vec::new();
    let mut w = Walk {
        data,
        budget: Budget::new(limits),
        source: source.cloned(),
    };
    w.group(&file.root(), "", 0, &mut out)?;
    Ok(out)
}

/// A file read through positioned reads that never go beyond the length it was opened
/// with (at most [`Limits::max_input_bytes`]), counting the bytes it hands out.
pub(crate) struct FileSource {
    file: std::sync::Mutex<std::fs::File>,
    len: u64,
    read: std::sync::atomic::AtomicU64,
}

impl FileSource {
    pub(crate) fn new(file: std::fs::File, len: u64) -> Self {
        FileSource {
            file: std::sync::Mutex::new(file),
            len,
            read: std::sync::atomic::AtomicU64::new(0),
        }
    }

    /// Bytes read so far.
    #[cfg(test)]
    pub(crate) fn bytes_read(&self) -> u64 {
        self.read.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// The HDF5 reader's handle on a [`FileSource`] the walk reads data from too.
struct Shared(std::sync::Arc<FileSource>);

impl hdf5_pure::Source for Shared {
    fn len(&self) -> u64 {
        self.0.len
    }

    fn read_at(
        &self,
        offset: u64,
        buf: &mut [u8],
    ) -> std::result::Result<(), hdf5_pure::FormatError> {
        hdf5_pure::Source::read_at(&*self.0, offset, buf)
    }
}

impl hdf5_pure::Source for FileSource {
    fn len(&self) -> u64 {
        self.len
    }

    fn read_at(
        &self,
        offset: u64,
        buf: &mut [u8],
    ) -> std::result::Result<(), hdf5_pure::FormatError> {
        use std::io::{Read, Seek, SeekFrom};
        let past = offset
            .checked_add(buf.len() as u64)
            .is_none_or(|end| end > self.len);
        if past {
            // As hdf5-pure's own sources say it, so that a truncated file is described
            // alike whether it is read from memory or from disk.
            let end = offset.saturating_add(buf.len() as u64);
            return Err(hdf5_pure::FormatError::UnexpectedEof {
                expected: usize::try_from(end).unwrap_or(usize::MAX),
                available: usize::try_from(self.len).unwrap_or(usize::MAX),
            });
        }
        let mut f = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f.seek(SeekFrom::Start(offset))
            .and_then(|_| f.read_exact(buf))
            .map_err(|e| hdf5_pure::FormatError::Source(e.to_string()))?;
        self.read
            .fetch_add(buf.len() as u64, std::sync::atomic::Ordering::Relaxed);
        Ok(())
    }
}

/// One walk over a file: whether numbers are decoded, and what is left of the budget.
pub(crate) struct Walk {
    pub(crate) data: bool,
    pub(crate) budget: Budget,
    /// The file's source, when it is read from disk: contiguous data is read from it
    /// straight into the vectors.
    source: Option<std::sync::Arc<FileSource>>,
}

/// A listing without numbers.
pub(crate) fn listed(name: &str, dims: Vec<usize>, class: MatClass) -> Scanned {
    Scanned {
        info: VarInfo {
            name: name.to_string(),
            dims,
            class,
            complex: false,
            fields: Vec::new(),
        },
        data: None,
        fields: Vec::new(),
    }
}

/// Sorted member names of a group: its datasets and (without MATLAB's `#refs#`) its groups.
pub(crate) fn members(g: &Group) -> Result<(Vec<String>, Vec<String>)> {
    let mut datasets = g.datasets().map_err(corrupt)?;
    datasets.sort();
    let mut groups = g.groups().map_err(corrupt)?;
    groups.sort();
    // MATLAB keeps cell contents and references in "#refs#"; they are not variables.
    groups.retain(|n| !n.starts_with('#'));
    Ok((datasets, groups))
}

impl Walk {
    /// The variables of group `g`, named `prefix` + member name.
    pub(crate) fn group(
        &mut self,
        g: &Group,
        prefix: &str,
        depth: usize,
        out: &mut Vec<Scanned>,
    ) -> Result<()> {
        let (datasets, groups) = members(g)?;
        for name in &datasets {
            let ds = g.dataset(name).map_err(corrupt)?;
            let full = format!("{prefix}{}", printable(name));
            out.push(self.dataset(&ds, &full, None)?);
        }
        for name in &groups {
            let sub = g.group(name).map_err(corrupt)?;
            let full = format!("{prefix}{}", printable(name));
            if let Some(ty) = octave::type_of(&sub)? {
                self.octave(&sub, &ty, &full, depth, out)?;
            } else {
                self.matlab_group(&sub, &full, depth, out)?;
            }
        }
        Ok(())
    }

    /// A group of MATLAB's layout (or a plain HDF5 group): a sparse matrix, or a struct
    /// whose members are its fields.
    fn matlab_group(
        &mut self,
        g: &Group,
        name: &str,
        depth: usize,
        out: &mut Vec<Scanned>,
    ) -> Result<()> {
        let attrs = g.attrs().map_err(corrupt)?;
        let (datasets, groups) = members(g)?;
        if let Some(rows) = int_attr(&attrs, "MATLAB_sparse") {
            // Column pointers: one more than the columns.
            let cols = match g.dataset("jc") {
                Ok(jc) => jc.shape().map_err(corrupt)?.iter().product::<u64>(),
                Err(_) => 1,
            };
            let dims = vec![rows.max(0) as usize, cols.saturating_sub(1) as usize];
            out.push(listed(name, dims, MatClass::Sparse));
            return Ok(());
        }
        let mut fields: Vec<String> = datasets
            .iter()
            .chain(&groups)
            .map(|f| printable(f))
            .collect();
        fields.sort();
        let mut s = listed(name, vec![1, 1], MatClass::Struct);
        s.info.fields = fields;
        out.push(s);
        if depth + 1 < MAX_DEPTH {
            self.group(g, &format!("{name}."), depth + 1, out)?;
        }
        Ok(())
    }

    /// One dataset as a variable: its class from `class` (Octave's `type`), else from its
    /// `MATLAB_class` attribute, else from its HDF5 type (a plain h5py array is double).
    pub(crate) fn dataset(
        &mut self,
        ds: &hdf5_pure::Dataset,
        name: &str,
        class: Option<MatClass>,
    ) -> Result<Scanned> {
        let shape = ds.shape().map_err(corrupt)?;
        let attrs = ds.attrs().map_err(corrupt)?;
        let mut dims: Vec<usize> = shape.iter().rev().map(|&d| d as usize).collect();
        if dims.len() == 1 {
            dims.push(1);
        }
        if dims.is_empty() {
            dims = vec![1, 1];
        }
        let numel = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
        let numel = self
            .budget
            .charge(name, &dims, numel, |n| 8 * n as u64, Format::Hdf5)?;
        // A MATLAB empty array is stored as its dimensions with MATLAB_empty set.
        let empty = int_attr(&attrs, "MATLAB_empty") == Some(1);
        let dtype = ds.dtype().map_err(corrupt)?;
        use hdf5_pure::DType;
        let numeric_dtype = matches!(
            dtype,
            DType::F32
                | DType::F64
                | DType::I8
                | DType::I16
                | DType::I32
                | DType::I64
                | DType::U8
                | DType::U16
                | DType::U32
                | DType::U64
        );
        let complex = matches!(dtype, DType::Compound(ref f) if f.iter().any(|(n, _)| n == "real" || n == "imag"));
        let class = match (class, class_of(&attrs)) {
            (Some(c), _) => c,
            (None, Some(c)) => matlab_class(&c),
            (None, None) if numeric_dtype => MatClass::Double,
            (None, None) => MatClass::Other(0),
        };
        if empty {
            dims = vec![0, 0];
        }
        let values = if self.data && class.is_numeric() && numeric_dtype && !empty {
            let v = match self.contiguous(ds, numel)? {
                Some(v) => v,
                None => match self.chunked(ds, numel)? {
                    Some(v) => v,
                    None => ds.read_f64().map_err(corrupt)?,
                },
            };
            if v.len() != numel {
                return Err(Error::ValueCount {
                    name: name.to_string(),
                    values: v.len(),
                    declared: numel,
                });
            }
            Some(v)
        } else if self.data && empty && class.is_numeric() {
            Some(Vec::new())
        } else {
            None
        };
        let mut s = listed(name, dims, class);
        s.info.complex = complex;
        s.data = values;
        Ok(s)
    }
}

/// The Level 5 type code (see [`crate::level5::decode_into`]) and byte order of an HDF5
/// numeric datatype in a standard layout (IEEE single or double; integers of their full
/// width), None for anything else.
pub(crate) fn plain_type(dt: &hdf5_pure::Datatype) -> Option<(u32, bool)> {
    use hdf5_pure::{Datatype, DatatypeByteOrder, FloatingPointLayout};
    let order = |o: &DatatypeByteOrder| match o {
        DatatypeByteOrder::LittleEndian => Some(false),
        DatatypeByteOrder::BigEndian => Some(true),
        _ => None,
    };
    match dt {
        Datatype::FloatingPoint {
            size: 8,
            byte_order,
            layout,
        } if *layout == FloatingPointLayout::IEEE754_BINARY64 => Some((9, order(byte_order)?)),
        Datatype::FloatingPoint {
            size: 4,
            byte_order,
            layout,
        } if *layout == FloatingPointLayout::IEEE754_BINARY32 => Some((7, order(byte_order)?)),
        Datatype::FixedPoint {
            size,
            byte_order,
            layout,
        } if layout.bit_offset == 0 && u32::from(layout.bit_precision) == 8 * size => {
            let ty = match (size, layout.signed) {
                (1, true) => 1,
                (1, false) => 2,
                (2, true) => 3,
                (2, false) => 4,
                (4, true) => 5,
                (4, false) => 6,
                (8, true) => 12,
                (8, false) => 13,
                _ => return None,
            };
            Some((ty, order(byte_order)?))
        }
        _ => None,
    }
}

impl Walk {
    /// The values of a dataset stored contiguously in a standard numeric type, read from
    /// the file in windows of 64 KiB straight into a vector of `numel` values. None: the
    /// file is not read from disk, or the dataset is stored otherwise (chunked, compact,
    /// unallocated, an unusual type), which `hdf5-pure` then reads.
    fn contiguous(&self, ds: &hdf5_pure::Dataset, numel: usize) -> Result<Option<Vec<f64>>> {
        let Some(source) = &self.source else {
            return Ok(None);
        };
        let Some((ty, big)) = plain_type(&ds.datatype().map_err(corrupt)?) else {
            return Ok(None);
        };
        let hdf5_pure::Layout::Contiguous {
            address: Some(address),
            size,
        } = ds.layout().map_err(corrupt)?
        else {
            return Ok(None);
        };
        let width = crate::level5::width_of(ty).unwrap_or(8);
        if !ds.filters().is_empty() || Some(size) != numel.checked_mul(width).map(|b| b as u64) {
            return Ok(None);
        }
        let mut out = Vec::with_capacity(numel);
        let mut at = address;
        let mut failed = None;
        crate::level5::decode_windows(ty, big, size as usize, &mut out, |buf| {
            match hdf5_pure::Source::read_at(&**source, at, buf) {
                Ok(()) => {
                    at += buf.len() as u64;
                    Some(())
                }
                Err(e) => {
                    failed = Some(e);
                    None
                }
            }
        });
        match failed {
            Some(e) => Err(corrupt(e)),
            None => Ok(Some(out)),
        }
    }
}
