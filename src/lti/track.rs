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

#[cfg(test)]
mod tests {
    use super::*;

    /// The pair σ ± iω of natural frequency `wn` [rad/s] and damping ratio `z`.
    fn pair(wn: f64, z: f64) -> [Complex64; 2] {
        let w = wn * (1.0 - z * z).sqrt();
        [Complex64::new(-z * wn, w), Complex64::new(-z * wn, -w)]
    }

    #[test]
    fn crossing_modes_stay_on_their_branches() {
        // Mode A: ω_n 10 rad/s, ζ 0.30 → 0.66; mode B: ω_n 14, ζ 0.66 → 0.30, in steps
        // of 0.04. Sorting by damping at each speed would swap them where they cross; on
        // each branch ζ moves by 0.04 per step.
        let speeds: Vec<Vec<Complex64>> = (0..10)
            .map(|k| {
                let s = 0.04 * k as f64;
                let mut v = pair(10.0, 0.30 + s).to_vec();
                v.extend(pair(14.0, 0.66 - s));
                // The order at each speed says nothing: by increasing damping.
                v.sort_by(|a, b| (-a.re / a.norm()).total_cmp(&(-b.re / b.norm())));
                v
            })
            .collect();
        let b = track(&speeds).unwrap();
        assert_eq!(b.len(), 4);
        for branch in &b {
            let z: Vec<f64> = branch.iter().map(|p| p.damping_ratio().unwrap()).collect();
            for w in z.windows(2) {
                assert!((w[1] - w[0]).abs() < 0.1, "{z:?}");
                assert!(((w[1] - w[0]).abs() - 0.04).abs() < 1e-9, "{z:?}");
            }
        }
    }

    #[test]
    fn the_single_track_pair_turns_real_at_low_speed_and_is_labelled_real() {
        // 2-state single-track model (v, r) with m 1306.5 kg, a 1.0038 m, b 1.5062 m,
        // C1 110 kN/rad, C2 89 kN/rad, Izz 2100 kg m²: A = [[−(C1+C2)/(m u), −u − (aC1 −
        // bC2)/(m u)], [−(aC1 − bC2)/(Izz u), −(a²C1 + b²C2)/(Izz u)]]; its eigenvalues by
        // the quadratic formula.
        let (m, a, b, c1, c2, izz) = (1306.5, 1.0038, 1.5062, 110e3, 89e3, 2100.0);
        let eig = |u: f64| {
            let a11 = -(c1 + c2) / (m * u);
            let a12 = -u - (a * c1 - b * c2) / (m * u);
            let a21 = -(a * c1 - b * c2) / (izz * u);
            let a22 = -(a * a * c1 + b * b * c2) / (izz * u);
            let (tr, det) = (a11 + a22, a11 * a22 - a12 * a21);
            let d = Complex64::new(tr * tr / 4.0 - det, 0.0).sqrt();
            vec![tr / 2.0 + d, tr / 2.0 - d]
        };
        let speeds: Vec<f64> = (1..=30).map(|k| 5.0 * k as f64 / 3.6).collect();
        let b = track(&speeds.iter().map(|&u| eig(u)).collect::<Vec<_>>()).unwrap();
        // At 5 km/h the discriminant (tr/2)² − det > 0: two real eigenvalues, no ζ.
        assert!(matches!(b[0][0], Point::Real(_)) && matches!(b[1][0], Point::Real(_)));
        // At 150 km/h an oscillatory pair, conjugate on the two branches.
        let (p, q) = (b[0][29], b[1][29]);
        let (Point::Oscillatory { lambda: l0, .. }, Point::Oscillatory { lambda: l1, .. }) = (p, q)
        else {
            panic!("{p:?} {q:?}")
        };
        assert!((l0 - l1.conj()).norm() < 1e-9);
        // Between oscillatory neighbours on one branch ζ moves by less than 0.1 per 5 km/h.
        for branch in &b {
            let z: Vec<Option<f64>> = branch.iter().map(Point::damping_ratio).collect();
            for w in z.windows(2) {
                if let [Some(x), Some(y)] = w {
                    assert!((y - x).abs() < 0.1, "{z:?}");
                }
            }
        }
    }

    #[test]
    fn unequal_counts_are_refused() {
        let z = Complex64::new(-1.0, 0.0);
        assert!(track(&[vec![z], vec![z, z]]).is_none());
        assert!(track(&[]).is_none());
    }
}
