//! MAT-file Level 5 reading and writing.
//!
//! Reading is done in two passes. First [`scan`] walks the file's top-level data elements with
//! its own bounds-checked parser and lists every variable (name, dimensions, class, complex
//! flag), so that vdyn can say exactly what is wrong with a file: a v7.3 (HDF5) file, a
//! truncated one, a struct, cell or char variable, complex data. The `matfile` crate silently
//! skips struct/cell/char variables and silently drops the tail of a truncated file, so it is
//! only asked for the numbers once the scan has accepted the file ([`read`]).
//!
//! Writing ([`write`]) produces uncompressed Level 5 files holding real double matrices, the
//! format MATLAB `-v6`, Octave and scipy `savemat` read. It is short enough to own: the one
//! maintained Rust writer (matrw 0.1) brings a second parser stack with it and panics on some
//! read paths, and vdyn only ever needs to write real double vectors and matrices.

use crate::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// The MATLAB class of a variable, as stored in its array flags.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatClass {
    Cell,
    Struct,
    Object,
    Char,
    Sparse,
    Double,
    Single,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Other(u8),
}

impl MatClass {
    fn from_code(c: u8) -> Self {
        use MatClass::*;
        match c {
            1 => Cell,
            2 => Struct,
            3 => Object,
            4 => Char,
            5 => Sparse,
            6 => Double,
            7 => Single,
            8 => Int8,
            9 => UInt8,
            10 => Int16,
            11 => UInt16,
            12 => Int32,
            13 => UInt32,
            14 => Int64,
            15 => UInt64,
            o => Other(o),
        }
    }

    /// MATLAB's name for the class (`double`, `struct`, ...).
    pub fn name(&self) -> String {
        use MatClass::*;
        match self {
            Cell => "cell".into(),
            Struct => "struct".into(),
            Object => "object".into(),
            Char => "char".into(),
            Sparse => "sparse".into(),
            Double => "double".into(),
            Single => "single".into(),
            Int8 => "int8".into(),
            UInt8 => "uint8".into(),
            Int16 => "int16".into(),
            UInt16 => "uint16".into(),
            Int32 => "int32".into(),
            UInt32 => "uint32".into(),
            Int64 => "int64".into(),
            UInt64 => "uint64".into(),
            Other(c) => format!("class {c}"),
        }
    }

    /// True for the dense numeric classes vdyn can read as f64.
    pub fn is_numeric(&self) -> bool {
        use MatClass::*;
        matches!(
            self,
            Double | Single | Int8 | UInt8 | Int16 | UInt16 | Int32 | UInt32 | Int64 | UInt64
        )
    }
}

/// One variable as listed by [`scan`].
#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    /// Variable name.
    pub name: String,
    /// Dimensions (rows, columns, ...).
    pub dims: Vec<usize>,
    /// MATLAB class.
    pub class: MatClass,
    /// Complex flag.
    pub complex: bool,
    /// Field names, for a struct variable.
    pub fields: Vec<String>,
}

impl VarInfo {
    /// Number of elements.
    pub fn numel(&self) -> usize {
        self.dims.iter().product()
    }

    /// `3000x1` style size string.
    pub fn size_string(&self) -> String {
        self.dims
            .iter()
            .map(|d| d.to_string())
            .collect::<Vec<_>>()
            .join("x")
    }
}

/// A variable read as real f64 numbers (column-major, as MATLAB stores them).
#[derive(Clone, Debug, PartialEq)]
pub struct MatArray {
    /// Variable name.
    pub name: String,
    /// Dimensions (rows, columns, ...).
    pub dims: Vec<usize>,
    /// Values in column-major order.
    pub data: Vec<f64>,
}

impl MatArray {
    /// A column vector.
    pub fn column(name: &str, data: Vec<f64>) -> Self {
        MatArray {
            name: name.to_string(),
            dims: vec![data.len(), 1],
            data,
        }
    }

    /// A matrix from columns of equal length.
    pub fn from_columns(name: &str, cols: &[&[f64]]) -> Self {
        let rows = cols.first().map_or(0, |c| c.len());
        let mut data = Vec::with_capacity(rows * cols.len());
        for c in cols {
            data.extend_from_slice(c);
        }
        MatArray {
            name: name.to_string(),
            dims: vec![rows, cols.len()],
            data,
        }
    }

    /// Rows and columns of a 2-D array.
    pub fn shape(&self) -> (usize, usize) {
        (
            self.dims.first().copied().unwrap_or(0),
            self.dims.iter().skip(1).product(),
        )
    }

    /// Column `j` of a 2-D array.
    pub fn col(&self, j: usize) -> &[f64] {
        let (r, _) = self.shape();
        &self.data[j * r..(j + 1) * r]
    }

