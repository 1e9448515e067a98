//! A fuzz target for vdyn's MAT reading and channel validation: mutations of
//! the MAT reader's seed corpus (crates/vdyn-mat/tests/fuzz_corpus: Level 5 plain,
//! compressed and struct files, v7.3 and Octave HDF5 files) and random bytes must give a
//! result or a one-line input error, never an internal error or a panic. (The reader's own
//! fuzz target is crates/vdyn-mat/tests/fuzz.rs.) `cargo test` runs a short round;
//! `tests/fuzz.sh SECONDS` runs both for a set time with ever new seeds.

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

fn cases() -> u32 {
    std::env::var("VDYN_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}

/// A generator of the fuzz cases (vdyn's xoshiro256**).
type Gen = vdyn::synth::rng::Rng;

fn generator(seed: u64) -> Gen {
    vdyn::synth::rng::Rng::new(seed)
}

/// Fuzz cases: `VDYN_FUZZ_CASES` of them (default 300), case i drawn from its own generator
/// seeded by (`VDYN_FUZZ_SEED`, default 0; i), so that a run is repeatable, tests/fuzz.sh
/// draws fresh cases with a new seed each round, and a failing case is named by seed and
/// index. A case fails by panicking.
fn for_fuzz_cases(mut case: impl FnMut(&mut Gen) -> Vec<u8>) {
    let seed: u64 = std::env::var("VDYN_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    for i in 0..cases() {
        let mut g = generator(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ u64::from(i));
        let bytes = case(&mut g);
        let r = std::panic::catch_unwind(|| exercise(&bytes));
        assert!(
            r.is_ok(),
            "case {i} of VDYN_FUZZ_SEED={seed} panicked on {} bytes",
            bytes.len()
        );
    }
}

/// A number below `n`.
fn below(g: &mut Gen, n: usize) -> usize {
    (g.next_u64() % n as u64) as usize
}

#[test]
fn mutated_corpus_files_never_panic() {
    let c = corpus();
    assert!(!c.is_empty());
    for_fuzz_cases(|g| {
        let mut b = c[below(g, c.len())].clone();
        // 1 to 15 bytes flipped by a random mask, then half the time a cut.
        for _ in 0..1 + below(g, 15) {
            if !b.is_empty() {
                let i = below(g, b.len());
                b[i] ^= g.next_u64() as u8;
            }
        }
        if g.next_u64() % 2 == 0 {
            let k = below(g, b.len() + 1);
            b.truncate(k);
        }
        b
    });
}

#[test]
fn random_bytes_after_a_header_never_panic() {
    for_fuzz_cases(|g| {
        let mut b = header();
        b.extend((0..below(g, 4096)).map(|_| g.next_u64() as u8));
        b
    });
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
