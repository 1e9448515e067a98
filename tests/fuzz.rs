//! A proptest-based fuzz target for vdyn's MAT reading and channel validation: mutations of
//! the MAT reader's seed corpus (crates/vdyn-mat/tests/fuzz_corpus: Level 5 plain,
//! compressed and struct files, v7.3 and Octave HDF5 files) and random bytes must give a
//! result or a one-line input error, never an internal error or a panic. (The reader's own
//! fuzz target is crates/vdyn-mat/tests/fuzz.rs.) `cargo test` runs a short round;
//! `tests/fuzz.sh SECONDS` runs both for a set time with ever new seeds.

use crate::common;

use common::*;
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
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
/// error, never an internal error or a panic (proptest reports a panic as a failure).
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

fn cases() -> u32 {
    std::env::var("VDYN_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}

/// The runner of the fuzz cases: `VDYN_FUZZ_CASES` cases (default 300) drawn from seed
/// `VDYN_FUZZ_SEED` (default 0), so that a run is repeatable and tests/fuzz.sh draws fresh
/// cases with a new seed each round. A case that panics fails the test as it is; one that
/// returns an error is shrunk first.
fn runner() -> TestRunner {
    let seed: u64 = std::env::var("VDYN_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let config = ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &key))
}

#[test]
fn mutated_corpus_files_never_panic() {
    let c = corpus();
    assert!(!c.is_empty());
    let flips = proptest::collection::vec((0usize..1_000_000, any::<u8>()), 1..16);
    let cut = proptest::option::of(0usize..1_000_000);
    runner()
        .run(&(0usize..64, flips, cut), |(pick, flips, cut)| {
            let mut b = c[pick % c.len()].clone();
            for (pos, val) in flips {
                if !b.is_empty() {
                    let i = pos % b.len();
                    b[i] ^= val;
                }
            }
            if let Some(k) = cut {
                let k = k % (b.len() + 1);
                b.truncate(k);
            }
            exercise(&b);
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_bytes_after_a_header_never_panic() {
    runner()
        .run(&proptest::collection::vec(any::<u8>(), 0..4096), |tail| {
            let mut b = header();
            b.extend(tail);
            exercise(&b);
            Ok(())
        })
        .unwrap();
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
