//! Reads a MAT file with `vdyn_mat::read_path` and prints its variables' names and sizes:
//! `cargo run --release -p vdyn-mat --example read -- FILE.mat`. Run under a tool that
//! reports the process's maximum resident memory to see what the reader alone needs.

fn main() {
    let path = std::env::args().nth(1).expect("usage: read FILE.mat");
    let f = vdyn_mat::read_path(std::path::Path::new(&path), &vdyn_mat::Limits::default())
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    for a in f.arrays() {
        println!("{} {}", a.name, a.data.len());
    }
}
