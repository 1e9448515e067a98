//! A few seeds of the coverage study (the full study of 20 seeds is
//! `cargo run --release --example coverage`): on proving-ground data, the default 95%
//! intervals contain the target the same pipeline reaches on noise-free data of the same
//! vehicle. This can fail: intervals that ignored the jackknife or the propagated C1, C2
//! uncertainty are too narrow for it.

use crate::common;

use common::*;
use vdyn::study::{coverage, Folder};

#[test]
fn default_intervals_cover_the_noise_free_target_on_a_few_seeds() {
    let w = workspace();
    let data = w.path().join("data");
    std::fs::copy(
        data_dir().join("reference_vehicle.toml"),
        data.join("reference_vehicle.toml"),
    )
    .unwrap();
    let clean = w.path().join("clean");
    coverage::noise_free_twin(&data, &clean).unwrap();
    let folder = |d: &std::path::Path| Folder {
        data_dir: d.to_path_buf(),
        fits_dir: d.join("fits"),
    };
    let target = coverage::estimates(&folder(&clean)).unwrap();
    let (mut checks, mut checks_td, mut checks_mode) = (0, 0, 0);
    let (mut misses, mut misses_td, mut misses_mode) = (Vec::new(), Vec::new(), Vec::new());
    for seed in [11, 12] {
        vdyn::synth::generate(&data, &data, seed).unwrap();
        let got = coverage::estimates(&folder(&data)).unwrap();
        // The roll model's intervals are the fit's noise-only ones; the 20-seed study
        // measures them. Estimates are matched by case and parameter.
        for t in target.iter().filter(|t| !t.parameter.contains("roll")) {
            let e = got
                .iter()
                .find(|e| e.case == t.case && e.parameter == t.parameter)
                .unwrap();
            let td = e.parameter.contains("time domain");
            if e.mode.is_some() {
                checks_mode += 1;
                if !e.covers(t.interval.value) {
                    misses_mode.push(format!("seed {seed} {} {}", e.case, e.parameter));
                }
                continue;
            }
            if td {
                checks_td += 1;
            } else {
                checks += 1;
            }
            if !e.covers(t.interval.value) {
                let m = format!("seed {seed} {} {}", e.case, e.parameter);
                if td {
                    misses_td.push(m);
                } else {
                    misses.push(m);
                }
            }
        }
    }
    assert_eq!((checks, checks_td, checks_mode), (24, 24, 16));
    // The yaw mode's f_n and ζ at 60 and 100 km/h (sampled intervals, 2i): 16 checks miss
    // 0.8 on average at 95%; more than two misses fails the test.
    assert!(misses_mode.len() <= 2, "{misses_mode:?}");
    // At 95% nominal, 24 checks (C1, C2 secant and small-signal, Izz, k) miss 1.2 on
    // average; more than two misses fails the test.
    assert!(misses.len() <= 2, "{misses:?}");
    // The time-domain intervals (sandwich + propagated C1, C2): 24 checks miss 1.2 on
    // average at 95%; the 20-seed study finds the J-turn's k of the unloaded car too narrow
    // (65%), which adds 0.7. More than three misses fails the test.
    assert!(misses_td.len() <= 3, "{misses_td:?}");
}
