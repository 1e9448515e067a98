//! MAT-file Level 5 (MATLAB `-v6`, `-v7` with compressed variables; Octave and scipy write
//! it too): a bounds-checked walk over the file's top-level data elements, read in one
//! streaming pass.
//!
//! Layout: a 128-byte header (text, subsystem offset, version, endian indicator `IM` or
//! `MI` at bytes 126..128), then data elements, each a tag (type, byte count; or the small
//! format with both in one word and up to 4 bytes of data) and its payload padded to 8
//! bytes. A variable is a miMATRIX element (array flags with the class and the complex
//! flag, dimensions, name, then the real part and, if complex, the imaginary part), or a
//! miCOMPRESSED element holding one zlib-compressed miMATRIX. A 1×1 struct's fields follow
//! its field names as miMATRIX elements of their own, read as `struct.field` to
//! [`MAX_STRUCT_DEPTH`].
//!
//! The walk reads each element from its source (a file, or bytes in memory) in order and
//! once: the header's sub-elements one by one, then the real part in windows of 64 KiB
//! decoded straight into the variable's final vector, whose size the dimensions give before
//! anything is read. Nothing of the file is held beside the vectors: an uncompressed
//! element's data is read from the source into the vector, a compressed one is inflated
//! into it. Every variable's declared size is checked against the [`Limits`] before its
//! data is touched, and no element is read beyond its declared size or the file's end.
//!
//! Without `data` (a listing), an uncompressed element's data is seeked past and a
//! compressed variable is inflated only as far as its header. A compressed 1×1 struct is
//! the exception: its fields' headers lie between their data in one zlib stream, which
//! cannot be seeked, so listing it inflates the whole struct, discarding the data through a
//! 64 KiB buffer (memory stays bounded; time grows with the struct's size).

use crate::array::{MatClass, Scanned, VarInfo};
use crate::error::{Error, Format, Result};
use crate::limits::{Budget, Limits};
use crate::printable;
use std::io::{Read, Seek, SeekFrom};

pub(crate) const MI_INT8: u32 = 1;
pub(crate) const MI_UINT32: u32 = 6;
pub(crate) const MI_INT32: u32 = 5;
pub(crate) const MI_DOUBLE: u32 = 9;
pub(crate) const MI_MATRIX: u32 = 14;
pub(crate) const MI_COMPRESSED: u32 = 15;

/// Bytes read or inflated at a time into a variable's vector (a multiple of every width).
const WINDOW: usize = 1 << 16;
/// Largest dimensions sub-element read (bytes): 1024 dimensions.
const MAX_DIMS_BYTES: usize = 4096;
/// Largest name or field-names sub-element read (bytes).
const MAX_NAMES_BYTES: usize = 1 << 22;

/// A source a walk reads from, in order: a file or bytes in memory (skipping seeks), or a
/// compressed variable's inflater (skipping inflates and discards).
pub(crate) trait Input: Read {
    /// Moves `n` bytes ahead.
    fn skip(&mut self, n: u64) -> std::io::Result<()>;
}

/// A seekable source: a file (through a buffered reader) or bytes in memory.
pub(crate) struct Seekable<R>(pub(crate) R);

impl<R: Read> Read for Seekable<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.0.read(buf)
    }
}

impl<R: Read + Seek> Input for Seekable<R> {
    fn skip(&mut self, n: u64) -> std::io::Result<()> {
        let n = i64::try_from(n).map_err(std::io::Error::other)?;
        self.0.seek_relative(n)
    }
}

/// A compressed element's inflater: a zlib stream cannot be seeked.
struct Inflating<R: Read>(flate2::read::ZlibDecoder<R>);

impl<R: Read> Read for Inflating<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.0.read(buf)
    }
}

impl<R: Read> Input for Inflating<R> {
    fn skip(&mut self, n: u64) -> std::io::Result<()> {
        let got = std::io::copy(&mut (&mut self.0).take(n), &mut std::io::sink())?;
        if got < n {
            return Err(std::io::ErrorKind::UnexpectedEof.into());
        }
        Ok(())
    }
}

