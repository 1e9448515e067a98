//! The unit tests of `vdyn::lti::track` (src/lti/track.rs).

use num_complex::Complex64;
use vdyn::lti::track::*;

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
