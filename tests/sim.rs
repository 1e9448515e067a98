//! `vdyn sim`: the discretised simulation against closed forms and a fine-step integration,
//! the bundled manoeuvres with the truth parameters, and bad input.

use crate::common;

use common::*;
use nalgebra::DMatrix;
use num_complex::Complex64;
use vdyn::lti::drive::Speed;
use vdyn::lti::rk4;
use vdyn::model::single_track::Params;
use vdyn::model::single_track::{simulate, Model};

fn params() -> Params {
    Params {
        m: 1306.5,
        a: 1.0038,
        b: 1.5062,
        c1: 110_000.0,
        c2: 89_000.0,
        izz: 2100.0,
        is: 17.0,
    }
}

#[test]
fn steering_step_matches_the_closed_form_step_response() {
    // y(t) = C V diag((e^{λt} − 1)/λ) V⁻¹ B δ + D δ from the eigen-decomposition of A.
    let p = params();
    let u = 27.78;
    let ss = p.state_space(u);
    let level = 0.05;
    let dt = 0.01;
    let n = 400;
    let (ay, r) = simulate(&Model::Rigid(p), &vec![level; n], dt, &Speed::Constant(u));
    let a = ss.a.map(|x| Complex64::new(x, 0.0));
    let eig = ss.a.complex_eigenvalues();
    // Eigenvectors of the 2×2 A: (a12, λ − a11).
    let v = DMatrix::from_fn(2, 2, |i, j| {
        if i == 0 {
            a[(0, 1)]
        } else {
            eig[j] - a[(0, 0)]
        }
    });
    let vinv = v.clone().try_inverse().unwrap();
    let b = ss.b.map(|x| Complex64::new(x, 0.0));
    let c = ss.c.map(|x| Complex64::new(x, 0.0));
    for k in 0..n {
        let t = k as f64 * dt;
        let dg = DMatrix::from_fn(2, 2, |i, j| {
            if i == j {
                ((eig[i] * t).exp() - 1.0) / eig[i]
            } else {
                Complex64::new(0.0, 0.0)
            }
        });
        let x = &v * dg * &vinv * &b * Complex64::new(level, 0.0);
        let y = &c * x;
        let ay_exact = y[(0, 0)].re + ss.d[(0, 0)] * level;
        let r_exact = y[(1, 0)].re;
        assert!(
            (ay[k] - ay_exact).abs() < 1e-9,
            "t {t}: {} vs {ay_exact}",
            ay[k]
        );
        assert!((r[k] - r_exact).abs() < 1e-9);
    }
}

#[test]
fn relaxed_model_matches_a_fine_step_integration() {
    let p = params();
    let (u, k) = (25.0, 2.3e5);
    let ss = p.state_space_relaxed(u, k);
    let dt = 0.01;
    let n = 300;
    // A smooth steering input; FOH is exact for its piecewise-linear interpolant, which the
    // RK4 reference integrates at dt/100.
    let ds: Vec<f64> = (0..n)
        .map(|i| 0.05 * (1.0 - (-(i as f64) * dt / 0.3).exp()))
        .collect();
    let (ay, r) = simulate(&Model::Relaxed(p, k), &ds, dt, &Speed::Constant(u));
    let sub = 100;
    let h = dt / sub as f64;
    let dsc = ds.clone();
    let input = move |t: f64| {
        let i = ((t / dt).floor() as usize).min(n - 2);
        let w = t / dt - i as f64;
        dsc[i] * (1.0 - w) + dsc[i + 1] * w
    };
    let xs = rk4(
        |t, x| {
            (0..4)
                .map(|i| (0..4).map(|j| ss.a[(i, j)] * x[j]).sum::<f64>() + ss.b[(i, 0)] * input(t))
                .collect()
        },
        &[0.0; 4],
        h,
        (n - 1) * sub,
    );
    for kk in 0..n {
        let x = &xs[kk * sub];
        let ay_ref: f64 = (0..4).map(|j| ss.c[(0, j)] * x[j]).sum();
        let r_ref = x[1];
        assert!(
            (ay[kk] - ay_ref).abs() < 1e-6,
            "{kk}: {} vs {ay_ref}",
            ay[kk]
        );
        assert!((r[kk] - r_ref).abs() < 1e-6);
    }
}

