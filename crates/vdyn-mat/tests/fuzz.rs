//! A fuzz target for the MAT reader: mutations of the committed seed corpus
//! (`tests/fuzz_corpus/`: Level 5 plain, compressed and struct files, a decompression bomb,
//! overflowing dimensions, v7.3 and Octave HDF5 files) and random bytes after a Level 5
//! header must give contents or an error, never a panic; an error prints as one line, and
//! what is read is consistent (every array as many values as its dimensions, and listed).
//! `cargo test` runs a short round; vdyn's `tests/fuzz.sh SECONDS` runs it (and vdyn's
//! channel validation over the same corpus) for a set time with ever new seeds.

mod fuzz_cases;
use std::path::{Path, PathBuf};
use vdyn_mat::{read, scan, Limits, MatFile};

/// The seed corpus, in name order.
pub fn corpus() -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_corpus");
    let mut v: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| (e.path(), std::fs::read(e.path()).unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v.into_iter().map(|x| x.1).collect()
}

fn header() -> Vec<u8> {
    let mut h = b"MATLAB 5.0 MAT-file, fuzz".to_vec();
    h.resize(116, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(b"IM");
    h
}

fn one_line<T>(r: vdyn_mat::Result<T>) -> Option<T> {
    match r {
        Ok(v) => Some(v),
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n'), "not one line: {line}");
            None
        }
    }
}

fn consistent(f: &MatFile) {
    for a in f.arrays() {
        assert_eq!(a.data.len(), a.dims.iter().product::<usize>(), "{}", a.name);
        assert!(
            f.vars.iter().any(|v| v.name == a.name),
            "{} not listed",
            a.name
        );
    }
}

/// Lists and reads bytes under two limits, and asks for what a caller asks for.
fn exercise(bytes: &[u8]) {
    let tight = Limits {
        max_input_bytes: 1 << 16,
        max_samples: 1000,
    };
    for l in [Limits::default(), tight] {
        let listed = one_line(scan(bytes, &l));
        if let Some(f) = one_line(read(bytes, &l)) {
            consistent(&f);
            // Reading lists what scanning lists.
            if let Some(listed) = listed {
                assert_eq!(listed.len(), f.vars.len());
            }
            one_line(f.get("mroad"));
            one_line(f.get("ay"));
            one_line(f.resolve("ay"));
        }
    }
}

#[test]
fn the_corpus_is_there_and_reads() {
    let c = corpus();
    assert!(c.len() >= 10, "only {} corpus files", c.len());
    let readable = c
        .iter()
        .filter(|b| read(b, &Limits::default()).is_ok())
        .count();
    assert!(readable >= 7, "only {readable} corpus files read");
}

/// Mutated corpus files, then random bytes after a header.
#[test]
fn mutated_files_and_random_bytes_never_panic() {
    fuzz_cases::mutated_cases(exercise, &corpus());
    fuzz_cases::header_cases(exercise, &header());
}
