//! A few seeds of the coverage study (the full study of 20 seeds is
//! `cargo run --release --example coverage`): on proving-ground data, the default 95%
//! intervals contain the target the same pipeline reaches on noise-free data of the same
//! vehicle. This can fail: intervals that ignored the jackknife or the propagated C1, C2
//! uncertainty are too narrow for it.

mod common;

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
    let mut checks = 0;
    let mut misses = Vec::new();
    for seed in [11, 12] {
        vdyn::synth::generate(&data, &data, seed).unwrap();
        for (e, t) in coverage::estimates(&folder(&data))
            .unwrap()
            .iter()
            .zip(&target)
        {
            checks += 1;
            if !e.covers(t.interval.value) {
                misses.push(format!("seed {seed} {} {}", e.case, e.parameter));
            }
        }
    }
    assert_eq!(checks, 16);
    // At 95% nominal, 16 checks miss 0.8 on average; more than one miss fails the test.
    assert!(misses.len() <= 1, "{misses:?}");
}
