//! Writes a large steady-state record in MATLAB's `-v7.3` layout, as MATLAB stores it: HDF5
//! behind a 512-byte MAT header, each channel a chunked, deflated 1×N dataset (HDF5 shape
//! [1, N]) with its `MATLAB_class` attribute. For measuring how vdyn reads such files:
//!
//! `cargo run --release -p vdyn-mat --example write_v73 -- OUT.mat [N] [CHUNK]`
//!
//! N samples of seven channels (default 5 million), CHUNK elements per chunk (default
//! 65536), deflate level 3: the record of [`vdyn_mat::synthetic`], the one
//! `benches/mat_large.rs` measures, so it passes vdyn's validation.

fn main() {
    let mut args = std::env::args().skip(1);
    let out = args.next().expect("usage: write_v73 OUT.mat [N] [CHUNK]");
    let n: usize = args.next().map_or(5_000_000, |s| s.parse().expect("N"));
    let chunk: u64 = args.next().map_or(65_536, |s| s.parse().expect("CHUNK"));
    vdyn_mat::synthetic::write_v73(std::path::Path::new(&out), n, chunk)
        .unwrap_or_else(|e| panic!("{out}: {e}"));
}
