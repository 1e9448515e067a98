//! The unit tests of `vdyn::io::handling` (src/io/handling.rs).

use std::collections::BTreeMap;
use std::path::Path;
use vdyn::io::handling::*;
use vdyn::io::mat::{self};

/// A reproducible stream of uniform numbers in [0, 1) (a linear congruential
/// generator: the test needs variety, not quality).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn the_median_step_is_the_sorted_steps_middle_one_exactly() {
    let mut u = uniform(7);
    for n in [2usize, 3, 16, 17, 1000, 4097] {
        // Jitter of ±0.4% keeps the record uniform; every step a distinct double.
        let mut t = vec![0.0];
        for _ in 1..n {
            let last = *t.last().unwrap();
            t.push(last + 0.01 * (1.0 + 0.008 * (u() - 0.5)));
        }
        let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        assert_eq!(middle_step(&t), median, "n = {n}");
        assert_eq!(check_time(Path::new("t"), &t).unwrap(), 1.0 / median);
    }
    // A gap is found where the first step off the median by more than 1% is.
    let mut t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
    t[60..].iter_mut().for_each(|x| *x += 0.005);
    let e = check_time(Path::new("t"), &t).unwrap_err().to_string();
    assert!(e.contains("at sample 61"), "{e}");
}

/// The number of distinct runs the straightforward way: every marked sample's rounded
/// value stored, sorted and deduplicated.
fn distinct_runs_by_sorting(run: &[f64]) -> usize {
    let mut ids: Vec<i64> = run
        .iter()
        .filter(|v| **v >= 1.0)
        .map(|v| v.round() as i64)
        .collect();
    ids.sort_unstable();
    ids.dedup();
    ids.len()
}

#[test]
fn validation_summarises_the_channels_and_counts_the_runs_as_separate_passes_do() {
    // A steady-state record at 100 Hz with roll, its runs out of order, one run number
    // used twice and one a rounding error off a whole number (both counted once).
    let n = 3000;
    let mut u = uniform(3);
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let r: Vec<f64> = t
        .iter()
        .map(|t| 0.3 * (0.2 * t).sin() + 0.001 * u())
        .collect();
    let vx: Vec<f64> = t.iter().map(|t| 15.0 + 0.1 * (0.05 * t).cos()).collect();
    let ay: Vec<f64> = r.iter().zip(&vx).map(|(r, v)| r * v).collect();
    let pattern = [0.0, 3.0, 0.0, 1.0, 1.0 + 1e-12, 0.0, 2.0, 3.0];
    let run: Vec<f64> = (0..n).map(|i| pattern[i * pattern.len() / n]).collect();
    let col = |name: &str, v: &[f64]| vdyn_mat::MatArray::column(name, v.to_vec());
    let arrays = [
        col("t", &t),
        col("vx", &vx),
        col("ay", &ay),
        col("r", &r),
        col("delta_s", &r.iter().map(|r| 2.0 * r).collect::<Vec<_>>()),
        col("beta", &r.iter().map(|r| -0.02 * r).collect::<Vec<_>>()),
        col("run", &run),
        col("roll", &ay.iter().map(|a| 0.004 * a).collect::<Vec<_>>()),
    ];
    let path = Path::new("steady_state_circular_x.mat");
    let bytes = mat::encode(&arrays, "summary test");
    let c = mat::read_from_bytes(path, &bytes).unwrap();
    let v = validate(c, FileKind::SteadyState, &BTreeMap::new()).unwrap();
    let by_pass = v.data.summaries();
    assert_eq!(v.channels.len(), 8);
    for (a, b) in v.channels.iter().zip(&by_pass) {
        assert_eq!((&a.name, &a.unit), (&b.name, &b.unit));
        // Bit for bit: the same sums in the same order.
        assert_eq!(
            (a.min.to_bits(), a.max.to_bits(), a.mean.to_bits()),
            (b.min.to_bits(), b.max.to_bits(), b.mean.to_bits()),
            "{}",
            a.name
        );
    }
    assert_eq!(v.runs, Some(distinct_runs_by_sorting(&run)));
    assert_eq!(v.runs, Some(3));
    // A dynamic record has no run count.
    let c = mat::read_from_bytes(path, &mat::encode(&arrays[..5], "dynamic")).unwrap();
    assert_eq!(
        validate(c, FileKind::Dynamic, &BTreeMap::new())
            .unwrap()
            .runs,
        None
    );
}

/// r·vx against a_y the straightforward way: r·vx stored, means first, then centred
/// sums, then the ratio over the samples that corner.
fn two_pass_ratio(vx: &[f64], ay: &[f64], r: &[f64]) -> Option<f64> {
    let rv: Vec<f64> = r.iter().zip(vx).map(|(r, v)| r * v).collect();
    let n = ay.len() as f64;
    let (ma, mr) = (ay.iter().sum::<f64>() / n, rv.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (a, b) in ay.iter().zip(&rv) {
        sab += (a - ma) * (b - mr);
        saa += (a - ma) * (a - ma);
        sbb += (b - mr) * (b - mr);
    }
    if (sab / (saa * sbb).sqrt()).abs() < 0.9 {
        return None;
    }
    let peak = ay.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (num, den) = ay
        .iter()
        .zip(&rv)
        .filter(|(a, _)| a.abs() > 0.2 * peak)
        .fold((0.0, 0.0), |(n, d), (a, b)| (n + a * b, d + a * a));
    Some(num / den)
}

#[test]
fn the_one_pass_kinematic_ratio_agrees_with_the_two_pass_one() {
    let mut u = uniform(11);
    for factor in [1.0, 57.29577951308232, 3.6, 0.3048, -1.0] {
        let n = 5000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        // A large mean speed and a cornering yaw rate with noise.
        let vx: Vec<f64> = t.iter().map(|t| 25.0 + 0.5 * (0.1 * t).sin()).collect();
        let r: Vec<f64> = t
            .iter()
            .map(|t| 0.2 * (0.3 * t).sin() + 0.002 * (u() - 0.5))
            .collect();
        let ay: Vec<f64> = r.iter().zip(&vx).map(|(r, v)| r * v / factor).collect();
        let one = kinematic_ratio(&vx, &ay, &r).unwrap();
        let two = two_pass_ratio(&vx, &ay, &r).unwrap();
        // Rounding only: the sums differ in the order of their terms.
        assert!((one / two - 1.0).abs() < 1e-12, "{factor}: {one} vs {two}");
        assert!((one / factor - 1.0).abs() < 1e-3, "{factor}: {one}");
    }
    // A straight: no clear cornering, no ratio.
    let vx = vec![20.0; 100];
    let r: Vec<f64> = (0..100).map(|i| 1e-4 * (i as f64).sin()).collect();
    let ay: Vec<f64> = (0..100).map(|i| 0.05 * (i as f64 * 0.37).cos()).collect();
    assert_eq!(kinematic_ratio(&vx, &ay, &r), None);
}
