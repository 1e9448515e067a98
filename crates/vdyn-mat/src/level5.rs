//! MAT-file Level 5 (MATLAB `-v6`, `-v7` with compressed variables; Octave and scipy write
//! it too): a bounds-checked walk over the file's top-level data elements.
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
//! Every variable's declared size is checked against the [`Limits`] before its data is
//! touched, and each compressed variable is inflated once and never beyond its declared
//! size; without `data` a compressed variable is inflated only as far as its header.

use crate::array::{MatClass, Scanned, VarInfo};
use crate::error::{Error, Format, Result};
use crate::limits::{Budget, Limits};
use crate::printable;
use std::io::Read;

pub(crate) const MI_INT8: u32 = 1;
pub(crate) const MI_UINT32: u32 = 6;
pub(crate) const MI_INT32: u32 = 5;
pub(crate) const MI_DOUBLE: u32 = 9;
pub(crate) const MI_MATRIX: u32 = 14;
pub(crate) const MI_COMPRESSED: u32 = 15;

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
    let mut class = MatClass::from_code((f & 0xff) as u8);
    let complex = f & 0x0800 != 0;
    // MATLAB's logical is a uint8 array with the logical flag.
    if f & 0x0200 != 0 && class == MatClass::UInt8 {
        class = MatClass::Logical;
    }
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

/// Bytes per element of a numeric data type (miINT8 .. miUINT64), None for others.
fn width_of(ty: u32) -> Option<usize> {
    Some(match ty {
        1 | 2 => 1,
        3 | 4 => 2,
        5..=7 => 4,
        9 | 12 | 13 => 8,
        _ => return None,
    })
}

/// Appends the values of `real` (whole elements of type `ty`) to `out` as f64.
fn decode_into(ty: u32, big: bool, real: &[u8], out: &mut Vec<f64>) {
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
    let width = width_of(ty)?;
    if real.len() != numel.checked_mul(width)? {
        return None;
    }
    let mut out = Vec::with_capacity(numel);
    decode_into(ty, big, real, &mut out);
    Some(out)
}

