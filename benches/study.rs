//! Timings of vdyn's stages (run with `cargo bench`). Timings live here, never in tests.

use std::path::Path;
use std::time::Instant;

fn time<T>(name: &str, budget_ms: f64, reps: usize, mut f: impl FnMut() -> T) {
    let _ = f();
    let t0 = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(f());
    }
    let ms = t0.elapsed().as_secs_f64() * 1e3 / reps as f64;
    let verdict = if ms <= budget_ms { "ok" } else { "OVER BUDGET" };
    println!("{name:<48} {ms:>10.3} ms   (budget {budget_ms} ms) {verdict}");
}

fn main() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let out = std::env::temp_dir().join(format!("vdyn-bench-{}", std::process::id()));
    time("synth: generate all sample files", 5000.0, 2, || {
        vdyn::synth::generate(&data, &out, vdyn::synth::DEFAULT_SEED).unwrap()
    });
    let _ = std::fs::remove_dir_all(&out);
}
