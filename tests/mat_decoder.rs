//! vdyn's MAT reading (the `vdyn-mat` crate, through vdyn's io layer): the streaming reader
//! against the whole-file one on every committed MAT and HDF5 file. The comparison with the
//! independent `matfile` decoder is vdyn-mat's own test (crates/vdyn-mat/tests/decoder.rs).

use std::path::Path;

/// Every committed MAT and HDF5 file (the bundled data, the MATLAB and Octave fixtures, the
/// reader's fuzz corpus), read in one streaming pass from disk, gives the same listing and
/// bit for bit the same numbers as the walk over the whole file held in memory (for HDF5:
/// `hdf5-pure` reading from the file's bytes), or the same error.
#[test]
fn the_streaming_reader_reads_every_fixture_as_the_whole_file_reader_does() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dirs = [
        "data",
        "tests/fixtures/matlab",
        "tests/fixtures/octave",
        "tests/fixtures/other_car",
        "crates/vdyn-mat/tests/fuzz_corpus",
    ];
    let mut files: Vec<_> = dirs
        .iter()
        .filter_map(|d| std::fs::read_dir(root.join(d)).ok())
        .flatten()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "mat" || x == "h5"))
        .collect();
    files.sort();
    let (mut read, mut hdf5, mut values) = (0, 0, 0);
    for p in &files {
        let bytes = std::fs::read(p).unwrap();
        let whole = vdyn::io::mat::read_from_bytes(p, &bytes);
        let streamed = vdyn::io::mat::read(p);
        match (whole, streamed) {
            (Ok(w), Ok(s)) => {
                assert_eq!(w.vars, s.vars, "{}", p.display());
                assert_eq!(w.arrays(), s.arrays(), "{}", p.display());
                values += s.arrays().iter().map(|a| a.data.len()).sum::<usize>();
                read += 1;
                hdf5 += usize::from(!bytes.starts_with(b"MATLAB 5.0"));
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{}", p.display()),
            (w, s) => panic!(
                "{}: whole {:?} but streamed {:?}",
                p.display(),
                w.err(),
                s.err()
            ),
        }
        // The listing from the headers alone agrees with the full read.
        if let (Ok(listed), Ok(w)) = (
            vdyn::io::mat::list(p),
            vdyn::io::mat::read_from_bytes(p, &bytes),
        ) {
            assert_eq!(listed, w.vars, "{}", p.display());
        }
    }
    assert!(
        read >= 30 && hdf5 >= 10,
        "{read} files read, {hdf5} of them HDF5"
    );
    assert!(values > 100_000, "{values} values compared");
}
