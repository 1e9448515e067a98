//! A fuzz target for vdyn's MAT reading and channel validation: mutations of
//! the MAT reader's seed corpus (crates/vdyn-mat/tests/fuzz_corpus: Level 5 plain,
//! compressed and struct files, v7.3 and Octave HDF5 files) and random bytes must give a
//! result or a one-line input error, never an internal error or a panic. (The reader's own
//! fuzz target is crates/vdyn-mat/tests/fuzz.rs.) `cargo test` runs a short round;
//! `tests/fuzz.sh SECONDS` runs both for a set time with ever new seeds.

#[path = "../crates/vdyn-mat/tests/fuzz_cases/mod.rs"]
mod fuzz_cases;
use crate::common;

use common::*;
use std::path::{Path, PathBuf};
use vdyn::io::handling::{self, FileKind};
use vdyn::io::mat;

/// The MAT reader's seed corpus.
fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/vdyn-mat/tests/fuzz_corpus")
}

fn corpus() -> Vec<Vec<u8>> {
    let dir = corpus_dir();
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

/// A result must be a value or an input error (exit 2): an internal error is a bug.
fn clean<T>(what: &str, r: vdyn::error::Result<T>) -> Option<T> {
    match r {
        Ok(v) => Some(v),
        Err(e) => {
            assert!(e.is_input(), "{what}: not an input error: {e}");
            let line = e.to_string();
            assert!(!line.contains('\n'), "{what}: not one line: {line}");
            None
        }
    }
}

/// Parses and validates bytes the way every command does: every result is Ok or an input
/// error, never an internal error or a panic.
fn exercise(bytes: &[u8]) {
    let p = Path::new("fuzz.mat");
    let _ = clean("scan", mat::scan(p, bytes));
    if let Some(c) = clean("read", mat::read_from_bytes(p, bytes)) {
        for kind in [FileKind::SteadyState, FileKind::Dynamic] {
            clean(
                "channels",
                handling::from_contents(&c, kind, &Default::default()),
            );
        }
        clean("mroad", c.get("mroad"));
        clean("struct lookup", c.resolve("ay"));
    }
}

/// Mutated corpus files, then random bytes after a header.
#[test]
fn mutated_files_and_random_bytes_never_panic() {
    fuzz_cases::mutated_cases(exercise, &corpus());
    fuzz_cases::header_cases(exercise, &header());
}

/// Writes the seed corpus (run once with `cargo test --test all fuzz:: -- --ignored`).
#[test]
#[ignore]
fn write_seed_corpus() {
    let dir = corpus_dir();
    std::fs::create_dir_all(&dir).unwrap();
    let mut steady = handling_elements(64, "", None);
    steady.push(double_var("beta", &[0.01; 64]));
    steady.push(double_var("run", &[1.0; 64]));
    let a = handling_arrays(64);
    let fields: Vec<(&str, Vec<f64>)> = a
        .iter()
        .map(|x| (x.name.as_str(), x.data.clone()))
        .collect();
    let files: Vec<(&str, Vec<u8>)> = vec![
        ("dynamic.mat", file(&handling_elements(64, "", None))),
        ("steady.mat", file(&steady)),
        (
            "compressed.mat",
            file(
                &handling_elements(64, "", None)
                    .iter()
                    .map(|e| compressed(e))
                    .collect::<Vec<_>>(),
            ),
        ),
        ("struct.mat", file(&[struct_var("meas", &fields)])),
        (
            "complex_char.mat",
            file(&[
                complex_var("ay", &[1.0; 8], &[0.5; 8]),
                char_var("vx", "fast"),
            ]),
        ),
        (
            "mroad.mat",
            mat::encode(
                &[mat::MatArray::from_columns(
                    "mroad",
                    &[&[0.0, 0.05, 0.1], &[0.0, 1e-3, 2e-3], &[0.0, -1e-3, 0.0]],
                )],
                "seed",
            ),
        ),
    ];
    for (n, b) in files {
        std::fs::write(dir.join(n), b).unwrap();
    }
}
