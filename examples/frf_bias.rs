//! Controlled experiments on the bias of the FRF chain's Izz and k (items 2f-2h) on the
//! virtual proving ground: noise-free pseudo-random steering records of each case of a data
//! folder, one effect switched at a time, fitted by the relaxation model of
//! [`vdyn::ident::frf`] holding the true C1, C2 of the case.
//!
//!     cargo run --release --example frf_bias [-- FOLDER [SEEDS]]
//!     cargo run --release --example frf_bias -- coverage FOLDER [SEEDS]
//!
//! The second form prints the coverage rows of [`vdyn::study::coverage::run_small_signal`]
//! for one folder (nothing written).
//!
//! FOLDER (default data) holds vehicle.toml and reference_vehicle.toml. The rows:
//!
//! - `proving ground`: the reference vehicle as the test programme drives it (0.18 rad RMS);
//! - `C1 held +1%`, `C2 held +1%`: the same record, the fit holding a C 1% high (the
//!   sensitivity of Izz, k to the held stiffness);
//! - `amplitude / 4`, `/ 16`: the same steering at a quarter and a sixteenth of the amplitude
//!   (tyre and load-transfer nonlinearity vanish with the amplitude);
//! - `no load transfer`: roll centres on the ground and the CG 1 mm high: roll and the load
//!   transfer through the springs and the roll centres vanish;
//! - `linear model`: the relaxation model of vdyn with the truth simulated on the same
//!   steering at the same speed: what the H1 estimate and the fit alone do;
//! - window rows: that linear model with another Welch window (the default is 1024).
//!
//! The columns are the bias of Izz and k against the truth [%]. Before them: the coverage
//! study's noise-free target of every case (the default pipeline on the noise-free twin) with
//! the amplitude model-form shift, and the relaxation and roll + relaxation fits of a
//! proving-ground record and of vdyn's roll + relaxation model simulated with the truth (the
//! proving ground's slip angles leave out the h φ̇/u that model's tyres see).

use std::path::PathBuf;
use vdyn::ident::frf::{self, Band, FrfData};
use vdyn::model::single_track::{self, Model, Params};
use vdyn::signal::Welch;
use vdyn::synth::{self, manoeuvres, rng::Rng, vehicle::Vehicle};

fn fit(delta_s: &[f64], ay: &[f64], r: &[f64], u: f64, truth: Params, window: usize) -> (f64, f64) {
    let welch = Welch {
        fs: manoeuvres::FS,
        nperseg: window,
        noverlap: window / 2,
    };
    let seg = welch.segments(delta_s, &[ay, r], "experiment").unwrap();
    let data = FrfData::from_all(&seg.h1(None));
    let res = frf::fit(&data, truth, u, Band::default(), "experiment").unwrap();
    let v = res.relax.values();
    (v[0], v[1])
}

/// The relaxation model's FRFs with C1, C2 fitted beside Izz, k: p = (Izz, k, C1, C2), the
/// residuals of [`frf::FrfProblem`].
struct Joint<'a> {
    inner: frf::FrfProblem<'a>,
}

impl vdyn::ident::lsq::Problem for Joint<'_> {
    fn names(&self) -> Vec<String> {
        ["Izz", "k", "C1", "C2"].map(String::from).to_vec()
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let mut q = frf::FrfProblem {
            data: self.inner.data,
            idx: self.inner.idx.clone(),
            base: self.inner.base,
            u: self.inner.u,
            relaxation: true,
        };
        q.base.c1 = p[2];
        q.base.c2 = p[3];
        vdyn::ident::lsq::Problem::residuals(&q, &p[..2])
    }
}

/// Izz, k, C1, C2 of the joint fit, started at the truth.
fn joint(delta_s: &[f64], ay: &[f64], r: &[f64], u: f64, truth: Params, k: f64) -> [f64; 4] {
    let welch = Welch {
        fs: manoeuvres::FS,
        nperseg: 1024,
        noverlap: 512,
    };
    let seg = welch.segments(delta_s, &[ay, r], "experiment").unwrap();
    let data = FrfData::from_all(&seg.h1(None));
    let idx = frf::band_indices(&data, &Band::default());
    let prob = Joint {
        inner: frf::FrfProblem {
            data: &data,
            idx,
            base: truth,
            u,
            relaxation: true,
        },
    };
    let b = [frf::IZZ_BOUNDS, frf::K_BOUNDS, (1e3, 1e7), (1e3, 1e7)];
    let res =
        vdyn::ident::lsq::solve(&prob, &[truth.izz, k, truth.c1, truth.c2], &b, "joint").unwrap();
    let v = res.values();
    [v[0], v[1], v[2], v[3]]
}

fn row(name: &str, got: (f64, f64), izz: f64, k: f64) {
    println!(
        "| {name} | {:+.2}% | {:+.2}% |",
        100.0 * (got.0 / izz - 1.0),
        100.0 * (got.1 / k - 1.0)
    );
}