/// Decodes the real part of a numeric miMATRIX whose first bytes are `head` (the header
/// and the start of the data, cut anywhere) and whose rest comes from the inflater `z`:
/// inflated in pieces of 64 KiB straight into the final vector, never as a whole. `None`
/// means malformed or cut short.
fn decode_streamed(head: &[u8], z: &mut impl Read, h: &Header, big: bool) -> Option<Vec<f64>> {
    let numel = h.numel?;
    let tag = head.get(h.rest..h.rest.checked_add(8)?)?;
    let word = |k: usize| {
        let a = [tag[k], tag[k + 1], tag[k + 2], tag[k + 3]];
        if big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    };
    let (ty, n) = (word(0), word(4) as usize);
    let width = width_of(ty)?;
    if ty >> 16 != 0 || n != numel.checked_mul(width)? {
        return None;
    }
    let mut out = Vec::with_capacity(numel);
    let mut pending: Vec<u8> = head[h.rest + 8..].iter().take(n).copied().collect();
    let mut left = n - pending.len();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let whole = pending.len() - pending.len() % width;
        decode_into(ty, big, &pending[..whole], &mut out);
        pending.drain(..whole);
        if left == 0 {
            break;
        }
        let want = left.min(buf.len());
        let got = z.read(&mut buf[..want]).ok()?;
        if got == 0 {
            return None;
        }
        pending.extend_from_slice(&buf[..got]);
        left -= got;
    }
    (out.len() == numel).then_some(out)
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
    fn truncated(&self, offset: usize) -> Error {
        Error::Truncated {
            after: self.last.clone(),
            offset,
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

    /// The real numbers of a numeric variable (checked present and of the declared size
    /// even when not kept), None for other classes.
    fn values(&self, body: &[u8], h: &Header) -> Option<Option<Vec<f64>>> {
        if !h.info.class.is_numeric() {
            return Some(None);
        }
        let v = decode_real(body, h, self.big)?;
        Some((self.data && !h.info.complex).then_some(v))
    }

    /// A miMATRIX element at `offset` in the file.
    fn matrix(&mut self, body: &[u8], offset: usize) -> Result<Scanned> {
        let Some(h) = parse_header(body, self.big) else {
            return Err(self.truncated(offset));
        };
        Self::check(&mut self.budget, &h, body.len() as u64)?;
        // The real part must be present and hold as many values as declared.
        let Some(data) = self.values(body, &h) else {
            return Err(self.truncated(offset));
        };
        let fields = self.struct_fields(body, &h, 0)?;
        Ok(Scanned {
            info: h.info,
            data,
            fields,
        })
    }

    /// Inflates a compressed element at `offset`: first its tag, whose declared size is
    /// checked against the budget, then its header, whose dimensions are checked against
    /// the samples limit, and only then (with `data`) the rest, bounded by the declared
    /// size. Each variable is inflated at most once. None: it holds no miMATRIX.
    fn inflate(&mut self, body: impl Read, offset: usize) -> Result<Option<Scanned>> {
        let big = self.big;
        let mut z = flate2::read::ZlibDecoder::new(body);
        let mut tag = [0u8; 8];
        if z.read_exact(&mut tag).is_err() {
            return Err(self.truncated(offset));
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
            return Err(self.truncated(offset));
        };
        Self::check(&mut self.budget, &h, declared)?;
        // A struct is inflated in full (within its declared size) to list its fields.
        let is_struct = h.info.class == MatClass::Struct && h.numel == Some(1);
        if !is_struct && (!self.data || !h.info.class.is_numeric() || h.info.complex) {
            return Ok(Some(Scanned {
                info: h.info,
                data: None,
                fields: Vec::new(),
            }));
        }
        let have = head.len() as u64;
        if !is_struct && have < declared {
            // A numeric variable: inflated straight into its vector.
            let Some(values) = decode_streamed(&head, &mut z, &h, big) else {
                return Err(self.truncated(offset));
            };
            return Ok(Some(Scanned {
                info: h.info,
                data: Some(values),
                fields: Vec::new(),
            }));
        }
        let mut full = head;
        full.reserve_exact((declared - have) as usize);
        if (&mut z)
            .take(declared - have)
            .read_to_end(&mut full)
            .is_err()
            || (full.len() as u64) < declared
        {
            return Err(self.truncated(offset));
        }
        if is_struct {
            // The struct's own size was charged to the budget; its fields are within it.
            let fields = self.struct_fields(&full, &h, 0)?;
            return Ok(Some(Scanned {
                info: h.info,
                data: None,
                fields,
            }));
        }
        let Some(values) = decode_real(&full, &h, big) else {
            return Err(self.truncated(offset));
        };
        Ok(Some(Scanned {
            info: h.info,
            data: Some(values),
            fields: Vec::new(),
        }))
    }

    /// The fields of a 1×1 struct variable whose header is `h` (empty for anything else):
    /// each field's miMATRIX follows the field names, in their order; fields are named
    /// `struct.field`, nested structs recursively to [`MAX_STRUCT_DEPTH`]. Struct arrays
    /// (more than one element) are listed without fields: their fields are not arrays of
    /// their own. A field's bytes are within its struct's, already charged: a field is
    /// checked against the samples limit only.
    fn struct_fields(&mut self, body: &[u8], h: &Header, depth: usize) -> Result<Vec<Scanned>> {
        if h.info.class != MatClass::Struct || h.numel != Some(1) || depth >= MAX_STRUCT_DEPTH {
            return Ok(Vec::new());
        }
        let mut c = Cursor {
            b: body,
            pos: h.rest,
            big: self.big,
        };
        let mut out = Vec::new();
        for field in &h.info.fields {
            let name = format!("{}.{field}", h.info.name);
            let offset = c.pos;
            let bad_field = || Error::StructField {
                name: name.clone(),
                offset,
            };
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
                    data: self.data.then(Vec::new),
                    fields: Vec::new(),
                });
                continue;
            }
            let Some(mut fh) = parse_header(fb, self.big) else {
                return Err(bad_field());
            };
            fh.info.name = name.clone();
            Self::check(&mut self.budget, &fh, 0)?;
            let Some(data) = self.values(fb, &fh) else {
                return Err(bad_field());
            };
            let sub = self.struct_fields(fb, &fh, depth + 1)?;
            out.push(Scanned {
                info: fh.info,
                data,
                fields: sub,
            });
        }
        Ok(out)
    }
}

