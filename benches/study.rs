//! Timings of vdyn's stages against their budgets (run with `cargo bench`). Timings live
//! here, never in tests.

use std::path::Path;
use std::time::Instant;
use vdyn::io::config::VehicleFile;
use vdyn::io::handling::{self, FileKind};
use vdyn::model::halfcar::HalfCar;

/// Times `f` `reps` times after one warm-up run and prints the median with its budget, as
/// a row of the README's benchmark table.
fn time<T>(name: &str, budget_ms: f64, reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let _ = f();
    let mut ms: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            std::hint::black_box(f());
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    let med = ms[ms.len() / 2];
    row(name, med, budget_ms, &format!("median of {reps}"));
    med
}

fn row(name: &str, ms: f64, budget_ms: f64, how: &str) {
    let verdict = if ms <= budget_ms { "ok" } else { "OVER BUDGET" };
    let shown = if ms < 1.0 {
        format!("{ms:.3} ms")
    } else if ms < 1000.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{:.2} s", ms / 1e3)
    };
    let budget = if budget_ms < 1000.0 {
        format!("{budget_ms} ms")
    } else {
        format!("{} s", budget_ms / 1e3)
    };
    println!("| {name} | {shown} | {budget} | {how} | {verdict} |");
}

/// Runs the release binary with `args`, returning wall time [ms], the exit code and the
/// child's own peak resident memory [MB] (wait4's rusage of that child alone).
fn process_rss(bin: &Path, args: &[&str]) -> (f64, Option<i32>, f64) {
    use std::process::Stdio;
    let t0 = Instant::now();
    let mut child = std::process::Command::new(bin)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: wait4 writes only into the status and rusage it is given.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut ru) };
    // Already reaped: std's wait returns at once (ECHILD), and the handle is done.
    let _ = child.wait();
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    (ms, code, ru.ru_maxrss as f64 / 1024.0)
}