#[test]
fn truth_parameters_predict_the_jturn_well_and_the_lane_change_less_well() {
    let w = workspace();
    for case in ["unloaded", "loaded"] {
        for f in [
            format!("Jturn_{case}.mat"),
            format!("lane_change_{case}.mat"),
        ] {
            std::fs::copy(data_dir().join(&f), w.path().join("data").join(&f)).unwrap();
        }
        truth_fit_file(w.path(), case);
        let r = vdyn(
            w.path(),
            &[
                "--json",
                "sim",
                "lane-change",
                "--case",
                case,
                "--export",
                "lc.mat",
            ],
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        let jt = &j["jturn"];
        let lc = &j["result"];
        for (m, o) in [
            ("rigid", "ay"),
            ("rigid", "r"),
            ("relaxed", "ay"),
            ("relaxed", "r"),
        ] {
            let fj = jt[m][o]["fit_percent"].as_f64().unwrap();
            let fl = lc[m][o]["fit_percent"].as_f64().unwrap();
            assert!(fj > 90.0, "{case} {m}: J-turn fit {fj}");
            assert!(fl < fj, "{case} {m}: lane change {fl} vs J-turn {fj}");
        }
        assert!(lc["peak_ay"].as_f64().unwrap() > 4.0);
        let e = vdyn::io::mat::read(&w.path().join("lc.mat")).unwrap();
        assert!(e.get("ay_model_relaxation").is_ok());
        assert!(w
            .path()
            .join(format!("results/sim/fig_2k_lane_change_{case}.svg"))
            .exists());
    }
}

#[test]
fn bad_input_for_the_simulations() {
    let w = workspace();
    std::fs::copy(
        data_dir().join("Jturn_loaded.mat"),
        w.path().join("data/Jturn_loaded.mat"),
    )
    .unwrap();
    let r = vdyn(w.path(), &["sim", "jturn", "--case", "loaded"]);
    assert_input_error(&r, "fit file not found");
    truth_fit_file(w.path(), "loaded");
    let f = w.path().join("fits/loaded.toml");
    let full = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, full.split("[relaxation]").next().unwrap()).unwrap();
    let r = vdyn(w.path(), &["sim", "jturn", "--case", "loaded"]);
    assert_input_error(&r, "run `vdyn fit frf --case loaded --relaxation` first");
    std::fs::write(
        &f,
        full.replace(
            "[relaxation.k_n_per_m]\nvalue = ",
            "[relaxation.k_n_per_m]\nvalue = \"stiff\" #",
        ),
    )
    .unwrap();
    let r = vdyn(w.path(), &["sim", "jturn", "--case", "loaded"]);
    assert_input_error(&r, "value = \"stiff\"");
    std::fs::write(
        &f,
        full.replace(
            "[relaxation.k_n_per_m]\nvalue = ",
            "[relaxation.k_n_per_m]\nvalue = -",
        ),
    )
    .unwrap();
    let r = vdyn(w.path(), &["sim", "jturn", "--case", "loaded"]);
    assert_input_error(&r, "relaxation.k_n_per_m.value");
    std::fs::write(&f, &full).unwrap();
    assert_input_error(
        &vdyn(
            w.path(),
            &["sim", "jturn", "--case", "loaded", "--speed", "0"],
        ),
        "needs forward motion",
    );
    // A steering record with a gap in time.
    let mut a = handling_arrays(500);
    for v in a[0].data.iter_mut().skip(300) {
        *v += 0.2;
    }
    write_mat(&w.path().join("data/Jturn_loaded.mat"), &a);
    assert_input_error(
        &vdyn(w.path(), &["sim", "jturn", "--case", "loaded"]),
        "not uniformly sampled",
    );
    assert!(!w.path().join("results").exists());
}