/// Deepest struct nesting read.
pub const MAX_STRUCT_DEPTH: usize = 4;

/// Lists a Level 5 file on disk from its variables' headers alone, reading at most 4 KiB of
/// each (inflated) element and seeking past the rest, so that memory does not grow with the
/// file. None: the file holds something this quick listing leaves to [`read`] (a struct,
/// whose fields follow its header; an element cut short or malformed, whose precise error
/// [`read`] gives; a top-level element of the small format).
pub(crate) fn scan_file(f: &mut std::fs::File, limits: &Limits) -> Option<Vec<Scanned>> {
    use std::io::{Seek, SeekFrom};
    let len = f.metadata().ok()?.len();
    let mut head = [0u8; 128];
    f.read_exact(&mut head).ok()?;
    if !head.starts_with(b"MATLAB 5.0 MAT-file") {
        return None;
    }
    let big = match &head[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => return None,
    };
    let mut budget = Budget::new(limits);
    let mut out = Vec::new();
    let mut pos = 128u64;
    let word = |b: &[u8], k: usize| {
        let a = [b[k], b[k + 1], b[k + 2], b[k + 3]];
        if big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    };
    while pos < len {
        if len - pos < 8 {
            return None;
        }
        f.seek(SeekFrom::Start(pos)).ok()?;
        let mut tag = [0u8; 8];
        f.read_exact(&mut tag).ok()?;
        let (ty, n) = (word(&tag, 0), word(&tag, 4) as u64);
        if ty >> 16 != 0 || pos + 8 + n > len {
            return None;
        }
        let mut body = Vec::with_capacity(4096);
        let declared = match ty {
            MI_MATRIX => {
                (&mut *f).take(n.min(4096)).read_to_end(&mut body).ok()?;
                n
            }
            MI_COMPRESSED => {
                let mut z = flate2::read::ZlibDecoder::new((&mut *f).take(n));
                let mut t = [0u8; 8];
                z.read_exact(&mut t).ok()?;
                if word(&t, 0) != MI_MATRIX {
                    return None;
                }
                let declared = word(&t, 4) as u64;
                let _ = (&mut z).take(declared.min(4096)).read_to_end(&mut body);
                declared
            }
            _ => 0,
        };
        pos += 8
            + n
            + if ty == MI_COMPRESSED {
                0
            } else {
                (8 - n % 8) % 8
            };
        if ty != MI_MATRIX && ty != MI_COMPRESSED || declared == 0 {
            continue;
        }
        let h = parse_header(&body, big)?;
        if h.info.class == MatClass::Struct {
            return None;
        }
        Walk::check(&mut budget, &h, declared).ok()?;
        out.push(Scanned {
            info: h.info,
            data: None,
            fields: Vec::new(),
        });
    }
    Some(out)
}

/// Walks a Level 5 file's elements; with `data`, decodes the real numeric variables too.
pub(crate) fn read(bytes: &[u8], data: bool, limits: &Limits) -> Result<Vec<Scanned>> {
    if bytes.len() < 128 || !bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        return Err(Error::NotMat);
    }
    let big = match &bytes[126..128] {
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
    let mut c = Cursor {
        b: bytes,
        pos: 128,
        big,
    };
    let mut out: Vec<Scanned> = Vec::new();
    while c.pos < bytes.len() {
        let offset = c.pos;
        if bytes.len() - c.pos < 8 {
            // Trailing padding after the last element.
            if bytes[c.pos..].iter().all(|&b| b == 0) {
                break;
            }
            return Err(w.truncated(offset));
        }
        let Some((ty, body)) = c.element() else {
            return Err(w.truncated(offset));
        };
        let scanned = match ty {
            MI_MATRIX if body.is_empty() => continue,
            MI_MATRIX => w.matrix(body, offset)?,
            MI_COMPRESSED => match w.inflate(body, offset)? {
                Some(s) => s,
                None => return Err(w.truncated(offset)),
            },
            _ => continue,
        };
        w.last = Some(scanned.info.name.clone());
        scanned.flatten_into(&mut out);
    }
    Ok(out)
}