/// The unread rest of one data element's payload in its source: reads never go beyond the
/// declared byte count. `None` from any method means malformed or cut short.
struct Body<'a, I: Input> {
    input: &'a mut I,
    /// Bytes of the payload not yet read.
    left: u64,
    /// Bytes of the payload read so far (offsets in messages).
    done: u64,
    big: bool,
}

impl<'a, I: Input> Body<'a, I> {
    fn new(input: &'a mut I, len: u64, big: bool) -> Self {
        Body {
            input,
            left: len,
            done: 0,
            big,
        }
    }

    fn bytes(&mut self, buf: &mut [u8]) -> Option<()> {
        let n = buf.len() as u64;
        if n > self.left {
            return None;
        }
        self.input.read_exact(buf).ok()?;
        self.left -= n;
        self.done += n;
        Some(())
    }

    fn skip(&mut self, n: u64) -> Option<()> {
        if n > self.left {
            return None;
        }
        self.input.skip(n).ok()?;
        self.left -= n;
        self.done += n;
        Some(())
    }

    /// Skips the padding after a sub-element of `n` bytes (to 8 bytes; a payload may end
    /// without it).
    fn pad(&mut self, n: u64) -> Option<()> {
        self.skip(((8 - n % 8) % 8).min(self.left))
    }

    fn word(&self, b: &[u8]) -> u32 {
        let a = [b[0], b[1], b[2], b[3]];
        if self.big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    }

    /// A sub-element's tag: type, byte count, and the data of the small format (type and
    /// count in one word, up to 4 bytes of data in the next).
    fn tag(&mut self) -> Option<(u32, usize, Option<[u8; 4]>)> {
        let mut t = [0u8; 8];
        self.bytes(&mut t)?;
        let first = self.word(&t[..4]);
        if first >> 16 != 0 {
            let n = (first >> 16) as usize;
            if n > 4 {
                return None;
            }
            return Some((first & 0xffff, n, Some([t[4], t[5], t[6], t[7]])));
        }
        Some((first, self.word(&t[4..]) as usize, None))
    }