#[test]
fn sensor_zeros_do_not_change_the_manoeuvre_comparison() {
    use vdyn::study::manoeuvres::{self, Manoeuvre, SpeedChoice};
    use vdyn::study::{cornering, dynamics, InputFile, Test};
    let folder = bundled_folder();
    let (vf, cases) = folder.cases(&["unloaded".to_string()], false).unwrap();
    let cs = cornering::run(&folder, &vf, &cases[0], Default::default()).unwrap();
    let models = dynamics::after_cornering(&folder, &vf, &cs, Default::default())
        .unwrap()
        .models(4.0);
    for (which, test) in [
        (Manoeuvre::Jturn, Test::Jturn),
        (Manoeuvre::LaneChange, Test::LaneChange),
    ] {
        let d = folder.load(&vf, test, "unloaded").unwrap();
        let input = InputFile::of(&folder.test_path(test, "unloaded")).unwrap();
        let run = |d: vdyn::io::handling::HandlingData| {
            manoeuvres::study(&models, which, d, input.clone(), SpeedChoice::Default).unwrap()
        };
        // Larger zeros than any sensor of the bundled data: a 0.57° steering-wheel zero,
        // −0.2 m/s² and +0.005 rad/s.
        let mut shifted = d.clone();
        shifted.delta_s.iter_mut().for_each(|v| *v += 0.01);
        shifted.ay.iter_mut().for_each(|v| *v -= 0.2);
        shifted.r.iter_mut().for_each(|v| *v += 0.005);
        let (a, b) = (run(d.clone()), run(shifted));
        let (za, zb) = (a.zeros.unwrap(), b.zeros.unwrap());
        assert_eq!(za.lead_in_s, zb.lead_in_s);
        assert!((zb.delta_s - za.delta_s - 0.01).abs() < 1e-12);
        assert!((zb.ay - za.ay + 0.2).abs() < 1e-12);
        assert!((zb.r - za.r - 0.005).abs() < 1e-12);
        // The zeroed records and so every metric are the same to rounding.
        for (x, y) in [
            (a.rigid.ay, b.rigid.ay),
            (a.rigid.r, b.rigid.r),
            (a.relaxed.ay, b.relaxed.ay),
            (a.relaxed.r, b.relaxed.r),
        ] {
            assert!((x.fit_percent - y.fit_percent).abs() < 1e-9);
            assert!((x.rms_error - y.rms_error).abs() < 1e-12);
        }
        // The zeros found are the proving ground's sensor offsets (truth.toml: δ_s 0.002
        // rad, a_y 0.03 m/s², r 0.001 rad/s) within the noise of a lead-in mean (noise
        // 0.002 rad, 0.05 m/s², 0.002 rad/s over ≥ 185 samples: 3σ = 0.0005, 0.011, 0.0005).
        assert!((za.delta_s - 0.002).abs() < 0.0005, "{za:?}");
        assert!((za.ay - 0.03).abs() < 0.011, "{za:?}");
        assert!((za.r - 0.001).abs() < 0.0005, "{za:?}");
        // Without its straight lead-in the record is compared as measured.
        let mut cut = d.clone();
        let from = (2.0 * cut.fs) as usize;
        for x in [
            &mut cut.t,
            &mut cut.vx,
            &mut cut.ay,
            &mut cut.r,
            &mut cut.delta_s,
        ] {
            x.drain(..from);
        }
        let c = run(cut.clone());
        assert!(c.zeros.is_none());
        assert_eq!(c.data.ay, cut.ay);
    }
}

/// A workspace with the bundled loaded case's manoeuvres and its committed fit file (which
/// holds every section the simulations read, [axle] included).
fn sim_workspace() -> crate::common::TempDir {
    let w = workspace();
    for f in ["Jturn_loaded.mat", "lane_change_loaded.mat"] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    let fits = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/loaded.toml");
    std::fs::create_dir_all(w.path().join("fits")).unwrap();
    std::fs::copy(fits, w.path().join("fits/loaded.toml")).unwrap();
    w
}

