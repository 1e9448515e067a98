//! Coverage study of vdyn's default 95% intervals on the virtual proving ground.
//!
//!     cargo run --release --example coverage [-- SEEDS]
//!
//! For each seed 1..=SEEDS (default 20), `vdyn synth` generates the whole test programme of
//! data/vehicle.toml with data/reference_vehicle.toml; the default pipeline fits C1, C2
//! (steady state: secant and small-signal), Izz, k (FRFs with relaxation, holding the
//! small-signal C1, C2), Izz and K_φ of the roll + relaxation model and the time-domain Izz,
//! k of every case. The table counts how often the default 95% interval contains (a) the
//! truth of truth.toml and (b) the target that the same pipeline reaches on noise-free data
//! of the same vehicle (sensors without noise or offsets): (b) measures the intervals, (a)
//! adds the estimator's bias on the nonlinear reference vehicle, whose size the last column
//! gives ([`vdyn::study::coverage`]).
//!
//! The small-signal C1, C2 ([`vdyn::ident::small_signal`]) and the chain's Izz, k are
//! measured the same way on the further proving-ground cars of tests/fixtures ([`CARS`]),
//! each over the same seeds.
//!
//! It prints the tables and writes them to data/coverage.toml, which `vdyn report` shows.

use std::path::Path;
use vdyn::study::coverage::{CarCoverage, CoverageTable};

/// The further cars (fixture folder under tests/fixtures) and what sets each apart.
const CARS: [(&str, &str); 3] = [
    (
        "other_car",
        "longer wheelbase, equal front and rear tyres, three cases, the heaviest oversteering",
    ),
    (
        "tall_car",
        "tall and heavy (CG 0.68 m), less grip, noisier and more offset sensors",
    ),
    (
        "smooth_car",
        "smooth Magic-Formula tyres (curvature E = 0.5) with strong load transfer: a brush fit's tangent is biased high",
    ),
];

fn print(title: &str, table: &CoverageTable) {
    let seeds = table.seeds;
    println!("{title}\n");
    println!("| case | parameter | mean half-width | covers the truth | covers the noise-free target | bias: target vs truth |");
    println!("|---|---|---|---|---|---|");
    for r in &table.rows {
        println!(
            "| {} | {} | ±{:.2}% | {}/{seeds} ({:.0}%) | {}/{seeds} ({:.0}%) | {:+.2}% |",
            r.case,
            r.parameter,
            r.mean_half_width_percent,
            r.covers_truth,
            100.0 * r.covers_truth as f64 / seeds as f64,
            r.covers_target,
            100.0 * r.covers_target as f64 / seeds as f64,
            r.bias_percent
        );
    }
    println!();
}

fn main() {
    let seeds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let work = std::env::temp_dir().join(format!("vdyn-coverage-{}", std::process::id()));
    let t0 = std::time::Instant::now();
    let mut table = vdyn::study::coverage::run(&root.join("data"), seeds, &work).unwrap();
    print(
        &format!(
            "Coverage of the default 95% intervals over {seeds} proving-ground seeds ({:.0} s)",
            t0.elapsed().as_secs_f64()
        ),
        &table,
    );
    for (car, about) in CARS {
        let t1 = std::time::Instant::now();
        let dir = root.join("tests/fixtures").join(car);
        let t = vdyn::study::coverage::run_small_signal(&dir, seeds, &work.join(car)).unwrap();
        print(
            &format!(
                "{car} ({about}): small-signal C1, C2 and the chain's Izz, k over {seeds} seeds ({:.0} s)",
                t1.elapsed().as_secs_f64()
            ),
            &t,
        );
        table.other_cars.push(CarCoverage {
            car: car.into(),
            about: about.into(),
            table: t,
        });
    }
    // The table travels with the data it describes: the report shows it for this folder.
    let text = format!(
        "# Coverage of vdyn's default 95% intervals on this proving ground, written by\n# `cargo run --release --example coverage`.\n{}",
        toml::to_string(&table).unwrap()
    );
    vdyn::io::atomic::write_str(&root.join("data/coverage.toml"), &text).unwrap();
    let _ = std::fs::remove_dir_all(&work);
}