    /// A whole sub-element of at most `max` bytes (a header part): type and payload.
    fn element(&mut self, max: usize) -> Option<(u32, Vec<u8>)> {
        let (ty, n, small) = self.tag()?;
        if let Some(d) = small {
            return Some((ty, d[..n].to_vec()));
        }
        if n > max {
            return None;
        }
        let mut v = vec![0u8; n];
        self.bytes(&mut v)?;
        self.pad(n as u64)?;
        Some((ty, v))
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

/// The header of a miMATRIX element: flags, dimensions, name (and a struct's field names).
struct Header {
    info: VarInfo,
    /// Number of elements, when the dimensions multiply without overflow.
    numel: Option<usize>,
}

/// Reads the header of a miMATRIX payload, sub-element by sub-element; the body is left at
/// the real part (or a struct's first field). `None` means malformed or cut short.
fn read_header<I: Input>(b: &mut Body<I>) -> Option<Header> {
    let big = b.big;
    let (ty, flags) = b.element(64)?;
    if ty != MI_UINT32 || flags.len() < 8 {
        return None;
    }
    let f = b.word(&flags[..4]);
    let mut class = MatClass::from_code((f & 0xff) as u8);
    let complex = f & 0x0800 != 0;
    // MATLAB's logical is a uint8 array with the logical flag.
    if f & 0x0200 != 0 && class == MatClass::UInt8 {
        class = MatClass::Logical;
    }
    let (ty, dims) = b.element(MAX_DIMS_BYTES)?;
    if ty != MI_INT32 {
        return None;
    }
    let dims = i32s(&dims, big);
    if dims.len() < 2 || dims.iter().any(|&d| d < 0) {
        return None;
    }
    let dims: Vec<usize> = dims.into_iter().map(|d| d as usize).collect();
    let numel = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    let (ty, name) = b.element(MAX_NAMES_BYTES)?;
    if ty != MI_INT8 && ty != 2 {
        return None;
    }
    let name = printable(String::from_utf8_lossy(&name).trim_end_matches('\0'));
    let mut fields = Vec::new();
    if class == MatClass::Struct && b.left > 0 {
        // Field name length, then the names, fixed width.
        if let Some((_, len)) = b.element(64) {
            let len = i32s(&len, big).first().copied().unwrap_or(0).max(1) as usize;
            if let Some((_, names)) = b.element(MAX_NAMES_BYTES) {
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
        numel,
    })
}

/// Bytes per element of a numeric data type (miINT8 .. miUINT64), None for others.
pub(crate) fn width_of(ty: u32) -> Option<usize> {
    Some(match ty {
        1 | 2 => 1,
        3 | 4 => 2,
        5..=7 => 4,
        9 | 12 | 13 => 8,
        _ => return None,
    })
}

/// Appends the values of `real` (whole elements of the Level 5 type `ty`: 1 int8, 2 uint8,
/// 3 int16, 4 uint16, 5 int32, 6 uint32, 7 single, 9 double, 12 int64, 13 uint64) to `out`
/// as f64, in one vectorisable pass.
pub(crate) fn decode_into(ty: u32, big: bool, real: &[u8], out: &mut Vec<f64>) {
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            out.extend(real.chunks_exact($n).map(|ch| {
                let a: [u8; $n] = ch.try_into().unwrap_or([0; $n]);
                (if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }))
        };
    }
    match ty {
        1 => out.extend(real.iter().map(|&b| b as i8 as f64)),
        2 => out.extend(real.iter().map(|&b| b as f64)),
        3 => conv!(i16, 2),
        4 => conv!(u16, 2),
        5 => conv!(i32, 4),
        6 => conv!(u32, 4),
        7 => conv!(f32, 4),
        9 => conv!(f64, 8),
        12 => conv!(i64, 8),
        _ => conv!(u64, 8),
    }
}

/// Reads `n` bytes of values of type `ty` from `read` (which fills a buffer exactly or
/// fails) in windows of 64 KiB, decoding each into `out`. None: the source failed.
pub(crate) fn decode_windows(
    ty: u32,
    big: bool,
    n: usize,
    out: &mut Vec<f64>,
    mut read: impl FnMut(&mut [u8]) -> Option<()>,
) -> Option<()> {
    let mut buf = vec![0u8; WINDOW.min(n)];
    let mut left = n;
    while left > 0 {
        let k = left.min(buf.len());
        read(&mut buf[..k])?;
        decode_into(ty, big, &buf[..k], out);
        left -= k;
    }
    Some(())
}

/// The real part of a numeric variable (the sub-element after its header): `numel` values
/// of one numeric type, decoded into a vector of exactly that capacity when `keep`, else
/// checked present and of the declared size and skipped. None: malformed or cut short.
fn real_part<I: Input>(b: &mut Body<I>, numel: Option<usize>, keep: bool) -> Option<Vec<f64>> {
    let numel = numel?;
    let (ty, n, small) = b.tag()?;
    let width = width_of(ty)?;
    if n != numel.checked_mul(width)? {
        return None;
    }
    let mut out = Vec::new();
    if let Some(d) = small {
        decode_into(ty, b.big, &d[..n], &mut out);
    } else if keep {
        out.reserve_exact(numel);
        let big = b.big;
        decode_windows(ty, big, n, &mut out, |buf| b.bytes(buf))?;
        b.pad(n as u64)?;
    } else {
        b.skip(n as u64)?;
        b.pad(n as u64)?;
    }
    Some(out)
}

/// Why a part of a walk failed: malformed (the caller names where), or an error of its own.
enum Fail {
    Bad,
    Err(Error),
}

impl From<Error> for Fail {
    fn from(e: Error) -> Self {
        Fail::Err(e)
    }
}

/// One walk over a file: its byte order, whether numbers are decoded, and what is left of
/// the byte budget.
struct Walk {
    big: bool,
    data: bool,
    budget: Budget,
    /// The last top-level variable read whole, for the truncation message.
    last: Option<String>,
}

impl Walk {
    fn truncated(&self, offset: u64) -> Error {
        Error::Truncated {
            after: self.last.clone(),
            offset: offset as usize,
        }
    }

    /// Checks a variable's declared size (`bytes` of its element) against the limits
    /// before its data is touched.
    fn check(budget: &mut Budget, h: &Header, bytes: u64) -> Result<()> {
        budget.charge(
            &h.info.name,
            &h.info.dims,
            h.numel,
            |_| bytes,
            Format::Level5,
        )?;
        Ok(())
    }

    /// One miMATRIX payload in `b`: its header (checked against the limits, charged
    /// `bytes`), then a numeric variable's real part (read into its vector with `data`,
    /// else checked and skipped; with `lazy`, not touched: a top-level compressed
    /// variable's rest is never inflated) or a 1×1 struct's fields. What follows (an
    /// imaginary part) is left in `b` for the caller. `name` renames a struct field.
    fn matrix<I: Input>(
        &mut self,
        b: &mut Body<I>,
        bytes: u64,
        name: Option<String>,
        lazy: bool,
        depth: usize,
    ) -> std::result::Result<Scanned, Fail> {
        let mut h = read_header(b).ok_or(Fail::Bad)?;
        if let Some(n) = name {
            h.info.name = n;
        }
        Self::check(&mut self.budget, &h, bytes)?;
        let numeric = h.info.class.is_numeric();
        let keep = self.data && numeric && !h.info.complex;
        let data = if numeric && (keep || !lazy) {
            let v = real_part(b, h.numel, keep).ok_or(Fail::Bad)?;
            keep.then_some(v)
        } else {
            None
        };
        let fields = self.struct_fields(b, &h, depth)?;
        Ok(Scanned {
            info: h.info,
            data,
            fields,
        })
    }

    /// The fields of a 1×1 struct variable whose header is `h` (empty for anything else),
    /// read from `b`: each field's miMATRIX follows the field names, in their order; fields
    /// are named `struct.field`, nested structs recursively to [`MAX_STRUCT_DEPTH`]. Struct
    /// arrays (more than one element) are listed without fields: their fields are not
    /// arrays of their own. A field's bytes are within its struct's, already charged: a
    /// field is checked against the samples limit only.
    fn struct_fields<I: Input>(
        &mut self,
        b: &mut Body<I>,
        h: &Header,
        depth: usize,
    ) -> std::result::Result<Vec<Scanned>, Fail> {
        if h.info.class != MatClass::Struct || h.numel != Some(1) || depth >= MAX_STRUCT_DEPTH {
            return Ok(Vec::new());
        }
        let mut out = Vec::new();
        for field in &h.info.fields {
            let name = format!("{}.{field}", h.info.name);
            let offset = b.done as usize;
            let bad_field = || {
                Fail::Err(Error::StructField {
                    name: name.clone(),
                    offset,
                })
            };
            let (ty, n, small) = b.tag().ok_or_else(bad_field)?;
            if ty != MI_MATRIX || (small.is_some() && n > 0) {
                return Err(bad_field());
            }
            if n == 0 {
                // An empty field ([]) is a 0x0 double.
                out.push(Scanned {
                    info: VarInfo {
                        name,
                        dims: vec![0, 0],
                        class: MatClass::Double,
                        complex: false,
                        fields: Vec::new(),
                    },
                    data: self.data.then(Vec::new),
                    fields: Vec::new(),
                });
                continue;
            }
            if n as u64 > b.left {
                return Err(bad_field());
            }
            let mut fb = Body::new(&mut *b.input, n as u64, b.big);
            let s = match self.matrix(&mut fb, 0, Some(name.clone()), false, depth + 1) {
                Ok(s) => s,
                Err(Fail::Bad) => return Err(bad_field()),
                Err(e) => return Err(e),
            };
            let rest = fb.left;
            fb.skip(rest).ok_or_else(bad_field)?;
            b.left -= n as u64;
            b.done += n as u64;
            b.pad(n as u64).ok_or_else(bad_field)?;
            out.push(s);
        }
        Ok(out)
    }

    /// Inflates a compressed element (`n` bytes of `r` from the current position): first
    /// its tag, whose declared size is checked against the budget with its header, then
    /// (with `data`) the real part straight into its vector, or a 1×1 struct's fields.
    /// Nothing beyond the declared size is inflated, and nothing at all beyond the header
    /// of a variable whose numbers are not wanted.
    fn inflate<R: Read>(&mut self, r: R, offset: u64) -> Result<Scanned> {
        let mut z = Inflating(flate2::read::ZlibDecoder::new(r));
        let mut tag = [0u8; 8];
        if z.read_exact(&mut tag).is_err() {
            return Err(self.truncated(offset));
        }
        let mut b = Body::new(&mut z, 0, self.big);
        let (ty, declared) = (b.word(&tag[..4]), b.word(&tag[4..]) as u64);
        if ty != MI_MATRIX {
            return Err(self.truncated(offset));
        }
        b.left = declared;
        let s = match self.matrix(&mut b, declared, None, true, 0) {
            Ok(s) => s,
            Err(Fail::Bad) => return Err(self.truncated(offset)),
            Err(Fail::Err(e)) => return Err(e),
        };
        // A struct was inflated to its end: it must hold as many bytes as declared.
        let rest = b.left;
        if s.info.class == MatClass::Struct && s.info.numel() == 1 && b.skip(rest).is_none() {
            return Err(self.truncated(offset));
        }
        Ok(s)
    }
}

/// Deepest struct nesting read.
pub const MAX_STRUCT_DEPTH: usize = 4;

/// Walks a Level 5 file held in memory; with `data`, decodes the real numeric variables.
pub(crate) fn read(bytes: &[u8], data: bool, limits: &Limits) -> Result<Vec<Scanned>> {
    read_from(
        std::io::Cursor::new(bytes),
        bytes.len() as u64,
        data,
        limits,
    )
}

/// Walks a Level 5 file of `len` bytes read from `r` (positioned anywhere) in one pass,
/// element by element; with `data`, decodes the real numeric variables into their vectors.
pub(crate) fn read_from<R: Read + Seek>(
    mut r: R,
    len: u64,
    data: bool,
    limits: &Limits,
) -> Result<Vec<Scanned>> {
    let mut head = [0u8; 128];
    r.seek(SeekFrom::Start(0))?;
    if len < 128 || r.read_exact(&mut head).is_err() || !head.starts_with(b"MATLAB 5.0 MAT-file") {
        return Err(Error::NotMat);
    }
    let big = match &head[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => return Err(Error::NoEndian),
    };
    let mut w = Walk {
        big,
        data,
        budget: Budget::new(limits),
        last: None,
    };
    let word = |b: &[u8]| {
        let a = [b[0], b[1], b[2], b[3]];
        if big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    };
    let mut out: Vec<Scanned> = Vec::new();
    let mut pos = 128u64;
    while pos < len {
        let offset = pos;
        r.seek(SeekFrom::Start(pos))?;
        if len - pos < 8 {
            // Trailing padding after the last element.
            let mut tail = Vec::new();
            (&mut r).take(8).read_to_end(&mut tail)?;
            if tail.iter().all(|&b| b == 0) {
                break;
            }
            return Err(w.truncated(offset));
        }
        let mut tag = [0u8; 8];
        r.read_exact(&mut tag).map_err(|_| w.truncated(offset))?;
        let first = word(&tag[..4]);
        if first >> 16 != 0 {
            // A small element at the top level holds no variable.
            let (ty, n) = (first & 0xffff, first >> 16);
            if n > 4 || (n > 0 && (ty == MI_MATRIX || ty == MI_COMPRESSED)) {
                return Err(w.truncated(offset));
            }
            pos += 8;
            continue;
        }
        let n = word(&tag[4..]) as u64;
        let end = pos + 8 + n;
        if end > len {
            return Err(w.truncated(offset));
        }
        pos = if first == MI_COMPRESSED {
            end
        } else {
            (end + (8 - n % 8) % 8).min(len)
        };
        let scanned = match first {
            MI_MATRIX if n == 0 => continue,
            MI_MATRIX => {
                let mut input = Seekable(&mut r);
                let mut b = Body::new(&mut input, n, big);
                match w.matrix(&mut b, n, None, false, 0) {
                    Ok(s) => s,
                    Err(Fail::Bad) => return Err(w.truncated(offset)),
                    Err(Fail::Err(e)) => return Err(e),
                }
            }
            MI_COMPRESSED => w.inflate((&mut r).take(n), offset)?,
            _ => continue,
        };
        w.last = Some(scanned.info.name.clone());
        scanned.flatten_into(&mut out);
    }
    Ok(out)
}
