//! Beyond the linear range: axle characteristics from the steady-state runs, the small-signal
//! stiffness against the proving ground's truth, the nonlinear model on the manoeuvres, the
//! linear limit, and bad input.

use crate::common;

use common::*;
use std::path::PathBuf;
use vdyn::io::handling::HandlingData;
use vdyn::model::single_track::{Params, VehicleCase};
use vdyn::study::manoeuvres::{self, Manoeuvre, SpeedChoice};
use vdyn::study::{axle, cornering, dynamics, InputFile};

fn truth(case: &str, key: &str) -> f64 {
    let t: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap();
    t["cases"][case][key].as_float().unwrap()
}

#[test]
fn small_signal_stiffness_and_the_nonlinear_model_on_the_bundled_data() {
    let folder = bundled_folder();
    let (vf, cases) = folder.cases(&[], true).unwrap();
    let tyre = folder.brush().unwrap();
    for c in &cases {
        let cs = cornering::run(&folder, &vf, c, Default::default()).unwrap();
        let ax = axle::study(&cs, &tyre).unwrap();
        // The tangent at α = 0 is the reference vehicle's small-signal stiffness, within 1.5%
        // (the secant of the linear range lies further off).
        for (i, key) in ["c1", "c2"].iter().enumerate() {
            let t = truth(&c.case, key);
            let dev = ax.small_signal[i].value / t - 1.0;
            assert!(dev.abs() < 0.015, "{} {key}: {dev:+.4}", c.case);
            assert!(ax.axles[i].saturation_visible, "{} {key}", c.case);
        }
        let f = dynamics::after_cornering(&folder, &vf, &cs, Default::default()).unwrap();
        let models = f.models(4.0);
        let nl = ax.model(&f, true);
        let j = manoeuvres::run(
            &folder,
            &vf,
            &models,
            Manoeuvre::Jturn,
            SpeedChoice::Default,
        )
        .unwrap();
        let l = manoeuvres::run(
            &folder,
            &vf,
            &models,
            Manoeuvre::LaneChange,
            SpeedChoice::Default,
        )
        .unwrap();
        let (jn, ln) = (axle::nonlinear_run(&nl, &j), axle::nonlinear_run(&nl, &l));
        // At the measured speed: J-turn a_y ≥ 92%, lane change ≥ 90%, both better than the
        // linear relaxation model. (The corrected a_y of the bundled body-fixed IMU, about
        // 0.2 m below the CG, carries the roll channel's noise twice differentiated, ρz ṗ,
        // about 0.1 m/s², which no model predicts: on ideal-sensor records the J-turn reached
        // 95%.)
        assert!(jn.ay_fit[2] >= 92.0, "{}: J-turn {:?}", c.case, jn.ay_fit);
        assert!(
            ln.ay_fit[2] >= 90.0,
            "{}: lane change {:?}",
            c.case,
            ln.ay_fit
        );
        assert!(ln.ay_fit[2] > ln.ay_fit[0] && jn.ay_fit[2] > jn.ay_fit[0]);
    }
}

fn case() -> VehicleCase {
    VehicleCase {
        case: "lin".into(),
        wheelbase: 2.6,
        steering_ratio: 16.0,
        front_axle_mass: 820.0,
        rear_axle_mass: 600.0,
    }
}

fn params(v: &VehicleCase) -> Params {
    Params {
        m: v.mass(),
        a: v.a(),
        b: v.b(),
        c1: 105_000.0,
        c2: 98_000.0,
        izz: 2000.0,
        is: v.steering_ratio,
    }
}

#[test]
fn on_linear_data_the_axle_fit_returns_the_linear_stiffness_and_sees_no_saturation() {
    let v = case();
    let p = params(&v);
    let d = linear_record(
        &p,
        &[0.5, 1.5, 3.0, 4.5, 6.0, 7.5, -1.0, -2.5, -4.0, -6.5],
        20,
        0.0,
        [0.0; 2],
        1,
    );
    let input = InputFile {
        name: "linear.mat".into(),
        sha256: String::new(),
    };
    let cs = cornering::study(&v, d, input, Default::default()).unwrap();
    let ax = axle::study(&cs, &vdyn::model::brush::exercise_params()).unwrap();
    assert!(
        ax.no_saturation,
        "{:?}",
        ax.axles.iter().map(|a| a.secant_at_max).collect::<Vec<_>>()
    );
    assert!(ax
        .warnings
        .iter()
        .any(|w| matches!(w, vdyn::study::Warning::NoSaturation { .. })));
    for (i, c) in [p.c1, p.c2].iter().enumerate() {
        let dev = ax.small_signal[i].value / c - 1.0;
        assert!(dev.abs() < 2e-3, "axle {i}: {dev:+.5}");
    }
}

