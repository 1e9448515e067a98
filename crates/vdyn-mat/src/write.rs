//! Writing: uncompressed MAT-file Level 5 holding real double matrices, the format MATLAB
//! `-v6`, Octave and scipy `savemat` read.
//!
//! Layout written: the 128-byte header (the text `MATLAB 5.0 MAT-file, ` and the caller's
//! description, padded to 116 bytes; 8 zero bytes of subsystem offset; version 0x0100;
//! `IM`, little endian), then one miMATRIX element per array: array flags (class double,
//! no flags), dimensions, name and the real part, each padded to 8 bytes.

use crate::array::MatArray;
use crate::level5::{MI_DOUBLE, MI_INT32, MI_INT8, MI_MATRIX, MI_UINT32};

fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn pad8(out: &mut Vec<u8>) {
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
}

/// Encodes arrays as an uncompressed MAT-file Level 5 (little endian, real doubles);
/// `description` follows `MATLAB 5.0 MAT-file, ` in the header text, cut to fit its 116
/// bytes.
pub fn encode(arrays: &[MatArray], description: &str) -> Vec<u8> {
    let mut out = Vec::new();
    let mut header = format!("MATLAB 5.0 MAT-file, {description}").into_bytes();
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
