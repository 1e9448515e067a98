//! MAT-file reading (Level 5 here, v7.3 HDF5 in [`super::mat73`]) and Level 5 writing.
//!
//! Reading walks the file's top-level data elements with vdyn's own bounds-checked parser,
//! lists every variable (name, dimensions, class, complex flag) and decodes the real numeric
//! ones, with the fields of a 1×1 struct as `struct.field` variables, so that vdyn can say
//! exactly what is wrong with a file: a truncated one, a cell or char variable, complex
//! data. A file with an HDF5 signature (at 0 or behind the 512-byte MAT header) goes to
//! [`super::mat73`]. A file is untrusted input:
//! its size and every variable's declared size are checked against [`Limits`] before
//! anything is inflated, each compressed variable is inflated once and never beyond its
//! declared size, and [`scan`] lists a file from the headers alone. (The `matfile` crate,
//! which vdyn read the numbers with before, inflates every variable in full and silently
//! skips struct/cell/char variables and the tail of a truncated file; it stays as the
//! independent decoder the tests compare vdyn's with.)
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

/// Limits on what one MAT file may make vdyn read: a file is untrusted input, and a small
/// compressed file can declare (or inflate to) gigabytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest number of bytes one file may hold or inflate to, over all its variables.
    pub max_input_bytes: u64,
    /// Largest number of elements of one variable (samples of a channel).
    pub max_samples: u64,
}

/// Default [`Limits::max_input_bytes`]: 2 GiB.
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 2 << 30;
/// Default [`Limits::max_samples`]: 50 million (400 MB of doubles; 14 h at 1 kHz).
pub const DEFAULT_MAX_SAMPLES: u64 = 50_000_000;

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_input_bytes: DEFAULT_MAX_INPUT_BYTES,
            max_samples: DEFAULT_MAX_SAMPLES,
        }
    }
}

static LIMITS: std::sync::Mutex<Limits> = std::sync::Mutex::new(Limits {
    max_input_bytes: DEFAULT_MAX_INPUT_BYTES,
    max_samples: DEFAULT_MAX_SAMPLES,
});

/// Sets the limits every later [`read`] uses (the command line sets them from
/// `--max-input`, `--max-samples` or `[limits]` of vehicle.toml).
pub fn set_limits(l: Limits) {
    if let Ok(mut g) = LIMITS.lock() {
        *g = l;
    }
}

/// The limits in force.
pub fn limits() -> Limits {
    LIMITS.lock().map(|g| *g).unwrap_or_default()
}

/// A byte count for messages: "1.6 GB", "512 MiB".
pub fn bytes_text(n: u64) -> String {
    if n >= 1 << 30 && n.is_multiple_of(1 << 30) {
        format!("{} GiB", n >> 30)
    } else if n >= 1 << 20 && n.is_multiple_of(1 << 20) {
        format!("{} MiB", n >> 20)
    } else if n >= 1_000_000_000 {
        format!("{:.1} GB", n as f64 / 1e9)
    } else if n >= 1_000_000 {
        format!("{:.1} MB", n as f64 / 1e6)
    } else {
        format!("{n} bytes")
    }
}

fn over_limit(path: &Path, what: String, limit: String, option: &str) -> Error {
    Error::file(
        path,
        format!("{what} (limit {limit})"),
        format!("raise it with {option} or [limits] in vehicle.toml if the file is trusted"),
    )
}

/// The header of a miMATRIX element: flags, dimensions, name (and a struct's field names),
/// and where the real part starts.
struct Header {
    info: VarInfo,
    /// Offset of the data after the name (or the field names) in the body.
    rest: usize,
    /// Number of elements, when the dimensions multiply without overflow.
    numel: Option<usize>,
}

