//! Coverage study of vdyn's default 95% intervals on the virtual proving ground.
//!
//!     cargo run --release --example coverage [-- SEEDS]
//!
//! writes the table to stdout and to data/coverage.md, which `vdyn report` shows.
//!
//! For each seed 1..=SEEDS (default 20), `vdyn synth` generates the whole test programme of
//! data/vehicle.toml with data/reference_vehicle.toml; the default pipeline fits C1, C2
//! (steady state) and Izz, k (FRFs with relaxation) of every case. The table counts how often
//! the default 95% interval contains (a) the truth of truth.toml and (b) the target that the
//! same pipeline reaches on noise-free data of the same vehicle (sensors without noise or
//! offsets): (b) measures the intervals, (a) adds the bias of the linear model on the
//! nonlinear reference vehicle, whose size the last column gives.

use std::path::Path;
use vdyn::study::{coverage, Folder};

fn fit(dir: &Path) -> Vec<(String, &'static str, f64, [f64; 2])> {
    let folder = Folder {
        data_dir: dir.to_path_buf(),
        fits_dir: dir.join("fits"),
    };
    coverage::estimates(&folder)
        .unwrap()
        .into_iter()
        .map(|e| (e.case, e.parameter, e.interval.value, e.interval.ci95))
        .collect()
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = std::env::temp_dir().join(format!("vdyn-coverage-{}", std::process::id()));
    let data = tmp.join("data");
    std::fs::create_dir_all(&data).unwrap();
    for f in ["vehicle.toml", "reference_vehicle.toml"] {
        std::fs::copy(root.join("data").join(f), data.join(f)).unwrap();
    }
    // The noise-free target: the same vehicle with perfect sensors.
    let clean = tmp.join("clean");
    std::fs::create_dir_all(&clean).unwrap();
    std::fs::copy(data.join("vehicle.toml"), clean.join("vehicle.toml")).unwrap();
    std::fs::write(
        clean.join("reference_vehicle.toml"),
        coverage::noise_free(
            &std::fs::read_to_string(data.join("reference_vehicle.toml")).unwrap(),
        )
        .unwrap(),
    )
    .unwrap();
    vdyn::synth::generate(&clean, &clean, 1).unwrap();
    let target = fit(&clean);
    let truth: toml::Table =
        toml::from_str(&std::fs::read_to_string(clean.join("truth.toml")).unwrap()).unwrap();
    let true_of = |case: &str, p: &str| {
        let key = match p {
            "C1" => "c1",
            "C2" => "c2",
            "Izz" => "izz",
            _ => "k",
        };
        truth["cases"][case][key].as_float().unwrap()
    };
    let mut hits_truth = vec![0usize; target.len()];
    let mut hits_target = vec![0usize; target.len()];
    let mut width = vec![0.0; target.len()];
    let t0 = std::time::Instant::now();
    for seed in 1..=seeds {
        vdyn::synth::generate(&data, &data, seed).unwrap();
        for (i, (case, p, v, ci)) in fit(&data).into_iter().enumerate() {
            let inside = |x: f64| ci[0] <= x && x <= ci[1];
            hits_truth[i] += usize::from(inside(true_of(&case, p)));
            hits_target[i] += usize::from(inside(target[i].2));
            width[i] += 50.0 * (ci[1] - ci[0]) / v / seeds as f64;
        }
    }
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Coverage of the default 95% intervals over {seeds} proving-ground seeds ({:.0} s)\n",
        t0.elapsed().as_secs_f64()
    );
    let _ = writeln!(out, "| case | parameter | mean half-width | covers the truth | covers the noise-free target | bias: target vs truth |");
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    for (i, (case, p, v, _)) in target.iter().enumerate() {
        let _ = writeln!(
            out,
            "| {case} | {p} | ±{:.2}% | {}/{seeds} ({:.0}%) | {}/{seeds} ({:.0}%) | {:+.2}% |",
            width[i],
            hits_truth[i],
            100.0 * hits_truth[i] as f64 / seeds as f64,
            hits_target[i],
            100.0 * hits_target[i] as f64 / seeds as f64,
            100.0 * (v / true_of(case, p) - 1.0)
        );
    }
    print!("{out}");
    // The table travels with the data it describes: the report shows it for this folder.
    std::fs::write(root.join("data/coverage.md"), &out).unwrap();
    let _ = std::fs::remove_dir_all(&tmp);
}