fn experiment(v: &Vehicle, seed: u64) {
    let truth = v.linear_params();
    let k = v.tyre.lateral_stiffness * 2.0;
    let izz = truth.izz;
    println!(
        "\n{} (C1 {:.0}, C2 {:.0}, Izz {izz:.0}, k {k:.0})\n",
        v.case, truth.c1, truth.c2
    );
    println!("| record | Izz bias | k bias |\n|---|---|---|");
    let run = |v: &Vehicle, rms: f64| {
        let tr = manoeuvres::pseudo_random(
            v,
            &mut Rng::new(seed),
            synth::RANDOM_DURATION,
            rms,
            manoeuvres::SUBSTEPS,
        );
        let u = tr.vx.iter().sum::<f64>() / tr.vx.len() as f64;
        (tr, u)
    };
    let (tr, u) = run(v, synth::RANDOM_RMS);
    row(
        "proving ground",
        fit(&tr.delta_s, &tr.ay, &tr.r, u, truth, 1024),
        izz,
        k,
    );
    let j = joint(&tr.delta_s, &tr.ay, &tr.r, u, truth, k);
    println!(
        "| proving ground, C1, C2 fitted too | {:+.2}% | {:+.2}% | C1 {:+.2}%, C2 {:+.2}% |",
        100.0 * (j[0] / izz - 1.0),
        100.0 * (j[1] / k - 1.0),
        100.0 * (j[2] / truth.c1 - 1.0),
        100.0 * (j[3] / truth.c2 - 1.0)
    );
    for (name, f1, f2) in [("C1 held +1%", 1.01, 1.0), ("C2 held +1%", 1.0, 1.01)] {
        let mut held = truth;
        held.c1 *= f1;
        held.c2 *= f2;
        row(name, fit(&tr.delta_s, &tr.ay, &tr.r, u, held, 1024), izz, k);
    }
    for d in [4.0, 16.0] {
        let (t, u) = run(v, synth::RANDOM_RMS / d);
        row(
            &format!("amplitude / {d}"),
            fit(&t.delta_s, &t.ay, &t.r, u, truth, 1024),
            izz,
            k,
        );
    }
    // Load transfer off: CG and roll centres on the ground (φ and the geometric transfer
    // vanish with the roll arm).
    let mut stiff = v.clone();
    stiff.body.roll_centre_front = 0.0;
    stiff.body.roll_centre_rear = 0.0;
    stiff.h_cg = 1e-3;
    let (t, u) = run(&stiff, synth::RANDOM_RMS);
    row(
        "no load transfer",
        fit(&t.delta_s, &t.ay, &t.r, u, truth, 1024),
        izz,
        k,
    );
    let model = Model::Relaxed(truth, k);
    let (ay, r) = single_track::simulate(
        &model,
        &tr.delta_s,
        1.0 / manoeuvres::FS,
        &vdyn::lti::drive::Speed::Constant(u),
    );
    for w in [1024, 512, 2048, 4096] {
        row(
            &format!("linear model, window {w}"),
            fit(&tr.delta_s, &ay, &r, u, truth, w),
            izz,
            k,
        );
    }
}

/// The coverage study's noise-free target: the twin folder (seed 1) through the default
/// pipeline (small-signal C1, C2 held), beside the same record fitted holding the truth.
fn pipeline(dir: &std::path::Path) {
    use vdyn::study::{self, cornering, dynamics, Folder, Test};
    let work = std::env::temp_dir().join(format!("vdyn-frf-bias-{}", std::process::id()));
    vdyn::study::coverage::noise_free_twin(dir, &work).unwrap();
    let folder = Folder {
        data_dir: work.clone(),
        fits_dir: work.join("fits"),
    };
    let o = study::all::StudyOptions::default();
    let (vf, cases) = folder.cases(&[], true).unwrap();
    let vehicles = synth::vehicles(&work).unwrap();
    println!("\nnoise-free twin (seed 1), default pipeline\n");
    println!("| case | C1 held | C2 held | Izz, chain | k, chain | Izz, true C | k, true C | C1, C2 equivalent-linear / held | shift of Izz, k |\n|---|---|---|---|---|---|---|---|---|");
    for (c, v) in cases.iter().zip(&vehicles) {
        let truth = v.linear_params();
        let k = 2.0 * v.tyre.lateral_stiffness;
        let cs = cornering::run(&folder, &vf, c, o.cornering).unwrap();
        let f = dynamics::after_cornering(&folder, &vf, &cs, o.frf).unwrap();
        let d = folder.load(&vf, Test::PseudoRandom, &c.case).unwrap();
        let u = d.vx.iter().sum::<f64>() / d.vx.len() as f64;
        let t = fit(&d.delta_s, &d.ay, &d.r, u, truth, 1024);
        let pc = |x: f64, y: f64| format!("{:+.2}%", 100.0 * (x / y - 1.0));
        let a = f.amplitude;
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.4}, {:.4} | {:+.2}%, {:+.2}% |",
            c.case,
            pc(f.base.c1, truth.c1),
            pc(f.base.c2, truth.c2),
            pc(f.izz_relaxed().value, truth.izz),
            pc(f.k().value, k),
            pc(t.0, truth.izz),
            pc(t.1, k),
            a.c_ratio[0],
            a.c_ratio[1],
            100.0 * (a.izz_ratio - 1.0),
            100.0 * (a.k_ratio - 1.0)
        );
    }
    let _ = std::fs::remove_dir_all(&work);
}

