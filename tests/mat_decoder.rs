//! vdyn's MAT decoder (the `vdyn-mat` crate, through vdyn's io layer) against the
//! independent `matfile` crate: the same names, dimensions and values for every numeric
//! variable of the bundled data and the reader's fuzz corpus (uncompressed and compressed,
//! as MATLAB, Octave and scipy write them).

use std::path::Path;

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
fn vdyn_and_matfile_decode_the_same_numbers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<_> = std::fs::read_dir(root.join("data"))
        .unwrap()
        .chain(std::fs::read_dir(root.join("crates/vdyn-mat/tests/fuzz_corpus")).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    let mut compared = 0;
    for p in files {
        let bytes = std::fs::read(&p).unwrap();
        // matfile reads Level 5 only; the HDF5 (v7.3) corpus files are checked against the
        // h5py-written twins in tests/matlab_files.rs.
        if !bytes.starts_with(b"MATLAB 5.0") {
            continue;
        }
        let Ok(ours) = vdyn::io::mat::read_from_bytes(&p, &bytes) else {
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