/// Parses the header of a miMATRIX body (which may be cut short after the header). `None`
/// means malformed.
fn parse_header(body: &[u8], big: bool) -> Option<Header> {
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
    let numel = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    let (ty, name) = c.element()?;
    if ty != MI_INT8 && ty != 2 {
        return None;
    }
    let name = printable(String::from_utf8_lossy(name).trim_end_matches('\0'));
    let mut fields = Vec::new();
    if class == MatClass::Struct {
        // Field name length, then the names, fixed width.
        if let Some((_, len)) = c.element() {
            let len = i32s(len, big).first().copied().unwrap_or(0).max(1) as usize;
            if let Some((_, names)) = c.element() {
                fields = names
                    .chunks(len)
                    .map(|n| printable(String::from_utf8_lossy(n).trim_end_matches('\0')))
                    .filter(|n| !n.is_empty())
                    .collect();
            }
        }
    }
    Some(Header {
        info: VarInfo {
            name,
            dims,
            class,
            complex,
            fields,
        },
        rest: c.pos,
        numel,
    })
}

/// Decodes the real part of a numeric miMATRIX body as f64. `None` means malformed (a real
/// part of the wrong size or type).
fn decode_real(body: &[u8], h: &Header, big: bool) -> Option<Vec<f64>> {
    let numel = h.numel?;
    let mut c = Cursor {
        b: body,
        pos: h.rest,
        big,
    };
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
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            real.chunks_exact($n)
                .map(|ch| {
                    let a: [u8; $n] = ch.try_into().unwrap_or([0; $n]);
                    (if big {
                        <$t>::from_be_bytes(a)
                    } else {
                        <$t>::from_le_bytes(a)
                    }) as f64
                })
                .collect()
        };
    }
    Some(match ty {
        1 => real.iter().map(|&b| b as i8 as f64).collect(),
        2 => real.iter().map(|&b| b as f64).collect(),
        3 => conv!(i16, 2),
        4 => conv!(u16, 2),
        5 => conv!(i32, 4),
        6 => conv!(u32, 4),
        7 => conv!(f32, 4),
        9 => conv!(f64, 8),
        12 => conv!(i64, 8),
        _ => conv!(u64, 8),
    })
}

/// Reads a file's bytes, mapping I/O errors to input errors that name the file; a file
/// larger than the input limit is refused before it is read.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let io_err = |e: std::io::Error| match e.kind() {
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
    };
    let lim = limits();
    let len = std::fs::metadata(path).map_err(io_err)?.len();
    if len > lim.max_input_bytes {
        return Err(over_limit(
            path,
            format!("the file holds {}", bytes_text(len)),
            bytes_text(lim.max_input_bytes),
            "--max-input",
        ));
    }
    std::fs::read(path).map_err(io_err)
}

/// One variable of a file: its header and, when read, its numbers.
struct Scanned {
    info: VarInfo,
    data: Option<Vec<f64>>,
    /// The fields of a 1×1 struct, named `struct.field`.
    fields: Vec<Scanned>,
}

