//! The fuzz cases both fuzz targets draw (the MAT reader's, crates/vdyn-mat/tests/fuzz.rs, and
//! vdyn's channel validation, tests/fuzz.rs, which includes this file by path): mutations of
//! a corpus file and random bytes after a header, from seeded generators.
//!
//! `VDYN_FUZZ_CASES` cases (default 300), case i drawn from its own generator seeded by
//! (`VDYN_FUZZ_SEED`, default 0; i): a run is repeatable, tests/fuzz.sh draws fresh cases with
//! a new seed each round, and a failing case is named by its seed and index.

/// A generator of the fuzz cases: SplitMix64 (Steele, Lea and Flood 2014), small and enough
/// for choosing bytes and positions.
pub struct Gen(u64);

impl Gen {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number below `n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

fn env_or(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs `exercise` on every case `case` draws; a case fails by panicking, and the failure
/// names the case.
pub fn for_fuzz_cases(exercise: impl Fn(&[u8]), mut case: impl FnMut(&mut Gen) -> Vec<u8>) {
    let seed = env_or("VDYN_FUZZ_SEED", 0);
    for i in 0..env_or("VDYN_FUZZ_CASES", 300) {
        let mut g = Gen(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ i);
        let bytes = case(&mut g);
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| exercise(&bytes)));
        assert!(
            r.is_ok(),
            "case {i} of VDYN_FUZZ_SEED={seed} panicked on {} bytes",
            bytes.len()
        );
    }
}

/// A corpus file with 1 to 15 bytes flipped by random masks, then half the time cut short.
pub fn mutated(corpus: &[Vec<u8>], g: &mut Gen) -> Vec<u8> {
    let mut b = corpus[g.below(corpus.len())].clone();
    for _ in 0..1 + g.below(15) {
        if !b.is_empty() {
            let i = g.below(b.len());
            b[i] ^= g.next_u64() as u8;
        }
    }
    if g.next_u64().is_multiple_of(2) {
        let k = g.below(b.len() + 1);
        b.truncate(k);
    }
    b
}

/// `header` followed by up to 4095 random bytes.
pub fn after_header(header: &[u8], g: &mut Gen) -> Vec<u8> {
    let mut b = header.to_vec();
    let n = g.below(4096);
    b.extend((0..n).map(|_| g.next_u64() as u8));
    b
}

/// The mutated-corpus cases of `corpus` (not empty) through `exercise`.
pub fn mutated_cases(exercise: impl Fn(&[u8]), corpus: &[Vec<u8>]) {
    assert!(!corpus.is_empty(), "no corpus files");
    for_fuzz_cases(exercise, |g| mutated(corpus, g));
}

/// The random-bytes cases after `header` through `exercise`.
pub fn header_cases(exercise: impl Fn(&[u8]), header: &[u8]) {
    for_fuzz_cases(exercise, |g| after_header(header, g));
}