#[test]
fn model_choice_reports_only_the_models_chosen() {
    let w = sim_workspace();
    for what in ["jturn", "lane-change"] {
        let run = |model: &str, json: bool| {
            let mut a = vec![];
            if json {
                a.push("--json");
            }
            a.extend([
                "sim",
                what,
                "--case",
                "loaded",
                "--no-figures",
                "--model",
                model,
            ]);
            let r = vdyn(w.path(), &a);
            assert_eq!(r.code, 0, "{what} {model}: {}", r.stderr);
            r.stdout
        };
        let linear_row = "no relaxation, a_y";
        let nonlinear_row = "nonlinear model (axle characteristics";
        let t = run("nonlinear", false);
        assert!(t.contains(nonlinear_row) && !t.contains(linear_row), "{t}");
        assert!(
            !t.contains("linear with relaxation") && !t.contains("ISO 7401"),
            "{t}"
        );
        let t = run("linear", false);
        assert!(!t.contains(nonlinear_row) && t.contains(linear_row), "{t}");
        let t = run("all", false);
        assert!(t.contains(nonlinear_row) && t.contains(linear_row), "{t}");
        let j =
            |model: &str| -> serde_json::Value { serde_json::from_str(&run(model, true)).unwrap() };
        let (n, l, a) = (j("nonlinear"), j("linear"), j("all"));
        for k in ["result", "jturn", "comparison"] {
            assert!(n.get(k).is_none(), "{what}: --model nonlinear has {k}");
        }
        assert!(n["nonlinear"]["ay_fit"].is_array() && n["case"] == "loaded");
        assert!(l.get("nonlinear").is_none() && l["result"]["rigid"].is_object());
        assert!(a["nonlinear"].is_object() && a["result"]["rigid"].is_object());
        assert_eq!(a["nonlinear"], n["nonlinear"]);
        assert_eq!(a["result"], l["result"]);
        assert_ne!(n, a);
    }
}

#[test]
fn the_rigid_models_jturn_ay_has_no_overshoot_and_so_no_peak_time() {
    use vdyn::signal::iso7401::Peak;
    use vdyn::study::dynamics::CaseModels;
    use vdyn::study::manoeuvres::{self, Manoeuvre, SpeedChoice};
    let folder = bundled_folder();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for case in ["unloaded", "loaded"] {
        let (vf, _) = folder.cases(&[case.to_string()], false).unwrap();
        let models = CaseModels::from_fit(&root.join(format!("fits/{case}.toml")), case).unwrap();
        let s = manoeuvres::run(
            &folder,
            &vf,
            &models,
            Manoeuvre::Jturn,
            SpeedChoice::Default,
        )
        .unwrap();
        let row = |name: &str| s.response_times.iter().find(|r| r.source == name).unwrap();
        // The 2-state model's a_y rises to a plateau (its highest point 0.56% above the last
        // second's mean, within the 1% an overshoot must exceed): no peak.
        let rigid = row("no relaxation");
        assert_eq!(rigid.ay.peak, Some(Peak::NoOvershoot), "{case}: {rigid:?}");
        assert!(rigid.ay.response_time.unwrap() > 0.0);
        // Its yaw rate does overshoot, so it has a peak time after its response time.
        if let Some(Peak::At {
            time_s,
            overshoot_percent,
        }) = rigid.r.peak
        {
            assert!(time_s > rigid.r.response_time.unwrap() && overshoot_percent > 1.0);
        }
    }
}