/// `coverage FOLDER SEEDS`: the small-signal coverage rows of one folder, printed only.
fn coverage(dir: &std::path::Path, seeds: usize) {
    let work = std::env::temp_dir().join(format!("vdyn-frf-bias-cov-{}", std::process::id()));
    let t = vdyn::study::coverage::run_small_signal(dir, seeds, &work).unwrap();
    println!("| case | parameter | mean half-width | covers the truth | covers the target | bias |\n|---|---|---|---|---|---|");
    for r in &t.rows {
        println!(
            "| {} | {} | ±{:.2}% | {}/{seeds} | {}/{seeds} | {:+.2}% |",
            r.case,
            r.parameter,
            r.mean_half_width_percent,
            r.covers_truth,
            r.covers_target,
            r.bias_percent
        );
    }
    let _ = std::fs::remove_dir_all(&work);
}

/// The roll + relaxation model on the proving ground and on vdyn's own roll + relaxation
/// model simulated with the truth (whose tyres see the roll-axis point's lateral velocity,
/// the h φ̇/u the proving ground's slip angles leave out): Izz of the relaxation and roll +
/// relaxation fits, truth's C1, C2 and roll table held.
fn roll_experiment(v: &Vehicle, seed: u64) {
    use vdyn::ident::frf_roll::{fit_roll, WarmStart};
    use vdyn::model::single_track_roll::{GivenSource, RollGiven, RollModel, RollParams};
    let truth = v.linear_params();
    let k = 2.0 * v.tyre.lateral_stiffness;
    let rt = v.roll_truth();
    let given = RollGiven {
        ms: rt.ms,
        h: rt.h,
        ixx: rt.ixx,
        source: GivenSource::VehicleFile,
    };
    let tr = manoeuvres::pseudo_random(
        v,
        &mut Rng::new(seed),
        synth::RANDOM_DURATION,
        synth::RANDOM_RMS / 16.0,
        manoeuvres::SUBSTEPS,
    );
    let u = tr.vx.iter().sum::<f64>() / tr.vx.len() as f64;
    let model = RollModel {
        p: truth,
        roll: RollParams {
            ms: rt.ms,
            h: rt.h,
            ixx: rt.ixx,
            k_phi: rt.k_phi,
            d_phi: rt.d_phi,
            e1: 0.0,
            e2: 0.0,
        },
        k: Some(k),
    };
    let [ay_m, r_m, phi_m] = model.simulate(
        &tr.delta_s,
        1.0 / manoeuvres::FS,
        &vdyn::lti::drive::Speed::Constant(u),
    );
    let welch = Welch {
        fs: manoeuvres::FS,
        nperseg: 1024,
        noverlap: 512,
    };
    for (name, ay, r, phi) in [
        ("proving ground, amplitude / 16", &tr.ay, &tr.r, &tr.roll),
        ("vdyn's roll + relaxation model", &ay_m, &r_m, &phi_m),
    ] {
        let seg = welch.segments(&tr.delta_s, &[ay, r, phi], "roll").unwrap();
        let data = FrfData::from_all(&seg.h1(None));
        let res = frf::fit(&data, truth, u, Band::default(), "roll").unwrap();
        let rv = res.relax.values();
        let rf = fit_roll(
            &data,
            &res.band_idx,
            truth,
            given,
            u,
            true,
            WarmStart {
                nested: &rv,
                roll: None,
            },
            "roll",
        )
        .unwrap();
        let e = &rf.fit.estimates;
        println!(
            "| {} | {name} | {:+.2}% | {:+.2}% | {:+.2}% | {:+.2}% |",
            v.case,
            100.0 * (rv[0] / truth.izz - 1.0),
            100.0 * (rv[1] / k - 1.0),
            100.0 * (e[0].value / truth.izz - 1.0),
            100.0 * (e[1].value / k - 1.0)
        );
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("coverage") {
        let dir = PathBuf::from(std::env::args().nth(2).unwrap());
        let seeds = std::env::args()
            .nth(3)
            .and_then(|s| s.parse().ok())
            .unwrap_or(20);
        coverage(&dir, seeds);
        return;
    }
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data"));
    pipeline(&dir);
    println!("\n| case | record | Izz, relaxation | k, relaxation | Izz, roll + relaxation | k, roll + relaxation |\n|---|---|---|---|---|---|");
    for v in synth::vehicles(&dir).unwrap() {
        roll_experiment(&v, 2);
    }
    let seeds: u64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    for v in synth::vehicles(&dir).unwrap() {
        for seed in 1..=seeds {
            experiment(&v, seed);
        }
    }
}