/// Inflates a compressed element: first its tag, whose declared size is checked against the
/// budget, then its header, whose dimensions are checked against the samples limit, and
/// only then (with `data`) the rest, bounded by the declared size. Each variable is
/// inflated at most once.
fn inflate(
    path: &Path,
    body: &[u8],
    big: bool,
    data: bool,
    budget: &mut u64,
    lim: &Limits,
    vars: &[VarInfo],
) -> Result<Option<Scanned>> {
    let mut z = flate2::read::ZlibDecoder::new(body);
    let mut tag = [0u8; 8];
    if z.read_exact(&mut tag).is_err() {
        return Err(truncated(path, vars));
    }
    let word = |k: usize| {
        let a = [tag[k], tag[k + 1], tag[k + 2], tag[k + 3]];
        if big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    };
    if word(0) != MI_MATRIX {
        return Ok(None);
    }
    let declared = word(4) as u64;
    // The header: flags, dimensions and name lie within the first few hundred bytes.
    let head_len = declared.min(4096);
    let mut head = Vec::with_capacity(head_len as usize);
    // A short read is judged by the header parse; the declared size is checked below.
    let _ = (&mut z).take(head_len).read_to_end(&mut head);
    let Some(h) = parse_header(&head, big) else {
        return Err(truncated(path, vars));
    };
    check_header(path, &h, declared, budget, lim)?;
    // A struct is inflated in full (within its declared size) to list its fields.
    let is_struct = h.info.class == MatClass::Struct && h.numel == Some(1);
    if !is_struct && (!data || !h.info.class.is_numeric() || h.info.complex) {
        return Ok(Some(Scanned {
            info: h.info,
            data: None,
            fields: Vec::new(),
        }));
    }
    let have = head.len() as u64;
    let mut full = head;
    full.reserve_exact((declared - have) as usize);
    if (&mut z)
        .take(declared - have)
        .read_to_end(&mut full)
        .is_err()
        || (full.len() as u64) < declared
    {
        return Err(truncated(path, vars));
    }
    if is_struct {
        // The struct's own size was charged to the budget; its fields are within it.
        let mut unlimited = u64::MAX;
        let fields = struct_fields(path, &full, &h, big, data, &mut unlimited, lim, 0)?;
        return Ok(Some(Scanned {
            info: h.info,
            data: None,
            fields,
        }));
    }
    let Some(values) = decode_real(&full, &h, big) else {
        return Err(truncated(path, vars));
    };
    Ok(Some(Scanned {
        info: h.info,
        data: Some(values),
        fields: Vec::new(),
    }))
}

/// Checks a variable's declared size against the limits before its data is touched.
fn check_header(path: &Path, h: &Header, bytes: u64, budget: &mut u64, lim: &Limits) -> Result<()> {
    let name = &h.info.name;
    let Some(numel) = h.numel else {
        return Err(bad(
            path,
            format!(
                "variable '{name}' declares dimensions {} whose product overflows",
                h.info.size_string()
            ),
        ));
    };
    if numel as u64 > lim.max_samples {
        return Err(over_limit(
            path,
            format!("variable '{name}' declares {numel} elements"),
            format!("{} elements", lim.max_samples),
            "--max-samples",
        ));
    }
    if bytes > *budget {
        return Err(over_limit(
            path,
            format!("variable '{name}' would inflate to {}", bytes_text(bytes)),
            bytes_text(lim.max_input_bytes),
            "--max-input",
        ));
    }
    *budget -= bytes;
    Ok(())
}