#[test]
fn runs_below_2_m_s2_or_slip_beyond_15_degrees_are_refused() {
    let v = case();
    let p = params(&v);
    let input = || InputFile {
        name: "low.mat".into(),
        sha256: String::new(),
    };
    let low = linear_record(
        &p,
        &[0.3, 0.8, 1.2, 1.6, 1.9, -0.5, -1.0, -1.5],
        20,
        0.0,
        [0.0; 2],
        1,
    );
    let cs = cornering::study(&v, low, input(), Default::default()).unwrap();
    let e = axle::study(&cs, &vdyn::model::brush::exercise_params()).unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("every run lies below 2 m/s²"),
        "{e}"
    );
    // A run whose side slip is 20°: no steady state of this model.
    let mut d = linear_record(
        &p,
        &[0.5, 1.5, 3.0, 4.5, -1.0, -2.5, -4.0],
        20,
        0.0,
        [0.0; 2],
        1,
    );
    let n = d.len();
    let beta = d.beta.as_mut().unwrap();
    for b in &mut beta[n - 20..n] {
        *b = 20f64.to_radians();
    }
    let cs = cornering::study(&v, d, input(), Default::default()).unwrap();
    let e = axle::study(&cs, &vdyn::model::brush::exercise_params()).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("beyond 15°"), "{e}");
}

