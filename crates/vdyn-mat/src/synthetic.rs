//! A large synthetic handling record written the way MATLAB and Octave write one, for
//! measuring how the reader and `vdyn inspect` handle big files (`benches/mat_large.rs` of
//! vdyn and this crate's `write_v73` example use it; nothing here is read back by the
//! reader's own code).
//!
//! The record: [`CHANNELS`] sampled at 100 Hz ([`sample`]), a steady-state test's idea — t =
//! 0.01·i s, vx about 12 m/s, r a slow sine with a little ripple [rad/s], a_y = vx·r
//! [m/s²], delta_s from an understeering gain [rad], beta [rad], and run cycling through 15
//! values of 20 s each (0 = transient, then runs 1..14) — so that it passes vdyn's
//! validation. Two layouts:
//!
//! - [`write_v7`]: a compressed Level 5 file (`-v7`), each variable one zlib stream (level 6)
//!   streamed a megabyte at a time, N×1 doubles;
//! - [`write_v73`]: MATLAB's `-v7.3`, HDF5 behind a 512-byte MAT header, each channel a
//!   chunked, deflated (level 3) dataset of HDF5 shape [1, N] (MATLAB's N×1, transposed)
//!   with its `MATLAB_class` attribute. The HDF5 writer holds the file in memory.

use std::io::Write;
use std::path::Path;

/// The channels written, in this order.
pub const CHANNELS: [&str; 7] = ["t", "vx", "ay", "r", "delta_s", "beta", "run"];

/// Sample `i` of channel `name` (one of [`CHANNELS`]; any other name is the run index).
pub fn sample(name: &str, i: usize) -> f64 {
    let t = i as f64 * 0.01;
    let vx = 12.0 + 0.01 * t.sin();
    let r = 0.3 * (0.05 * t).sin() + 0.001 * (7.0 * t).cos();
    match name {
        "t" => t,
        "vx" => vx,
        "ay" => vx * r,
        "r" => r,
        "delta_s" => 17.0 * 2.5 * r / vx,
        "beta" => 0.01 * (0.05 * t).sin(),
        _ => ((t / 20.0).floor() % 15.0).max(0.0),
    }
}

/// The 128-byte MAT header: `text` padded to 116 bytes, no subsystem offset, `version`,
/// little endian.
fn header(text: &str, version: u16) -> Vec<u8> {
    let mut h = text.as_bytes().to_vec();
    h.truncate(116);
    h.resize(116, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&version.to_le_bytes());
    h.extend_from_slice(b"IM");
    h
}

/// A Level 5 data element: type, byte count, data padded to 8 bytes.
fn element(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut b = ty.to_le_bytes().to_vec();
    b.extend_from_slice(&(data.len() as u32).to_le_bytes());
    b.extend_from_slice(data);
    b.resize(b.len() + (8 - data.len() % 8) % 8, 0);
    b
}

/// One compressed variable (miCOMPRESSED around an N×1 double miMATRIX), its samples
/// streamed through zlib a megabyte at a time.
fn compressed_column(name: &str, n: usize) -> std::io::Result<Vec<u8>> {
    let too_big = || std::io::Error::other(format!("{n} samples do not fit a Level 5 element"));
    let bytes = u32::try_from(8 * n).map_err(|_| too_big())?;
    let dims: Vec<u8> = [i32::try_from(n).map_err(|_| too_big())?, 1]
        .iter()
        .flat_map(|d| d.to_le_bytes())
        .collect();
    let mut body = element(6, &[6, 0, 0, 0, 0, 0, 0, 0]); // flags: class double
    body.extend(element(5, &dims));
    body.extend(element(1, name.as_bytes()));
    let total = u32::try_from(body.len() + 8 + 8 * n).map_err(|_| too_big())?;
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::new(6));
    z.write_all(&14u32.to_le_bytes())?; // miMATRIX
    z.write_all(&total.to_le_bytes())?;
    z.write_all(&body)?;
    z.write_all(&9u32.to_le_bytes())?; // miDOUBLE
    z.write_all(&bytes.to_le_bytes())?;
    let mut buf = Vec::with_capacity(1 << 20);
    for i in 0..n {
        buf.extend_from_slice(&sample(name, i).to_le_bytes());
        if buf.len() == buf.capacity() {
            z.write_all(&buf)?;
            buf.clear();
        }
    }
    z.write_all(&buf)?;
    let data = z.finish()?;
    let mut out = 15u32.to_le_bytes().to_vec(); // miCOMPRESSED
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend(data);
    Ok(out)
}

/// Writes `n` samples of every channel as a compressed `-v7` Level 5 file at `path`,
/// holding one compressed variable at a time.
pub fn write_v7(path: &Path, n: usize) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(&header(
        &format!("MATLAB 5.0 MAT-file, vdyn-mat synthetic: {n}-sample steady-state record"),
        0x0100,
    ))?;
    for c in CHANNELS {
        f.write_all(&compressed_column(c, n)?)?;
    }
    f.flush()
}

/// Writes `n` samples of every channel in MATLAB's `-v7.3` layout at `path`, in chunks of
/// `chunk` elements (at least 1, at most `n`).
pub fn write_v73(path: &Path, n: usize, chunk: u64) -> std::io::Result<()> {
    let text =
        "MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: vdyn-mat synthetic HDF5 schema 1.00 .";
    let mut w = hdf5_pure::FileBuilder::new();
    w.with_userblock(512)
        .with_userblock_content(&header(text, 0x0200));
    for c in CHANNELS {
        let v: Vec<f64> = (0..n).map(|i| sample(c, i)).collect();
        w.create_dataset(c)
            .with_f64_data(&v)
            .with_shape(&[1, n as u64])
            .with_chunks(&[1, chunk.min(n as u64).max(1)])
            .with_deflate(3)
            .set_attr(
                "MATLAB_class",
                hdf5_pure::AttrValue::AsciiString("double".into()),
            );
    }
    let bytes = w
        .finish()
        .map_err(|e| std::io::Error::other(format!("HDF5 write: {e}")))?;
    std::fs::write(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_layouts_read_back_to_the_samples() {
        let dir = std::env::temp_dir().join(format!("vdyn-mat-synthetic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let n = 5000;
        let (v7, v73) = (dir.join("v7.mat"), dir.join("v73.mat"));
        write_v7(&v7, n).unwrap();
        write_v73(&v73, n, 1024).unwrap();
        for p in [&v7, &v73] {
            let f = crate::read_path(p, &crate::Limits::default()).unwrap();
            for c in CHANNELS {
                let a = f.get(c).unwrap();
                assert_eq!(a.dims, vec![n, 1], "{} {c}", p.display());
                let want: Vec<f64> = (0..n).map(|i| sample(c, i)).collect();
                assert_eq!(a.data, want, "{} {c}", p.display());
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