#[test]
fn simulations_name_their_fit_file_and_parameters_and_warn_of_a_far_speed() {
    let w = sim_workspace();
    let fit: toml::Table =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
            .unwrap();
    let v = |sec: &str, key: &str| fit[sec][key]["value"].as_float().unwrap();
    for what in ["jturn", "lane-change"] {
        let r = vdyn(
            w.path(),
            &["--json", "sim", what, "--case", "loaded", "--no-figures"],
        );
        assert_eq!(r.code, 0, "{}", r.stderr);
        let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        let p = &j["params"];
        assert!(p["fit_file"].as_str().unwrap().ends_with("loaded.toml"));
        let close = |a: &serde_json::Value, b: f64| (a.as_f64().unwrap() / b - 1.0).abs() < 1e-12;
        assert!(close(
            &p["izz_no_relaxation_kg_m2"],
            v("yaw_inertia", "izz_kgm2")
        ));
        assert!(close(
            &p["izz_relaxation_kg_m2"],
            v("relaxation", "izz_kgm2")
        ));
        // C1, C2 are those the relaxation fit held, recorded with it (the small-signal ones).
        let held = &fit["relaxation"]["stiffness"];
        assert_eq!(held["source"].as_str(), Some("small_signal"));
        assert_eq!(p["c_source"], "small_signal");
        let c = |k: &str| held[k]["value"].as_float().unwrap();
        assert!(close(&p["c1_n_per_rad"], c("c1_n_per_rad")));
        assert!(close(&p["c2_n_per_rad"], c("c2_n_per_rad")));
        assert!(!close(&p["c1_n_per_rad"], v("cornering", "c1_n_per_rad")));
        assert!(close(&p["k_n_per_m"], v("relaxation", "k_n_per_m")));
        // σ_i = C_i/k of the C_i the fit held and its k (the file stores σ once, as k).
        let k = v("relaxation", "k_n_per_m");
        assert!(close(&p["sigma_m"][0], c("c1_n_per_rad") / k));
        assert!(close(&p["sigma_m"][1], c("c2_n_per_rad") / k));
        assert!(
            j["result"].get("warnings").is_none(),
            "{what}: {}",
            j["result"]
        );
        let mean = j["result"]["speed_mean"].as_f64().unwrap() * 3.6;
        let t = vdyn(w.path(), &["sim", what, "--case", "loaded", "--no-figures"]).stdout;
        assert!(
            t.contains("parameters from ") && t.contains("kg m²") && t.contains("σ1 "),
            "{t}"
        );
        // The mean speed is named once.
        assert_eq!(t.matches("mean").count(), 1, "{t}");
        // 9% from the record's mean: quiet; 300 km/h: warned, with the rule.
        let at = |kmh: f64| {
            let s = format!("{kmh:.3}");
            vdyn(
                w.path(),
                &[
                    "sim",
                    what,
                    "--case",
                    "loaded",
                    "--no-figures",
                    "--speed",
                    &s,
                ],
            )
            .stdout
        };
        assert!(!at(mean * 1.09).contains("warning"));
        let t = at(300.0);
        assert!(
            t.contains("warning: the simulation runs at 300.0 km/h")
                && t.contains("more than 10% apart"),
            "{t}"
        );
    }
}

