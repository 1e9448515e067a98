//! Writes a large steady-state record in MATLAB's `-v7.3` layout, as MATLAB stores it: HDF5
//! behind a 512-byte MAT header, each channel a chunked, deflated 1×N dataset (HDF5 shape
//! [1, N]) with its `MATLAB_class` attribute. For measuring how vdyn reads such files:
//!
//! `cargo run --release -p vdyn-mat --example write_v73 -- OUT.mat [N] [CHUNK]`
//!
//! N samples of seven channels (default 5 million), CHUNK elements per chunk (default
//! 65536), deflate level 3. The channels follow `benches/mat_large.rs`, so the record passes
//! vdyn's validation.

const CHANNELS: [&str; 7] = ["t", "vx", "ay", "r", "delta_s", "beta", "run"];

fn sample(name: &str, i: usize) -> f64 {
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

fn main() {
    let mut args = std::env::args().skip(1);
    let out = args.next().expect("usage: write_v73 OUT.mat [N] [CHUNK]");
    let n: usize = args.next().map_or(5_000_000, |s| s.parse().expect("N"));
    let chunk: u64 = args.next().map_or(65_536, |s| s.parse().expect("CHUNK"));
    let mut header =
        b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: vdyn write_v73 HDF5 schema 1.00 ."
            .to_vec();
    header.resize(116, b' ');
    header.extend_from_slice(&[0; 8]);
    header.extend_from_slice(&0x0200u16.to_le_bytes());
    header.extend_from_slice(b"IM");
    let mut w = hdf5_pure::FileBuilder::new();
    w.with_userblock(512).with_userblock_content(&header);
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
    let bytes = w.finish().expect("HDF5 write");
    std::fs::write(&out, bytes).expect("write the file");
}