/// [`process_rss`] without the memory.
fn process(bin: &Path, args: &[&str]) -> (f64, Option<i32>) {
    let (ms, code, _) = process_rss(bin, args);
    (ms, code)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let data = root.join("data");
    let tmp = std::env::temp_dir().join(format!("vdyn-bench-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let vdyn_bin = root.join("target/release/vdyn");
    println!("| stage | measured | budget | how | verdict |");
    println!("|---|---|---|---|---|");

    time("`vdyn synth`: all sample files", 5000.0, 3, || {
        vdyn::synth::generate(&data, &tmp.join("synth"), vdyn::synth::DEFAULT_SEED).unwrap()
    });

    // Half car: the 500 m / 1 ms ride of the linear model by exact discretisation.
    let car = HalfCar::new(
        vdyn::io::config::load_halfcar(&data.join("halfcar.toml")).unwrap(),
        true,
    );
    let road = vdyn::io::road::load(&data.join("mroad.mat")).unwrap();
    let mut buf = vdyn::model::halfcar::drive::RideBuffers::new();
    let track = vdyn::model::halfcar::drive::Track {
        x: &road.x,
        z: &road.left,
        speed: 80.0 / 3.6,
        length: 500.0,
        dt: 1e-3,
    };
    time(
        "half car: 500 m at 80 km/h, 1 ms output (22 501 steps, 16 outputs), road interpolation included, into preallocated buffers (`road_ride_into`)",
        1.5,
        50,
        || {
            vdyn::model::halfcar::drive::road_ride_into(&car, &track, "bench", &mut buf).unwrap();
            buf.ch(0)[buf.ch(0).len() - 1]
        },
    );
    time(
        "the same into fresh output vectors (`road_ride`, first touch of 3 MB)",
        10.0,
        20,
        || vdyn::model::halfcar::drive::road_ride(&car, &track, "bench").unwrap(),
    );
    let hp = vdyn::io::config::load_halfcar(&data.join("halfcar.toml")).unwrap();
    time(
        "damper optimisation: Nelder-Mead on the Wk-weighted ride, 500 m at 2 ms, trade-off curve included",
        60.0,
        10,
        || vdyn::study::ride::dampers(&hp, &road, Default::default()).unwrap(),
    );

    // Cornering: the whole command for one case, figures included.
    let vf = VehicleFile::load(&data.join("vehicle.toml")).unwrap();
    let veh = vf.case(&data.join("vehicle.toml"), "loaded").unwrap();
    let ss = handling::load(
        &data.join("steady_state_circular_loaded.mat"),
        FileKind::SteadyState,
        &vf.channels,
    )
    .unwrap();
    time(
        "fit cornering: identification of one case (no I/O)",
        150.0,
        20,
        || vdyn::ident::cornering::fit(&ss, &veh, Default::default()).unwrap(),
    );

    // FRF fits for one case, excluding figures.
    let pr = handling::load(
        &data.join("pseudo_random_loaded.mat"),
        FileKind::Dynamic,
        &vf.channels,
    )
    .unwrap();
    let res = vdyn::ident::cornering::fit(&ss, &veh, Default::default()).unwrap();
    let base = res.params(17.0, 1.0);
    let u = vdyn::signal::mean(&pr.vx);
    time(
        "fit frf: H1 estimates + Izz fit + (Izz, k) fit, one case",
        20.0,
        20,
        || {
            let w = vdyn::signal::Welch::new(pr.fs, 1024);
            let a = w.h1(&pr.delta_s, &pr.ay, "b").unwrap();
            let r = w.h1(&pr.delta_s, &pr.r, "b").unwrap();
            let d = vdyn::ident::frf::FrfData::from_estimates(&a, &r);
            vdyn::ident::frf::fit(&d, base, u, Default::default(), "b").unwrap()
        },
    );
    {
        // One step of the jackknife: H1 from the stored segment spectra without one segment,
        // then the (Izz, k) refit from the full-data estimate.
        let w = vdyn::signal::Welch::new(pr.fs, 1024);
        let seg = w.segments(&pr.delta_s, &[&pr.ay, &pr.r], "b").unwrap();
        let e = seg.h1(None);
        let d = vdyn::ident::frf::FrfData::from_estimates(&e[0], &e[1]);
        let full = vdyn::ident::frf::fit(&d, base, u, Default::default(), "b").unwrap();
        let start = full.relax.values();
        let mut j = 0;
        time(
            "one FRF refit in the jackknife loop: leave-one-segment-out H1 + (Izz, k) refit",
            0.2,
            200,
            || {
                j = (j + 1) % seg.segments();
                let e = seg.h1(Some(j));
                let dj = vdyn::ident::frf::FrfData::from_estimates(&e[0], &e[1]);
                vdyn::ident::frf::refit(&dj, base, u, &full.band_idx, &start, true, "b").unwrap()
            },
        );
    }
    {
        // The roll model's FRF fit of one case: the roll and roll + relaxation fits (warm
        // starts from the nested models, e1 identifiability check) and the comparison table
        // of all four models.
        let w = vdyn::signal::Welch::new(pr.fs, 1024);
        let seg = w.segments(&pr.delta_s, &[&pr.ay, &pr.r], "b").unwrap();
        let e = seg.h1(None);
        let d = vdyn::ident::frf::FrfData::from_estimates(&e[0], &e[1]);
        let full = vdyn::ident::frf::fit(&d, base, u, Default::default(), "b").unwrap();
        let given = vf.roll_given("loaded", base.m);
        time(
            "fit frf: roll-model fits (roll, roll + relaxation) and the four-model comparison, one case",
            5.0,
            20,
            || vdyn::ident::frf_roll::compare(&d, &full, base, given, u, "b").unwrap(),
        );
        // The roll + relaxation fit alone, warm-started from the relaxation fit's (Izz, k)
        // and the roll fit's roll parameters, as the comparison runs it.
        let c = vdyn::ident::frf_roll::compare(&d, &full, base, given, u, "b").unwrap();
        let nested = full.relax.values();
        time(
            "fit frf: the roll + relaxation fit alone (warm start from relaxation and roll), one case",
            5.0,
            20,
            || {
                vdyn::ident::frf_roll::fit_roll(
                    &d,
                    &full.band_idx,
                    base,
                    given,
                    u,
                    true,
                    vdyn::ident::frf_roll::WarmStart {
                        nested: &nested,
                        roll: Some(&c.roll),
                    },
                    "b",
                )
                .unwrap()
            },
        );
    }

    // One manoeuvre simulation: 10 s at 100 Hz.
    let ds: Vec<f64> = (0..1000).map(|i| 0.02 * (i as f64 * 0.01).sin()).collect();
    let model = vdyn::model::single_track::Model::Relaxed(
        vdyn::model::single_track::Params {
            izz: 2600.0,
            ..base
        },
        2.3e5,
    );
    time(
        "sim: one manoeuvre, 10 s at 100 Hz (relaxation model)",
        1.0,
        200,
        || {
            vdyn::model::single_track::simulate(
                &model,
                &ds,
                0.01,
                &vdyn::lti::drive::Speed::Constant(27.78),
            )
        },
    );

    // Brush: 1e6 evaluations on one core. Both slips change at every call (incommensurate
    // steps through κ ∈ [−1, 1) and α ∈ [0, 1) rad), so nothing of one evaluation can be
    // hoisted out of the loop and reused by the next.
    let bp = vdyn::model::brush::exercise_params();
    let grid = |mut f: Box<dyn FnMut(f64, f64) -> f64 + '_>| {
        let (mut s, mut k, mut a) = (0.0, -1.0, 0.0);
        for _ in 0..1_000_000 {
            s += f(k, a);
            k += 0.001_732_050_8;
            if k >= 1.0 {
                k -= 2.0;
            }
            a += 0.000_414_213_56;
            if a >= 1.0 {
                a -= 1.0;
            }
        }
        s
    };
    time(
        "brush: 10⁶ evaluations of `forces` (load given each call)",
        20.0,
        9,
        || {
            grid(Box::new(|k, a| {
                vdyn::model::brush::forces(k, a, 4000.0, &bp).unwrap().fy
            }))
        },
    );
    let at = vdyn::model::brush::AtLoad::new(4000.0, &bp);
    time(
        "brush: 10⁶ evaluations at one load (`AtLoad`)",
        20.0,
        9,
        || grid(Box::new(|k, a| at.forces(k, a).unwrap().fy)),
    );
    // Beyond the linear range: the axle fit and the nonlinear model on both manoeuvres.
    {
        use vdyn::study::{axle, cornering, dynamics, manoeuvres, Folder};
        let folder = Folder {
            data_dir: data.clone(),
            fits_dir: tmp.join("fits-axle"),
        };
        let (vf, cases) = folder.cases(&["loaded".to_string()], false).unwrap();
        let cs = cornering::run(&folder, &vf, &cases[0], Default::default()).unwrap();
        let tyre = folder.brush().unwrap();
        let f = dynamics::after_cornering(&folder, &vf, &cs, Default::default()).unwrap();
        let m = f.models(4.0);
        let j = manoeuvres::run(
            &folder,
            &vf,
            &m,
            manoeuvres::Manoeuvre::Jturn,
            manoeuvres::SpeedChoice::Default,
        )
        .unwrap();
        let l = manoeuvres::run(
            &folder,
            &vf,
            &m,
            manoeuvres::Manoeuvre::LaneChange,
            manoeuvres::SpeedChoice::Default,
        )
        .unwrap();
        time(
            "fit axle + nonlinear J-turn and lane change, one case",
            50.0,
            10,
            || {
                let ax = axle::study(&cs, &tyre).unwrap();
                let nl = ax.model(&f, true);
                (axle::nonlinear_run(&nl, &j), axle::nonlinear_run(&nl, &l))
            },
        );
    }
    if vdyn_bin.exists() {
        processes(&vdyn_bin, &data, &tmp);
        untrusted_input(&vdyn_bin, &tmp);
    } else {
        println!("(build `cargo build --release` first for the process benchmarks)");
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The commands as whole processes: `fit cornering`, the report (median of 5, and its peak
/// memory), and the 50-case campaign against the 2-case report's memory.
fn processes(bin: &Path, data: &Path, tmp: &Path) {
    let ws = tmp.join("ws");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let dirs = |d: &Path| {
        vec![
            "--data-dir".to_string(),
            s(d),
            "--fits-dir".into(),
            s(&ws.join("fits")),
            "--results-dir".into(),
            s(&ws.join("results")),
        ]
    };
    // Median wall time of n runs and the largest peak memory among them.
    let median_rss = |args: Vec<String>, n: usize| {
        let a: Vec<&str> = args.iter().map(|x| x.as_str()).collect();
        let runs: Vec<(f64, Option<i32>, f64)> = (0..n).map(|_| process_rss(bin, &a)).collect();
        let mut t: Vec<f64> = runs.iter().map(|r| r.0).collect();
        t.sort_by(f64::total_cmp);
        (t[n / 2], runs.iter().map(|r| r.2).fold(0.0, f64::max))
    };
    let median = |args: Vec<String>, n: usize| median_rss(args, n).0;
    let mut a = dirs(data);
    a.extend(["fit", "cornering", "--case", "loaded"].map(String::from));
    row(
        "`vdyn fit cornering --case loaded` as a process, figures included",
        median(a, 5),
        150.0,
        "process, median of 5",
    );
    let mut a = dirs(data);
    a.extend(["report", "--quiet"].map(String::from));
    let _ = median(a.clone(), 1);
    let (report_ms, rss2) = median_rss(a, 5);
    row(
        "`vdyn report`: the whole study on the bundled data (2 cases) with the jackknife and sandwich intervals, every figure (SVG)",
        report_ms,
        300.0,
        &format!("process, median of 5; peak memory {rss2:.0} MB"),
    );
    // The campaign: 50 cases generated next to the bundled ones.
    let camp = tmp.join("campaign");
    let (ms, code) = process(
        bin,
        &[
            "--data-dir",
            &s(data),
            "synth",
            "--campaign",
            "50",
            "--out",
            &s(&camp),
        ],
    );
    if code != Some(0) {
        println!("(synth --campaign failed: exit {code:?})");
        return;
    }
    // Generating data is not on the report's path (the proving ground integrates a 12-state
    // nonlinear car with substeps over 4 tests per case); a 30 s budget keeps it in hand.
    row(
        "`vdyn synth --campaign 50`: 50 load and tyre variants (4 tests each)",
        ms,
        30000.0,
        "process, once; about 2/3 of it is the pseudo-random test's 391-sine steering, which the mounted sensors' internal-step record evaluates 10 times per sample (6 before): a faster sum would change the bundled records' bits",
    );
    let mut a = dirs(&camp);
    a.extend(["report", "--quiet"].map(String::from));
    let args: Vec<&str> = a.iter().map(|x| x.as_str()).collect();
    let (ms, code, rss50) = process_rss(bin, &args);
    row(
        "`vdyn report` on the 50-case campaign",
        ms,
        5000.0,
        &format!(
            "process, once (exit {code:?}); peak memory {rss50:.0} MB = {:.2}× the 2-case report (budget 2×)",
            rss50 / rss2
        ),
    );
}

fn mat_element(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(&ty.to_le_bytes());
    b.extend_from_slice(&(data.len() as u32).to_le_bytes());
    b.extend_from_slice(data);
    while b.len() % 8 != 0 {
        b.push(0);
    }
    b
}

/// A compressed double column of `n` zeros, streamed through zlib (what scipy's savemat
/// with do_compression=True writes), without holding the data in memory.
fn compressed_zeros(name: &str, n: u64) -> Vec<u8> {
    use std::io::Write;
    let mut body = Vec::new();
    body.extend(mat_element(6, &[6, 0, 0, 0, 0, 0, 0, 0]));
    let dims: Vec<u8> = [n as i32, 1].iter().flat_map(|d| d.to_le_bytes()).collect();
    body.extend(mat_element(5, &dims));
    body.extend(mat_element(1, name.as_bytes()));
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
    let total = body.len() as u64 + 8 + 8 * n;
    z.write_all(&14u32.to_le_bytes()).unwrap();
    z.write_all(&(total as u32).to_le_bytes()).unwrap();
    z.write_all(&body).unwrap();
    z.write_all(&9u32.to_le_bytes()).unwrap();
    z.write_all(&((8 * n) as u32).to_le_bytes()).unwrap();
    let chunk = vec![0u8; 1 << 20];
    let mut left = 8 * n;
    while left > 0 {
        let k = left.min(chunk.len() as u64) as usize;
        z.write_all(&chunk[..k]).unwrap();
        left -= k as u64;
    }
    let data = z.finish().unwrap();
    let mut out = Vec::new();
    out.extend_from_slice(&15u32.to_le_bytes());
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend(data);
    out
}

fn mat_file(elements: &[Vec<u8>]) -> Vec<u8> {
    let mut h = b"MATLAB 5.0 MAT-file, vdyn bench".to_vec();
    h.resize(116, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(b"IM");
    for e in elements {
        h.extend_from_slice(e);
    }
    h
}

/// The decompression bomb (two 200-million-sample zero columns, 3 MB compressed) and a
/// 5-million-sample handling file: wall time and peak memory of `vdyn inspect` as a process.
fn untrusted_input(bin: &Path, tmp: &Path) {
    let bomb = tmp.join("bomb.mat");
    std::fs::write(
        &bomb,
        mat_file(&[
            compressed_zeros("t", 200_000_000),
            compressed_zeros("ay", 200_000_000),
        ]),
    )
    .unwrap();
    let size = std::fs::metadata(&bomb).unwrap().len() as f64 / 1e6;
    let (ms, code, rss) = process_rss(bin, &["inspect", bomb.to_str().unwrap()]);
    row(
        "untrusted: refuse the 2 × 200e6-sample decompression bomb (`vdyn inspect`)",
        ms,
        1000.0,
        &format!(
            "process, once (exit {code:?}, {size:.1} MB file, peak memory {rss:.0} MB of 200)"
        ),
    );
    let n = 5_000_000usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let cols = ["t", "vx", "ay", "r", "delta_s"];
    let els: Vec<Vec<u8>> = cols
        .iter()
        .map(|c| {
            let x: Vec<f64> = if *c == "t" {
                t.clone()
            } else if *c == "vx" {
                vec![20.0; n]
            } else {
                // a_y = vx·r, as a car's channels agree (the unit check refuses a file whose
                // r·vx/a_y is neither 1 nor a known unit factor).
                let scale = if *c == "ay" { 20.0 } else { 1.0 };
                t.iter().map(|v| scale * 0.01 * (v * 0.7).sin()).collect()
            };
            let mut body = Vec::new();
            body.extend(mat_element(6, &[6, 0, 0, 0, 0, 0, 0, 0]));
            let dims: Vec<u8> = [n as i32, 1].iter().flat_map(|d| d.to_le_bytes()).collect();
            body.extend(mat_element(5, &dims));
            body.extend(mat_element(1, c.as_bytes()));
            let raw: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
            body.extend(mat_element(9, &raw));
            mat_element(14, &body)
        })
        .collect();
    let big = tmp.join("big.mat");
    std::fs::write(&big, mat_file(&els)).unwrap();
    // Freed before the child is spawned: Linux counts the memory of the process a child is
    // spawned from into the child's maximum RSS.
    drop((els, t));
    let (ms, code, rss) = process_rss(bin, &["inspect", big.to_str().unwrap()]);
    row(
        "untrusted: `vdyn inspect` a 5e6-sample handling file",
        ms,
        2000.0,
        &format!(
            "process, once (exit {code:?}; {:.0} MB of channels; its peak memory, {rss:.0} MB here, counts this bench process's pages at the spawn: `cargo bench --bench mat_large` measures it from a small process)",
            5.0 * 8.0 * n as f64 / 1e6
        ),
    );
}
