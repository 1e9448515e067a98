//! The reader against the independent `matfile` crate: the same names, dimensions and
//! values for every real double variable of the workspace's bundled data (`data/`) and the
//! fuzz corpus (uncompressed and compressed, as MATLAB, Octave and scipy write them).
//! `matfile` reads Level 5 only; the HDF5 (v7.3) files are checked against their h5py- and
//! Octave-written twins in vdyn's tests/matlab_files.rs.

use std::path::Path;
use vdyn_mat::{read, Limits};

fn matfile_arrays(bytes: &[u8]) -> Vec<(String, Vec<usize>, Vec<f64>)> {
    let mf = matfile::MatFile::parse(bytes).unwrap();
    mf.arrays()
        .iter()
        .filter_map(|a| match a.data() {
            matfile::NumericData::Double { real, imag: None } => {
                Some((a.name().to_string(), a.size().clone(), real.clone()))
            }
            _ => None,
        })
        .collect()
}

#[test]
fn the_reader_and_matfile_decode_the_same_numbers() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<_> = std::fs::read_dir(crate_dir.join("../../data"))
        .unwrap()
        .chain(std::fs::read_dir(crate_dir.join("tests/fuzz_corpus")).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    let mut compared = 0;
    for p in files {
        let bytes = std::fs::read(&p).unwrap();
        if !bytes.starts_with(b"MATLAB 5.0") {
            continue;
        }
        let Ok(ours) = read(&bytes, &Limits::default()) else {
            continue;
        };
        for (name, dims, data) in matfile_arrays(&bytes) {
            let a = ours.get(&name).unwrap();
            assert_eq!(a.dims, dims, "{}: {name}", p.display());
            assert_eq!(a.data, data, "{}: {name}", p.display());
            compared += 1;
        }
    }
    assert!(compared >= 30, "only {compared} variables compared");
}