#[test]
fn fit_axle_and_sim_with_the_nonlinear_model_from_the_command_line() {
    let w = workspace();
    for f in [
        "steady_state_circular_loaded.mat",
        "pseudo_random_loaded.mat",
        "lane_change_loaded.mat",
        "Jturn_loaded.mat",
    ] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    let run = |a: &[&str]| vdyn(w.path(), a);
    assert_input_error(
        &{
            assert_eq!(
                run(&["fit", "cornering", "--case", "loaded", "--no-figures"]).code,
                0
            );
            assert_eq!(
                run(&[
                    "fit",
                    "frf",
                    "--case",
                    "loaded",
                    "--relaxation",
                    "--no-figures"
                ])
                .code,
                0
            );
            run(&["sim", "jturn", "--case", "loaded", "--model", "nonlinear"])
        },
        "run `vdyn fit axle --case loaded` first",
    );
    let r = run(&["--json", "fit", "axle", "--case", "loaded"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert!(j["small_signal"][0]["value"].as_f64().unwrap() > 1e4);
    assert!(w
        .path()
        .join("results/axle/fig_2l_handling_loaded.svg")
        .exists());
    let t: toml::Table =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
            .unwrap();
    assert!(t.contains_key("axle") && t.contains_key("cornering"));
    let r = run(&[
        "--json",
        "sim",
        "lane-change",
        "--case",
        "loaded",
        "--model",
        "all",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let f = j["nonlinear"]["ay_fit"].as_array().unwrap();
    assert!(f[2].as_f64().unwrap() > f[0].as_f64().unwrap());
}

#[test]
fn output_error_recovers_izz_and_k_from_the_models_own_time_histories() {
    use vdyn::lti::drive::Speed;
    use vdyn::model::single_track::{simulate, Model};
    use vdyn::study::dynamics::CaseModels;
    use vdyn::study::timedomain::{self, Record};
    let v = case();
    let p = Params {
        izz: 2300.0,
        ..params(&v)
    };
    let k = 210_000.0;
    let dt = 0.01;
    let n = 1200;
    let u = 25.0;
    let ds: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            0.06 * (1.3 * t).sin() + 0.03 * (4.1 * t).sin() * (t / 2.0).min(1.0)
        })
        .collect();
    let (ay, r) = simulate(&Model::Relaxed(p, k), &ds, dt, &Speed::Constant(u));
    let rec = Record {
        name: "synthetic".into(),
        data: HandlingData {
            path: PathBuf::from("synthetic.mat"),
            t: (0..n).map(|i| i as f64 * dt).collect(),
            vx: vec![u; n],
            ay,
            r,
            delta_s: ds,
            beta: None,
            run: None,
            roll: None,
            fs: 100.0,
        },
        speed: u,
    };
    // Start 20% off in both.
    let start = CaseModels {
        case: "x".into(),
        rigid: Params {
            izz: 1.2 * p.izz,
            ..p
        },
        relaxed: Params {
            izz: 1.2 * p.izz,
            ..p
        },
        k: 0.8 * k,
        linear_range: 4.0,
        c_cov: [[0.0; 2]; 2],
        c_source: vdyn::study::dynamics::CSource::SmallSignal,
        roll: None,
        roll_chosen: false,
        spread: Default::default(),
        joint_rigid: None,
        joint_relaxed: None,
        roll_joint: None,
    };
    let f = timedomain::fit(&start, &rec, false).unwrap();
    let (izz, kk) = (f.estimates[0].value, f.estimates[1].value);
    assert!((izz / p.izz - 1.0).abs() < 1e-5, "Izz {izz}");
    assert!((kk / k - 1.0).abs() < 1e-5, "k {kk}");
}

#[test]
fn fit_timedomain_from_the_command_line() {
    let w = workspace();
    for f in [
        "steady_state_circular_unloaded.mat",
        "pseudo_random_unloaded.mat",
        "Jturn_unloaded.mat",
    ] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    assert_eq!(
        vdyn(
            w.path(),
            &["fit", "cornering", "--case", "unloaded", "--no-figures"]
        )
        .code,
        0
    );
    assert_eq!(
        vdyn(
            w.path(),
            &[
                "fit",
                "frf",
                "--case",
                "unloaded",
                "--relaxation",
                "--no-figures"
            ]
        )
        .code,
        0
    );
    let r = vdyn(
        w.path(),
        &[
            "--json",
            "fit",
            "timedomain",
            "--case",
            "unloaded",
            "--test",
            "jturn",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let izz = j["estimates"][0]["value"].as_f64().unwrap();
    // Within 8%: the J-turn reaches beyond the small-signal range, where the held
    // small-signal C1, C2 overstate the effective stiffness and Izz takes up the rest
    // (+5.6% on the noise-free twin, data/coverage.toml; +1.3% with the secant of 2c).
    assert!(
        (izz / truth("unloaded", "izz") - 1.0).abs() < 0.08,
        "Izz {izz}"
    );
    let r = vdyn(
        w.path(),
        &[
            "fit",
            "timedomain",
            "--case",
            "unloaded",
            "--test",
            "sideways",
        ],
    );
    assert_eq!(r.code, 2);
}

#[test]
fn at_0_1_m_s2_the_nonlinear_model_is_the_linear_one_with_the_tangent_stiffnesses() {
    use vdyn::lti::drive::Speed;
    use vdyn::model::single_track::{simulate, Model};
    let folder = bundled_folder();
    let (vf, cases) = folder.cases(&["unloaded".to_string()], false).unwrap();
    let cs = cornering::run(&folder, &vf, &cases[0], Default::default()).unwrap();
    let ax = axle::study(&cs, &folder.brush().unwrap()).unwrap();
    let mut p = cs.params(2100.0);
    // The Magic-Formula characteristics, whose cubic term the tolerances below are made for
    // (a brush characteristic's |α|α term departs at second order; which one AIC selects
    // depends on the data), with their own tangents (the small-signal estimate is made
    // without them).
    let mf = |i: usize| {
        ax.axles[i]
            .magic_formula
            .as_ref()
            .expect("the bundled data fit a Magic Formula")
            .curve
    };
    p.c1 = mf(0).tangent();
    p.c2 = mf(1).tangent();
    let (k, sigma) = (240_000.0, [p.c1 / 240_000.0, p.c2 / 240_000.0]);
    let nl = vdyn::model::axle::Nonlinear {
        p,
        front: mf(0),
        rear: mf(1),
        sigma: Some(sigma),
    };
    // A steering ramp to the steady a_y `target` at 100 km/h; the largest differences in
    // a_y and r between the models, and the linear model's peak a_y.
    let u = 100.0 / 3.6;
    let run = |target: f64| {
        let level = p.steer_ss(u * u / target, target);
        let ds: Vec<f64> = (0..600)
            .map(|i| level * ((i as f64 * 0.01 - 1.0) / 0.2).clamp(0.0, 1.0))
            .collect();
        let (ay1, r1) = nl.simulate(&ds, 0.01, &[u]);
        let (ay2, r2) = simulate(&Model::Relaxed(p, k), &ds, 0.01, &Speed::Constant(u));
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let peak = ay2.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        (diff(&ay1, &ay2), diff(&r1, &r2), peak)
    };
    let (eay, er, peak) = run(0.1);
    assert!((peak - 0.1).abs() < 0.01, "peak {peak}");
    // The difference is the characteristics' curvature, not the integration (which agrees
    // to 1e-6 of the peak with straight characteristics, see model::axle): at α ≈ 7e-4 rad
    // the Magic Formula's cubic term is about 1.7e-5 of the force, so a_y differs by
    // 1.7e-6 m/s², 1.7e-5 of the response.
    assert!(eay < 2e-6, "a_y differs by {eay:.2e} m/s²");
    assert!(eay / peak < 2e-5);
    assert!(er < 2e-7, "r differs by {er:.2e} rad/s");
    // A second check that it is the curvature: the cubic term's difference scales with the
    // cube of the level (halving the level divides it by 8), an integration error linearly.
    let (eay_half, _, _) = run(0.05);
    let ratio = eay / eay_half;
    assert!((ratio / 8.0 - 1.0).abs() < 0.1, "ratio {ratio}");
}