#[test]
fn terminal_outputs_name_units_and_models_as_the_rest_of_vdyn() {
    let w = sim_workspace();
    // fit timedomain: units on every parameter, no e-notation, and the fit to the data.
    let r = vdyn(
        w.path(),
        &["fit", "timedomain", "--case", "loaded", "--test", "jturn"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let izz = r
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("Izz"))
        .unwrap();
    assert!(izz.contains("kg m²") && !izz.contains("e3"), "{izz}");
    assert!(r
        .stdout
        .lines()
        .any(|l| l.trim_start().starts_with("k ") && l.contains("N/m")));
    // The residual variance as a fraction of the signals' (no χ²: no noise level is
    // assumed) is the pooled (1 − fit %)² of the two channels: to the rounding of the printed
    // fit % (±0.05 points, ±0.01 points of the variance) and the n/(n − p) of s² (0.1%).
    let line = r
        .stdout
        .lines()
        .find(|l| l.contains("fit to estimation data (relaxation model): a_y "))
        .unwrap_or_else(|| panic!("{}", r.stdout));
    assert!(!r.stdout.contains("χ²"), "{}", r.stdout);
    let pct = |after: &str| -> f64 {
        let rest = &line[line.find(after).unwrap() + after.len()..];
        rest[..rest.find('%').unwrap()].trim().parse().unwrap()
    };
    let (fa, fr, var) = (pct("a_y "), pct(", r "), pct("residual variance "));
    let pooled = 50.0 * ((1.0 - fa / 100.0).powi(2) + (1.0 - fr / 100.0).powi(2));
    assert!(
        (var - pooled).abs() <= 0.02 + 0.002 * pooled,
        "{line}: pooled {pooled}"
    );
    let j: serde_json::Value = serde_json::from_str(
        &vdyn(
            w.path(),
            &[
                "--json",
                "fit",
                "timedomain",
                "--case",
                "loaded",
                "--test",
                "jturn",
            ],
        )
        .stdout,
    )
    .unwrap();
    // The fitted model's fit % on its own (prefiltered) record: above 85%. With the
    // small-signal C1, C2 held, which overstate the effective stiffness of a J-turn beyond
    // the small-signal range, the a_y fit is 89% on the loaded J-turn (above 90% with the
    // secant of 2c).
    for f in j["fit_percent"].as_array().unwrap() {
        let f = f.as_f64().unwrap();
        assert!(f > 85.0 && f <= 100.0, "{f}");
    }
    // eigen: the model is "no relaxation" as everywhere else.
    let r = vdyn(w.path(), &["eigen", "--case", "loaded", "--no-figures"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("no relaxation") && !r.stdout.contains("2-state"),
        "{}",
        r.stdout
    );
    // The lane change never reaches a steady state: no steady-error column; the J-turn has it.
    let lc = vdyn(
        w.path(),
        &["sim", "lane-change", "--case", "loaded", "--no-figures"],
    )
    .stdout;
    assert!(!lc.contains("steady error"), "{lc}");
    let jt = vdyn(
        w.path(),
        &["sim", "jturn", "--case", "loaded", "--no-figures"],
    )
    .stdout;
    assert!(jt.contains("steady error"), "{jt}");
    let iso = jt
        .lines()
        .find(|l| l.contains("ISO 7401 no relaxation"))
        .unwrap();
    assert!(iso.contains("peak no overshoot;"), "{iso}");
}

#[test]
fn the_roll_model_of_the_fit_file_runs_with_model_roll() {
    // The committed fit file has [roll] (roll + relaxation): `--model roll` runs it alone,
    // names its parameters, and its a_y, r fits are those of a model close to the
    // relaxation one on these data (the bundled car's roll barely reaches a_y and r).
    // The committed fits hold no [roll] when the data select relaxation: fit the roll +
    // relaxation model into the workspace's fit file first.
    let w = sim_workspace();
    for f in [
        "steady_state_circular_loaded.mat",
        "pseudo_random_loaded.mat",
    ] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    let fit = vdyn(
        w.path(),
        &[
            "fit",
            "frf",
            "--case",
            "loaded",
            "--model",
            "roll+relaxation",
        ],
    );
    assert_eq!(fit.code, 0, "{}", fit.stderr);
    let args = |json: bool| {
        let mut a = vec![];
        if json {
            a.push("--json");
        }
        a.extend([
            "sim",
            "jturn",
            "--case",
            "loaded",
            "--no-figures",
            "--model",
            "roll",
        ]);
        a
    };
    let r = vdyn(w.path(), &args(false));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("roll model (roll + relaxation)"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("K_φ") && r.stdout.contains("peak |φ|"),
        "{}",
        r.stdout
    );
    assert!(!r.stdout.contains("no relaxation, a_y"), "{}", r.stdout);
    let j: serde_json::Value = serde_json::from_str(&vdyn(w.path(), &args(true)).stdout).unwrap();
    assert!(j.get("result").is_none() && j.get("nonlinear").is_none());
    assert_eq!(j["roll"]["model"], "roll_relaxation");
    let fit = j["roll"]["metrics"]["ay"]["fit_percent"].as_f64().unwrap();
    assert!(fit > 80.0, "a_y fit {fit}%");
    // `all` runs it beside the others.
    let a = vdyn(
        w.path(),
        &[
            "sim",
            "jturn",
            "--case",
            "loaded",
            "--no-figures",
            "--model",
            "all",
        ],
    );
    assert!(
        a.stdout.contains("roll model (roll + relaxation)")
            && a.stdout.contains("no relaxation, a_y")
    );
    // Without [roll]: exit 2, naming the section and the command that writes it.
    let p = w.path().join("fits/loaded.toml");
    let t = std::fs::read_to_string(&p).unwrap();
    let cut = t.find("[roll]").unwrap();
    let rest = t[cut..]
        .find("\n[relaxation]")
        .map_or(t.len(), |e| cut + e + 1);
    let without = format!(
        "{}{}",
        &t[..cut],
        if rest < t.len() { &t[rest..] } else { "" }
    );
    assert!(
        !without.contains("[roll"),
        "the [roll] tables are cut: {without}"
    );
    std::fs::write(&p, without).unwrap();
    let r = vdyn(w.path(), &args(false));
    assert_input_error(&r, "loaded.toml");
    assert!(
        r.stderr.contains("[roll]") && r.stderr.contains("--model roll"),
        "{}",
        r.stderr
    );
}

/// A 6 s record at 100 Hz: a steering sweep of 0.2 to 2 Hz at a speed that rises from 15 to
/// 25 m/s with a deterministic ripple of ±0.05 m/s per sample (as a measured vx's noise).
fn sweep_at_varying_speed() -> (Vec<f64>, Vec<f64>) {
    let n = 600;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
    let ds = t
        .iter()
        .map(|t| 0.05 * (2.0 * std::f64::consts::PI * (0.2 + 0.15 * t) * t).sin())
        .collect();
    let us = t
        .iter()
        .enumerate()
        .map(|(k, t)| 15.0 + 10.0 * t / 6.0 + 0.05 * ((k * 7919 % 13) as f64 / 6.0 - 1.0))
        .collect();
    (ds, us)
}

#[test]
fn the_speed_grid_matches_the_per_sample_discretisation() {
    // The scheduled simulation discretises at speeds rounded to a grid of ratio 1 + 1e-4
    // (|Δu/u| ≤ 5e-5); the exact reference re-discretises at every sample's speed. Held
    // within 2e-4 of each output's peak (lti::drive states the bound), while the
    // mean-speed simulation is more than 1% off (the test would see a wrong schedule).
    use vdyn::lti::drive::{simulate_per_sample, simulate_scheduled};
    let (ds, us) = sweep_at_varying_speed();
    let mean = us.iter().sum::<f64>() / us.len() as f64;
    for model in [Model::Rigid(params()), Model::Relaxed(params(), 240e3)] {
        let sys = |u: f64| model.system(u);
        let grid = simulate_scheduled(sys, &ds, 0.01, &Speed::Varying(us.clone()));
        let exact = simulate_per_sample(sys, &ds, 0.01, &us);
        let held = simulate_scheduled(sys, &ds, 0.01, &Speed::Constant(mean));
        assert_eq!(grid.len(), exact.len());
        for ((g, e), h) in grid.iter().zip(&exact).zip(&held) {
            let peak = e.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let dev = |a: &[f64]| {
                a.iter()
                    .zip(e)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            };
            assert!(peak > 0.0);
            assert!(dev(g) <= 2e-4 * peak, "grid {:.2e} of peak", dev(g) / peak);
            assert!(
                dev(h) > 1e-2 * peak,
                "mean speed {:.2e} of peak",
                dev(h) / peak
            );
        }
    }
}

#[test]
fn absurd_parameters_discretise_to_nan_instead_of_hanging() {
    // A stiffness of 1e45 N/rad (drawn from an undetermined fit) puts the augmented matrix's
    // norm far beyond what the Padé scaling's norm estimates can hold; the discretisation
    // gives NaN (nalgebra's exp would square the matrix 2^64 − 1 times).
    let mut p = params();
    p.c1 = 1e45;
    let d = p.state_space(20.0).discretise(0.01, vdyn::lti::Hold::First);
    assert!(d.phi.iter().all(|v| v.is_nan()));
    let (ay, _) = simulate(
        &Model::Rigid(p),
        &[0.0, 0.01, 0.02],
        0.01,
        &Speed::Constant(20.0),
    );
    assert!(ay.iter().skip(1).all(|v| !v.is_finite()));
    // An ordinary car is untouched: a finite transition matrix.
    let d = params()
        .state_space(20.0)
        .discretise(0.01, vdyn::lti::Hold::First);
    assert!(d.phi.iter().all(|v| v.is_finite()));
}