    /// True when one of the dimensions is 1 (a row or column vector).
    pub fn is_vector(&self) -> bool {
        let (r, c) = self.shape();
        r == 1 || c == 1
    }
}

const MI_INT8: u32 = 1;
const MI_UINT32: u32 = 6;
const MI_INT32: u32 = 5;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
const HDF5_SIGNATURE: &[u8] = b"\x89HDF\r\n\x1a\n";
/// Largest decompressed size of one variable vdyn accepts (guards against zip bombs).
const MAX_VARIABLE_BYTES: u64 = 1 << 31;

fn bad(path: &Path, what: impl Into<String>) -> Error {
    Error::file(
        path,
        what,
        "re-save it from MATLAB/Octave with save(..., '-v7') or scipy.io.savemat",
    )
}

/// A bounds-checked little/big-endian byte cursor.
struct Cursor<'a> {
    b: &'a [u8],
    pos: usize,
    big: bool,
}

impl<'a> Cursor<'a> {
    fn u32(&mut self) -> Option<u32> {
        let s = self.b.get(self.pos..self.pos.checked_add(4)?)?;
        self.pos += 4;
        let a = [s[0], s[1], s[2], s[3]];
        Some(if self.big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        })
    }

    /// Reads one data element: (type, payload); advances past the payload and its padding
    /// to 8 bytes (compressed elements are not padded).
    fn element(&mut self) -> Option<(u32, &'a [u8])> {
        let first = self.u32()?;
        if first >> 16 != 0 {
            // Small data element format: type and size in one word, data in the next four.
            let n = (first >> 16) as usize;
            let ty = first & 0xffff;
            if n > 4 {
                return None;
            }
            let s = self.b.get(self.pos..self.pos + n)?;
            self.pos += 4;
            return Some((ty, s));
        }
        let n = self.u32()? as usize;
        let end = self.pos.checked_add(n)?;
        let s = self.b.get(self.pos..end)?;
        self.pos = if first == MI_COMPRESSED {
            end
        } else {
            end.checked_add((8 - n % 8) % 8)?.min(self.b.len())
        };
        Some((first, s))
    }
}

fn i32s(data: &[u8], big: bool) -> Vec<i64> {
    data.chunks_exact(4)
        .map(|c| {
            let a = [c[0], c[1], c[2], c[3]];
            (if big {
                i32::from_be_bytes(a)
            } else {
                i32::from_le_bytes(a)
            }) as i64
        })
        .collect()
}

/// Parses the body of a miMATRIX element into a [`VarInfo`]. `None` means malformed.
fn parse_matrix(body: &[u8], big: bool) -> Option<VarInfo> {
    let mut c = Cursor {
        b: body,
        pos: 0,
        big,
    };
    let (ty, flags) = c.element()?;
    if ty != MI_UINT32 || flags.len() < 8 {
        return None;
    }
    let f = if big {
        u32::from_be_bytes([flags[0], flags[1], flags[2], flags[3]])
    } else {
        u32::from_le_bytes([flags[0], flags[1], flags[2], flags[3]])
    };
    let class = MatClass::from_code((f & 0xff) as u8);
    let complex = f & 0x0800 != 0;
    let (ty, dims) = c.element()?;
    if ty != MI_INT32 {
        return None;
    }
    let dims = i32s(dims, big);
    if dims.len() < 2 || dims.iter().any(|&d| d < 0) {
        return None;
    }
    let dims: Vec<usize> = dims.into_iter().map(|d| d as usize).collect();
    let (ty, name) = c.element()?;
    if ty != MI_INT8 && ty != 2 {
        return None;
    }
    let name = String::from_utf8_lossy(name)
        .trim_end_matches('\0')
        .to_string();
    let mut fields = Vec::new();
    if class == MatClass::Struct {
        // Field name length, then the names, fixed width.
        if let Some((_, len)) = c.element() {
            let len = i32s(len, big).first().copied().unwrap_or(0).max(1) as usize;
            if let Some((_, names)) = c.element() {
                fields = names
                    .chunks(len)
                    .map(|n| {
                        String::from_utf8_lossy(n)
                            .trim_end_matches('\0')
                            .to_string()
                    })
                    .filter(|n| !n.is_empty())
                    .collect();
            }
        }
    } else if class.is_numeric() {
        // The real part must be present and hold as many values as the dimensions say.
        let numel = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d))?;
        let (ty, real) = c.element()?;
        let width = match ty {
            1 | 2 => 1,
            3 | 4 => 2,
            5..=7 => 4,
            9 | 12 | 13 => 8,
            _ => return None,
        };
        if real.len() != numel.checked_mul(width)? {
            return None;
        }
    }
    Some(VarInfo {
        name,
        dims,
        class,
        complex,
        fields,
    })
}

