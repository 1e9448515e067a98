//! A fuzz target for the MAT reader: mutations of the committed seed corpus
//! (`tests/fuzz_corpus/`: Level 5 plain, compressed and struct files, a decompression bomb,
//! overflowing dimensions, v7.3 and Octave HDF5 files) and random bytes after a Level 5
//! header must give contents or an error, never a panic; an error prints as one line, and
//! what is read is consistent (every array as many values as its dimensions, and listed).
//! `cargo test` runs a short round; vdyn's `tests/fuzz.sh SECONDS` runs it (and vdyn's
//! channel validation over the same corpus) for a set time with ever new seeds.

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

fn cases() -> u32 {
    std::env::var("VDYN_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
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

/// A generator of the fuzz cases: SplitMix64 (Steele, Lea and Flood 2014), small and
/// enough for choosing bytes and positions.
struct Gen(u64);

impl Gen {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn generator(seed: u64) -> Gen {
    Gen(seed)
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
