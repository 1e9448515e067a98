//! Modes tracked by continuity over a parameter (speed): the eigenvalues at each speed are
//! assigned to the branches of the previous speed so that the sum of squared distances in
//! the complex plane is smallest, instead of being sorted by size, damping or frequency at
//! each speed (which switches branches where two modes cross and makes a figure of ζ against
//! speed zigzag).
//!
//! Each eigenvalue is a point λ = σ + iω [1/s]; a branch is one eigenvalue followed over the
//! speeds. A branch's point is oscillatory when |ω| > [`REAL_TOLERANCE`]·|λ|, with
//! f_n = |λ|/2π [Hz] and ζ = −σ/|λ| [-]; otherwise it is real (an overdamped pair splits into
//! two real branches), labelled real, with no ζ. The assignment is exhaustive over the
//! permutations, which is exact and cheap for the few states of a handling model (at most
//! [`MAX_STATES`]).

use num_complex::Complex64;

/// Relative imaginary part below which an eigenvalue is real [-].
pub const REAL_TOLERANCE: f64 = 1e-9;
/// Largest number of eigenvalues per speed tracked (8! assignments).
pub const MAX_STATES: usize = 8;

/// One eigenvalue of a branch at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Point {
    /// Real eigenvalue σ [1/s].
    Real(f64),
    /// Oscillatory: the eigenvalue, its natural frequency [Hz] and damping ratio [-].
    Oscillatory {
        /// The eigenvalue [1/s].
        lambda: Complex64,
        /// f_n = |λ|/2π [Hz].
        natural_frequency_hz: f64,
        /// ζ = −Re λ/|λ| [-].
        damping_ratio: f64,
    },
}

impl Point {
    /// Classifies an eigenvalue.
    pub fn of(l: Complex64) -> Self {
        if l.im.abs() <= REAL_TOLERANCE * l.norm() {
            Point::Real(l.re)
        } else {
            Point::Oscillatory {
                lambda: l,
                natural_frequency_hz: l.norm() / (2.0 * std::f64::consts::PI),
                damping_ratio: -l.re / l.norm(),
            }
        }
    }
    /// ζ, or None for a real eigenvalue.
    pub fn damping_ratio(&self) -> Option<f64> {
        match self {
            Point::Real(_) => None,
            Point::Oscillatory { damping_ratio, .. } => Some(*damping_ratio),
        }
    }
}

/// Tracks the eigenvalues `eig[k]` at the speeds k = 0, 1, … by continuity. Returns one
/// branch per eigenvalue, each with one point per speed, the branches in the order of the
/// first speed's eigenvalues; None when the speeds have different numbers of eigenvalues
/// or more than [`MAX_STATES`].
pub fn track(eig: &[Vec<Complex64>]) -> Option<Vec<Vec<Point>>> {
    let n = eig.first()?.len();
    if n > MAX_STATES || eig.iter().any(|e| e.len() != n) {
        return None;
    }
    let mut last: Vec<Complex64> = eig[0].clone();
    let mut branches: Vec<Vec<Point>> = last.iter().map(|l| vec![Point::of(*l)]).collect();
    for e in &eig[1..] {
        let perm = best_assignment(&last, e);
        for (b, &j) in perm.iter().enumerate() {
            branches[b].push(Point::of(e[j]));
            last[b] = e[j];
        }
    }
    Some(branches)
}

/// The permutation p minimising Σ_b |next[p[b]] − last[b]|².
fn best_assignment(last: &[Complex64], next: &[Complex64]) -> Vec<usize> {
    let n = last.len();
    let mut perm: Vec<usize> = (0..n).collect();
    let mut best = (f64::INFINITY, perm.clone());
    permute(&mut perm, 0, &mut |p| {
        let c: f64 = p
            .iter()
            .enumerate()
            .map(|(b, &j)| (next[j] - last[b]).norm_sqr())
            .sum();
        if c < best.0 {
            best = (c, p.to_vec());
        }
    });
    best.1
}

/// Calls `f` with every permutation of `p[k..]` (Heap-free swap recursion).
fn permute(p: &mut [usize], k: usize, f: &mut impl FnMut(&[usize])) {
    if k == p.len() {
        f(p);
        return;
    }
    for i in k..p.len() {
        p.swap(k, i);
        permute(p, k + 1, f);
        p.swap(k, i);
    }
}