/// Reads a file's bytes, mapping I/O errors to input errors that name the file.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::file(
            path,
            "file not found",
            "check the path (or --data-dir); `vdyn synth` regenerates the sample data",
        ),
        _ => Error::file(
            path,
            format!("cannot read file ({e})"),
            "check its permissions",
        ),
    })
}

/// Lists the variables of a MAT-file Level 5 file, checking its structure.
pub fn scan(path: &Path, bytes: &[u8]) -> Result<Vec<VarInfo>> {
    if bytes.is_empty() {
        return Err(bad(path, "empty file (0 bytes), not a MAT file"));
    }
    if bytes.starts_with(HDF5_SIGNATURE)
        || bytes.get(512..520) == Some(HDF5_SIGNATURE)
        || bytes.starts_with(b"MATLAB 7.3")
    {
        return Err(Error::file(
            path,
            "MATLAB v7.3 (HDF5) file, which vdyn does not read",
            "re-save it with save(..., '-v7') in MATLAB",
        ));
    }
    if bytes.len() < 128 || !bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        return Err(bad(
            path,
            "not a MAT-file Level 5 (no 'MATLAB 5.0 MAT-file' header)",
        ));
    }
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => return Err(bad(path, "MAT header has no valid endian indicator")),
    };
    let mut c = Cursor {
        b: bytes,
        pos: 128,
        big,
    };
    let mut vars = Vec::new();
    while c.pos < bytes.len() {
        if bytes.len() - c.pos < 8 {
            // Trailing padding after the last element.
            if bytes[c.pos..].iter().all(|&b| b == 0) {
                break;
            }
            return Err(truncated(path, &vars));
        }
        let Some((ty, body)) = c.element() else {
            return Err(truncated(path, &vars));
        };
        let info = match ty {
            MI_MATRIX if body.is_empty() => continue,
            MI_MATRIX => parse_matrix(body, big),
            MI_COMPRESSED => {
                let mut out = Vec::new();
                let ok = flate2::read::ZlibDecoder::new(body)
                    .take(MAX_VARIABLE_BYTES)
                    .read_to_end(&mut out)
                    .is_ok();
                if !ok {
                    return Err(truncated(path, &vars));
                }
                let mut ic = Cursor {
                    b: &out,
                    pos: 0,
                    big,
                };
                match ic.element() {
                    Some((MI_MATRIX, inner)) => parse_matrix(inner, big),
                    _ => None,
                }
            }
            _ => continue,
        };
        match info {
            Some(v) => vars.push(v),
            None => return Err(truncated(path, &vars)),
        }
    }
    Ok(vars)
}

fn truncated(path: &Path, vars: &[VarInfo]) -> Error {
    let after = match vars.last() {
        Some(v) => format!(" after variable '{}'", v.name),
        None => String::new(),
    };
    bad(path, format!("truncated or corrupt MAT file{after}"))
}

