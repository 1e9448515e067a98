//! Timings of vdyn's stages against their budgets (run with `cargo bench`). Timings live
//! here, never in tests.

use std::path::Path;
use std::time::Instant;
use vdyn::io::config::VehicleFile;
use vdyn::io::handling::{self, FileKind};
use vdyn::model::halfcar::HalfCar;

fn time<T>(name: &str, budget_ms: f64, reps: usize, mut f: impl FnMut() -> T) {
    let _ = f();
    let t0 = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(f());
    }
    let ms = t0.elapsed().as_secs_f64() * 1e3 / reps as f64;
    let verdict = if ms <= budget_ms { "ok" } else { "OVER BUDGET" };
    println!("{name:<56} {ms:>10.3} ms   (budget {budget_ms} ms) {verdict}");
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let data = root.join("data");
    let tmp = std::env::temp_dir().join(format!("vdyn-bench-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let vdyn_bin = root.join("target/release/vdyn");

    time("synth: generate all sample files", 5000.0, 2, || {
        vdyn::synth::generate(&data, &tmp.join("synth"), vdyn::synth::DEFAULT_SEED).unwrap()
    });

    // Half car: the 500 m / 1 ms ride of the linear model by exact discretisation.
    let car = HalfCar::new(
        vdyn::io::config::load_halfcar(&data.join("halfcar.toml")).unwrap(),
        true,
    );
    let road = vdyn::io::road::load(&data.join("mroad.mat")).unwrap();
    time(
        "halfcar: 500 m ride at 80 km/h, 1 ms output (linear)",
        2.0,
        20,
        || {
            vdyn::model::halfcar::drive::road_ride(
                &car,
                &road.x,
                &road.left,
                80.0 / 3.6,
                500.0,
                1e-3,
                "bench",
            )
            .unwrap()
        },
    );

    {
        let ss = car.state_space();
        time("  halfcar: discretisation (FOH, 1 ms)", 1.0, 50, || {
            ss.discretise(1e-3, vdyn::lti::Hold::First)
        });
        let d = ss.discretise(1e-3, vdyn::lti::Hold::First);
        let u: Vec<f64> = (0..22501)
            .flat_map(|k| [1e-3 * (k as f64 * 0.01).sin(), 0.0, 1.0])
            .collect();
        let x0 = vec![0.0; 8];
        time(
            "  halfcar: 22 501 steps, 16 outputs (simulate_flat)",
            2.0,
            50,
            || d.simulate_flat(&x0, &u),
        );
        time(
            "  halfcar: 22 501 steps, 16 outputs (simulate_channels)",
            2.0,
            50,
            || d.simulate_channels(&x0, &u),
        );
        time("  halfcar: road interpolation", 1.0, 50, || {
            (0..22501)
                .map(|k| {
                    vdyn::model::halfcar::drive::interp(
                        &road.x,
                        &road.left,
                        2.6 + 22.22 * k as f64 * 1e-3,
                    )
                })
                .sum::<f64>()
        });
        time("  halfcar: simulate_linear", 2.0, 50, || {
            vdyn::model::halfcar::drive::simulate_linear(
                &car,
                &nalgebra::DVector::zeros(8),
                1e-3,
                [vec![0.0; 22501], vec![0.0; 22501]],
                vdyn::lti::Hold::First,
            )
        });
    }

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
    if vdyn_bin.exists() {
        let ws = tmp.join("ws");
        std::fs::create_dir_all(&ws).unwrap();
        time(
            "vdyn fit cornering --case loaded (process, figures)",
            150.0,
            5,
            || {
                std::process::Command::new(&vdyn_bin)
                    .args([
                        "--data-dir",
                        data.to_str().unwrap(),
                        "--fits-dir",
                        ws.join("fits").to_str().unwrap(),
                        "--results-dir",
                        ws.join("results").to_str().unwrap(),
                        "fit",
                        "cornering",
                        "--case",
                        "loaded",
                    ])
                    .output()
                    .unwrap()
            },
        );
        time(
            "vdyn report (whole study, every figure; process)",
            2000.0,
            2,
            || {
                std::process::Command::new(&vdyn_bin)
                    .args([
                        "--data-dir",
                        data.to_str().unwrap(),
                        "--fits-dir",
                        ws.join("fits").to_str().unwrap(),
                        "--results-dir",
                        ws.join("results").to_str().unwrap(),
                        "report",
                        "--quiet",
                    ])
                    .output()
                    .unwrap()
            },
        );
    } else {
        println!("(build `cargo build --release` first for the process benchmarks)");
    }

    // FRF fits for one case, excluding figures.
    let pr = handling::load(
        &data.join("pseudo_random_loaded.mat"),
        FileKind::Dynamic,
        &vf.channels,
    )
    .unwrap();
    let res = vdyn::ident::cornering::fit(&ss, &veh, Default::default()).unwrap();
    let base = res.params(17.0, 1.0);
    time(
        "fit frf: H1 estimates + Izz fit + (Izz, k) fit, one case",
        20.0,
        20,
        || {
            let w = vdyn::signal::Welch::new(pr.fs, 1024);
            let a = w.h1(&pr.delta_s, &pr.ay, "b").unwrap();
            let r = w.h1(&pr.delta_s, &pr.r, "b").unwrap();
            let d = vdyn::ident::frf::FrfData::from_estimates(&a, &r);
            vdyn::ident::frf::fit(&d, base, 27.78, Default::default(), "b").unwrap()
        },
    );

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

    // Brush: 1e6 evaluations on one core.
    let bp = vdyn::model::brush::exercise_params();
    time(
        "brush: 1e6 evaluations (forces, load given each call)",
        30.0,
        3,
        || {
            let mut s = 0.0;
            for i in 0..1_000_000 {
                let k = -1.0 + 2.0 * (i % 1000) as f64 / 1000.0;
                let a = (i / 1000) as f64 * 1e-3;
                let f = vdyn::model::brush::forces(k, a, 4000.0, &bp).unwrap();
                s += f.fy;
            }
            s
        },
    );
    let at = vdyn::model::brush::AtLoad::new(4000.0, &bp);
    time("brush: 1e6 evaluations (AtLoad sweep)", 30.0, 3, || {
        let mut s = 0.0;
        for i in 0..1_000_000 {
            let k = -1.0 + 2.0 * (i % 1000) as f64 / 1000.0;
            let a = (i / 1000) as f64 * 1e-3;
            s += at.forces(k, a).unwrap().fy;
        }
        s
    });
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
        untrusted_input(&vdyn_bin, &tmp);
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// Peak resident memory of the children waited for so far [MB] (the largest of them).
fn children_max_rss_mb() -> f64 {
    // SAFETY: getrusage only writes into the struct it is given.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut u) };
    u.ru_maxrss as f64 / 1024.0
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
    let run = |args: &[&str]| {
        let t0 = Instant::now();
        let out = std::process::Command::new(bin).args(args).output().unwrap();
        (t0.elapsed().as_secs_f64() * 1e3, out.status.code())
    };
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
    let (ms, code) = run(&["inspect", bomb.to_str().unwrap()]);
    println!(
        "{:<56} {ms:>10.3} ms   (budget 1000 ms, exit {code:?}, {size:.1} MB file, peak {:.0} MB of 200)",
        "untrusted: refuse the 2 x 200e6-sample bomb",
        children_max_rss_mb()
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
                t.iter().map(|v| 0.01 * (v * 0.7).sin()).collect()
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
    let (ms, code) = run(&["inspect", big.to_str().unwrap()]);
    println!(
        "{:<56} {ms:>10.3} ms   (exit {code:?}; {:.0} MB of channels, peak {:.0} MB)",
        "untrusted: inspect a 5e6-sample handling file",
        5.0 * 8.0 * n as f64 / 1e6,
        children_max_rss_mb()
    );
}