/// Walks the file's elements; with `data`, decodes the real numeric variables too.
fn walk(path: &Path, bytes: &[u8], data: bool) -> Result<Vec<Scanned>> {
    if bytes.is_empty() {
        return Err(bad(path, "empty file (0 bytes), not a MAT file"));
    }
    if bytes.starts_with(HDF5_SIGNATURE)
        || bytes.get(512..520) == Some(HDF5_SIGNATURE)
        || bytes.starts_with(b"MATLAB 7.3")
    {
        return Ok(super::mat73::read(path, bytes, data)?
            .into_iter()
            .map(|v| Scanned {
                info: v.info,
                data: v.data,
                fields: Vec::new(),
            })
            .collect());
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
    let lim = limits();
    let mut budget = lim.max_input_bytes;
    let mut c = Cursor {
        b: bytes,
        pos: 128,
        big,
    };
    let mut out: Vec<Scanned> = Vec::new();
    let mut infos: Vec<VarInfo> = Vec::new();
    while c.pos < bytes.len() {
        if bytes.len() - c.pos < 8 {
            // Trailing padding after the last element.
            if bytes[c.pos..].iter().all(|&b| b == 0) {
                break;
            }
            return Err(truncated(path, &infos));
        }
        let Some((ty, body)) = c.element() else {
            return Err(truncated(path, &infos));
        };
        let scanned = match ty {
            MI_MATRIX if body.is_empty() => continue,
            MI_MATRIX => {
                let Some(h) = parse_header(body, big) else {
                    return Err(truncated(path, &infos));
                };
                check_header(path, &h, body.len() as u64, &mut budget, &lim)?;
                let values = if h.info.class.is_numeric() {
                    // The real part must be present and hold as many values as declared.
                    let Some(v) = decode_real(body, &h, big) else {
                        return Err(truncated(path, &infos));
                    };
                    (data && !h.info.complex).then_some(v)
                } else {
                    None
                };
                let fields = struct_fields(path, body, &h, big, data, &mut budget, &lim, 0)?;
                Scanned {
                    info: h.info,
                    data: values,
                    fields,
                }
            }
            MI_COMPRESSED => match inflate(path, body, big, data, &mut budget, &lim, &infos)? {
                Some(s) => s,
                None => return Err(truncated(path, &infos)),
            },
            _ => continue,
        };
        infos.push(scanned.info.clone());
        flatten(scanned, &mut out);
    }
    Ok(out)
}

/// A variable followed by its struct fields (depth first), each as its own entry.
fn flatten(mut s: Scanned, out: &mut Vec<Scanned>) {
    let fields = std::mem::take(&mut s.fields);
    out.push(s);
    for f in fields {
        flatten(f, out);
    }
}

/// Deepest struct nesting read.
const MAX_STRUCT_DEPTH: usize = 4;

/// The fields of a 1×1 struct variable whose header is `h` (empty for anything else): each
/// field's miMATRIX follows the field names, in their order; fields are named
/// `struct.field`, nested structs recursively to [`MAX_STRUCT_DEPTH`]. Struct arrays (more
/// than one element) are listed without fields: their channels are not vectors.
#[allow(clippy::too_many_arguments)]
fn struct_fields(
    path: &Path,
    body: &[u8],
    h: &Header,
    big: bool,
    data: bool,
    budget: &mut u64,
    lim: &Limits,
    depth: usize,
) -> Result<Vec<Scanned>> {
    if h.info.class != MatClass::Struct || h.numel != Some(1) || depth >= MAX_STRUCT_DEPTH {
        return Ok(Vec::new());
    }
    let mut c = Cursor {
        b: body,
        pos: h.rest,
        big,
    };
    let mut out = Vec::new();
    for field in &h.info.fields {
        let name = format!("{}.{field}", h.info.name);
        let what = format!("struct field '{name}' is truncated or corrupt");
        let bad_field = || bad(path, what.clone());
        let Some((ty, fb)) = c.element() else {
            return Err(bad_field());
        };
        if ty != MI_MATRIX {
            return Err(bad_field());
        }
        if fb.is_empty() {
            // An empty field ([]) is a 0x0 double.
            out.push(Scanned {
                info: VarInfo {
                    name,
                    dims: vec![0, 0],
                    class: MatClass::Double,
                    complex: false,
                    fields: Vec::new(),
                },
                data: data.then(Vec::new),
                fields: Vec::new(),
            });
            continue;
        }
        let Some(mut fh) = parse_header(fb, big) else {
            return Err(bad_field());
        };
        fh.info.name = name;
        check_header(path, &fh, 0, budget, lim)?;
        let values = if fh.info.class.is_numeric() {
            let Some(v) = decode_real(fb, &fh, big) else {
                return Err(bad_field());
            };
            (data && !fh.info.complex).then_some(v)
        } else {
            None
        };
        let sub = struct_fields(path, fb, &fh, big, data, budget, lim, depth + 1)?;
        out.push(Scanned {
            info: fh.info,
            data: values,
            fields: sub,
        });
    }
    Ok(out)
}

/// Lists the variables of a MAT-file Level 5 file from their headers: names, classes and
/// sizes come from the declared dimensions, and compressed variables are inflated only as
/// far as their headers.
pub fn scan(path: &Path, bytes: &[u8]) -> Result<Vec<VarInfo>> {
    Ok(walk(path, bytes, false)?
        .into_iter()
        .map(|s| s.info)
        .collect())
}

/// Lists the variables of a file on disk from their headers ([`scan`]).
pub fn list(path: &Path) -> Result<Vec<VarInfo>> {
    let bytes = read_bytes(path)?;
    scan(path, &bytes)
}

fn truncated(path: &Path, vars: &[VarInfo]) -> Error {
    let after = match vars.last() {
        Some(v) => format!(" after variable '{}'", v.name),
        None => String::new(),
    };
    bad(path, format!("truncated or corrupt MAT file{after}"))
}

/// A name from a file as it may be printed: control characters (a newline in a corrupt
/// name would break the one-line error) become `?`.
pub(crate) fn printable(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect()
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
#[derive(Clone, Debug)]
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
        match self.resolve(name)? {
            Some(var) => self.get_plain(&var),
            None => self.get_plain(name),
        }
    }

    /// The variable that holds `name`: `name` itself, or the field `s.name` of the file's one
    /// top-level struct `s` that has such a field (MATLAB's habit of saving a struct of
    /// channels). None: neither exists. Several structs with the field are an error: the
    /// choice is the user's, through [channels] with a dotted name.
    pub fn resolve(&self, name: &str) -> Result<Option<String>> {
        if self.vars.iter().any(|v| v.name == name) {
            return Ok(Some(name.to_string()));
        }
        let holders: Vec<String> = self
            .vars
            .iter()
            .filter(|v| v.class == MatClass::Struct && !v.name.contains('.'))
            .filter(|v| v.fields.iter().any(|f| f == name))
            .map(|v| format!("{}.{name}", v.name))
            .collect();
        match holders.len() {
            0 => Ok(None),
            1 => Ok(holders.into_iter().next()),
            _ => Err(Error::file(
                &self.path,
                format!("'{name}' is a field of several structs ({})", holders.join(", ")),
                format!(
                    "choose one in the [channels] table of vehicle.toml, e.g. {name} = {{ name = \"{}\" }}",
                    holders[0]
                ),
            )),
        }
    }

    /// [`get`](Self::get) without the struct lookup: the variable itself or why it is not
    /// readable.
    fn get_plain(&self, name: &str) -> Result<&MatArray> {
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
            None => Err(Error::file(
                path,
                format!(
                    "required variable '{name}' missing (the file has: {})",
                    describe(&self.vars)
                ),
                "add it, or map another variable to it in the [channels] table of vehicle.toml",
            )),
        }
    }

    /// The readable numeric arrays.
    pub fn arrays(&self) -> &[MatArray] {
        &self.arrays
    }

    /// Takes the numbers of the numeric variable `name` out (leaving it empty), so that a
    /// reader keeps one copy of them.
    pub fn take(&mut self, name: &str) -> Option<Vec<f64>> {
        self.arrays
            .iter_mut()
            .find(|a| a.name == name)
            .map(|a| std::mem::take(&mut a.data))
    }
}

/// Reads a MAT file: scans it and decodes its real numeric variables, each inflated once.
pub fn read(path: &Path) -> Result<MatContents> {
    let bytes = read_bytes(path)?;
    read_from_bytes(path, &bytes)
}

/// Always false: vdyn's own decoder does not panic. Kept for the command line's panic hook.
pub fn panic_is_expected() -> bool {
    false
}

/// [`read`] on bytes already in memory (`path` only names them in errors).
pub fn read_from_bytes(path: &Path, bytes: &[u8]) -> Result<MatContents> {
    let scanned = walk(path, bytes, true)?;
    let mut vars = Vec::with_capacity(scanned.len());
    let mut arrays = Vec::new();
    for s in scanned {
        if let Some(data) = s.data {
            arrays.push(MatArray {
                name: s.info.name.clone(),
                dims: s.info.dims.clone(),
                data,
            });
        }
        vars.push(s.info);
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