/// Describes the variables of a file in one line: `t 3000x1 double, ay 3000x1 double`.
pub fn describe(vars: &[VarInfo]) -> String {
    if vars.is_empty() {
        return "no variables".into();
    }
    vars.iter()
        .map(|v| format!("{} {} {}", v.name, v.size_string(), v.class.name()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reads every numeric variable of a MAT file as real f64 arrays. Struct, cell, char,
/// sparse and complex variables are reported as errors only when [`read`]'s caller asks for
/// them by name ([`MatContents::get`]); here they are listed in `vars`.
pub struct MatContents {
    /// The file the contents came from.
    pub path: std::path::PathBuf,
    /// All variables the file holds, readable or not.
    pub vars: Vec<VarInfo>,
    arrays: Vec<MatArray>,
}

impl MatContents {
    /// The numeric variable `name`, or a clear error when it is absent or not plain numeric.
    pub fn get(&self, name: &str) -> Result<&MatArray> {
        if let Some(a) = self.arrays.iter().find(|a| a.name == name) {
            return Ok(a);
        }
        let path = &self.path;
        match self.vars.iter().find(|v| v.name == name) {
            Some(v) if v.complex => Err(Error::file(
                path,
                format!("variable '{name}' is complex"),
                "vdyn reads real signals; save real(x) instead",
            )),
            Some(v) => Err(Error::file(
                path,
                format!(
                    "variable '{name}' is a {} {}",
                    v.size_string(),
                    v.class.name()
                ),
                "vdyn reads plain numeric vectors; save each channel as its own double variable",
            )),
            None => {
                let structs: Vec<&VarInfo> = self
                    .vars
                    .iter()
                    .filter(|v| v.class == MatClass::Struct)
                    .collect();
                if let Some(s) = structs.iter().find(|s| s.fields.iter().any(|f| f == name)) {
                    return Err(Error::file(
                        path,
                        format!(
                            "'{name}' is a field of struct '{}' (fields: {}); vdyn reads plain numeric vectors",
                            s.name,
                            s.fields.join(", ")
                        ),
                        format!("save the fields as variables: save(file, '-struct', '{}', '-v7')", s.name),
                    ));
                }
                Err(Error::file(
                    path,
                    format!(
                        "required variable '{name}' missing (the file has: {})",
                        describe(&self.vars)
                    ),
                    "add it, or map another variable to it in the [channels] table of vehicle.toml",
                ))
            }
        }
    }

    /// The readable numeric arrays.
    pub fn arrays(&self) -> &[MatArray] {
        &self.arrays
    }
}

fn to_f64(d: &matfile::NumericData) -> (Vec<f64>, bool) {
    use matfile::NumericData::*;
    macro_rules! conv {
        ($r:expr, $i:expr) => {
            ($r.iter().map(|&x| x as f64).collect(), $i.is_some())
        };
    }
    match d {
        Int8 { real, imag } => conv!(real, imag),
        UInt8 { real, imag } => conv!(real, imag),
        Int16 { real, imag } => conv!(real, imag),
        UInt16 { real, imag } => conv!(real, imag),
        Int32 { real, imag } => conv!(real, imag),
        UInt32 { real, imag } => conv!(real, imag),
        Int64 { real, imag } => conv!(real, imag),
        UInt64 { real, imag } => conv!(real, imag),
        Single { real, imag } => conv!(real, imag),
        Double { real, imag } => (real.clone(), imag.is_some()),
    }
}

/// Reads a MAT file: scans it, then reads its numeric variables.
pub fn read(path: &Path) -> Result<MatContents> {
    let bytes = read_bytes(path)?;
    read_from_bytes(path, &bytes)
}

thread_local! {
    static QUIET_PANIC: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// True while a panic is being caught on purpose (the third-party parser on bytes the scan
/// accepted): the command line's panic hook stays silent then.
pub fn panic_is_expected() -> bool {
    QUIET_PANIC.with(|q| q.get())
}

/// [`read`] on bytes already in memory (`path` only names them in errors).
pub fn read_from_bytes(path: &Path, bytes: &[u8]) -> Result<MatContents> {
    let vars = scan(path, bytes)?;
    QUIET_PANIC.with(|q| q.set(true));
    let parsed = std::panic::catch_unwind(|| matfile::MatFile::parse(bytes));
    QUIET_PANIC.with(|q| q.set(false));
    let mf = match parsed {
        Ok(Ok(m)) => m,
        _ => return Err(bad(path, "MAT file could not be parsed")),
    };
    let mut arrays = Vec::new();
    for a in mf.arrays() {
        let (data, complex) = to_f64(a.data());
        if complex {
            continue;
        }
        arrays.push(MatArray {
            name: a.name().to_string(),
            dims: a.size().clone(),
            data,
        });
    }
    Ok(MatContents {
        path: path.to_path_buf(),
        vars,
        arrays,
    })
}

fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn pad8(out: &mut Vec<u8>) {
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
}

/// Encodes arrays as an uncompressed MAT-file Level 5 (little endian, real doubles).
pub fn encode(arrays: &[MatArray], description: &str) -> Vec<u8> {
    let mut out = Vec::new();
    let mut header = format!("MATLAB 5.0 MAT-file, written by vdyn: {description}").into_bytes();
    header.truncate(116);
    header.resize(116, b' ');
    out.extend_from_slice(&header);
    out.extend_from_slice(&[0u8; 8]);
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    for a in arrays {
        let mut body = Vec::new();
        put_u32(&mut body, MI_UINT32);
        put_u32(&mut body, 8);
        put_u32(&mut body, 6); // class double, no flags
        put_u32(&mut body, 0);
        put_u32(&mut body, MI_INT32);
        put_u32(&mut body, 4 * a.dims.len() as u32);
        for &d in &a.dims {
            body.extend_from_slice(&(d as i32).to_le_bytes());
        }
        pad8(&mut body);
        put_u32(&mut body, MI_INT8);
        put_u32(&mut body, a.name.len() as u32);
        body.extend_from_slice(a.name.as_bytes());
        pad8(&mut body);
        put_u32(&mut body, MI_DOUBLE);
        put_u32(&mut body, 8 * a.data.len() as u32);
        for &x in &a.data {
            body.extend_from_slice(&x.to_le_bytes());
        }
        pad8(&mut body);
        put_u32(&mut out, MI_MATRIX);
        put_u32(&mut out, body.len() as u32);
        out.extend_from_slice(&body);
    }
    out
}

/// Writes arrays to a MAT file atomically.
pub fn write(path: &Path, arrays: &[MatArray], description: &str) -> Result<()> {
    crate::io::atomic::write(path, &encode(arrays, description))
}
