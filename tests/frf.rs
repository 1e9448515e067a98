//! `vdyn fit frf` and `vdyn eigen`: recovery from exact FRFs, the bundled data against their
//! truth, eigenvalues against closed forms, and bad input.

use crate::common;

use common::*;
use vdyn::ident::frf::{fit, Band, FrfData};
use vdyn::model::single_track::{Params, AY, R};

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

fn exact_data(p: &Params, u: f64, k: Option<f64>) -> FrfData {
    let f: Vec<f64> = (0..=300).map(|i| i as f64 * 0.01).collect();
    let ss = match k {
        Some(k) => p.state_space_relaxed(u, k),
        None => p.state_space(u),
    };
    let h: Vec<_> = f.iter().map(|&x| ss.freq_response(x)).collect();
    FrfData {
        h_ay: h.iter().map(|m| m[(AY, 0)]).collect(),
        h_r: h.iter().map(|m| m[(R, 0)]).collect(),
        coh_ay: vec![1.0; f.len()],
        coh_r: vec![1.0; f.len()],
        segments: 20,
        f,
        roll: None,
    }
}

#[test]
fn exact_frfs_give_back_izz_and_k() {
    let p = params();
    let u = 27.0;
    let d = exact_data(&p, u, None);
    let r = fit(&d, Params { izz: 1.0, ..p }, u, Band::default(), "exact").unwrap();
    assert!(
        (r.yaw.values()[0] / p.izz - 1.0).abs() < 1e-6,
        "Izz {}",
        r.yaw.values()[0]
    );
    let k = 2.3e5;
    let d = exact_data(&p, u, Some(k));
    let r = fit(&d, Params { izz: 1.0, ..p }, u, Band::default(), "exact").unwrap();
    let v = r.relax.values();
    assert!((v[0] / p.izz - 1.0).abs() < 1e-6, "Izz {}", v[0]);
    assert!((v[1] / k - 1.0).abs() < 1e-6, "k {}", v[1]);
    assert!(r.relaxation_supported);
}

#[test]
fn data_without_tyre_lag_say_so() {
    let p = params();
    let d = exact_data(&p, 27.0, None);
    let r = fit(&d, Params { izz: 1.0, ..p }, 27.0, Band::default(), "exact").unwrap();
    assert!(!r.relaxation_supported);
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, vdyn::ident::warning::FrfWarning::NotSupported { .. })));
}

#[test]
fn eigenvalues_match_the_characteristic_polynomial_and_the_relaxed_limit() {
    let p = params();
    for u in [10.0, 27.8, 41.7] {
        let a = p.state_space(u).a;
        // λ² − tr(A) λ + det(A) = 0 with the closed-form trace and determinant.
        let l = p.a + p.b;
        let tr = -(p.c1 + p.c2) / (p.m * u) - (p.a * p.a * p.c1 + p.b * p.b * p.c2) / (p.izz * u);
        let det = p.c1 * p.c2 * l * l / (p.m * p.izz * u * u)
            * (1.0 + p.understeer_gradient() * u * u / l);
        assert!((a.trace() - tr).abs() < 1e-12 * tr.abs());
        assert!((a.determinant() - det).abs() < 1e-9 * det.abs());
        let disc = tr * tr - 4.0 * det;
        let modes = p.state_space(u).modes();
        if disc < 0.0 {
            let (re, im) = (tr / 2.0, (-disc).sqrt() / 2.0);
            assert!((modes[0].re - re).abs() < 1e-9 && (modes[0].im - im).abs() < 1e-9);
        }
        // The 4-state model's slow mode tends to the 2-state one as k grows: the difference
        // falls like the tyre lag σ/u (σ = C/k), 1e-3 of it at σ ≈ 1 mm.
        let err = |k: f64| {
            let m4 = p.state_space_relaxed(u, k).modes();
            let slow = m4
                .iter()
                .min_by(|x, y| x.natural_frequency_hz.total_cmp(&y.natural_frequency_hz))
                .unwrap()
                .clone();
            (slow.natural_frequency_hz / modes[0].natural_frequency_hz - 1.0).abs()
                + (slow.damping_ratio - modes[0].damping_ratio).abs()
        };
        assert!(err(1e8) < 2e-3, "{}", err(1e8));
        assert!(err(1e8) < err(1e7) && err(1e7) < err(1e6));
    }
}

fn truth(case: &str, key: &str) -> f64 {
    let t: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap();
    t["cases"][case][key].as_float().unwrap()
}

fn bundled_workspace() -> crate::common::TempDir {
    let w = workspace();
    for c in ["unloaded", "loaded"] {
        for f in [
            format!("steady_state_circular_{c}.mat"),
            format!("pseudo_random_{c}.mat"),
        ] {
            std::fs::copy(data_dir().join(&f), w.path().join("data").join(&f)).unwrap();
        }
    }
    w
}

#[test]
fn bundled_data_give_izz_and_k_and_relaxation_helps() {
    let w = bundled_workspace();
    let r = vdyn(w.path(), &["fit", "frf", "--all"]);
    // Cases run in the order of vehicle.toml: the first one has no fit file yet.
    assert_input_error(&r, "run `vdyn fit cornering --case unloaded` first");
    assert_eq!(
        vdyn(w.path(), &["fit", "cornering", "--all", "--no-figures"]).code,
        0
    );
    let r = vdyn(
        w.path(),
        &[
            "--json",
            "fit",
            "frf",
            "--all",
            "--relaxation",
            "--show-matrices",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    for c in j["cases"].as_array().unwrap() {
        let case = c["case"].as_str().unwrap();
        let res = &c["result"];
        let izz = res["relax"]["estimates"][0]["value"].as_f64().unwrap();
        assert!(
            (izz / truth(case, "izz") - 1.0).abs() < 0.10,
            "{case}: Izz {izz}"
        );
        let izz2 = res["yaw"]["estimates"][0]["value"].as_f64().unwrap();
        assert!(
            (izz2 / truth(case, "izz") - 1.0).abs() < 0.10,
            "{case}: Izz (2-state) {izz2}"
        );
        let k = res["relax"]["estimates"][1]["value"].as_f64().unwrap();
        assert!((k / truth(case, "k") - 1.0).abs() < 0.20, "{case}: k {k}");
        let s_no = res["yaw_metrics"]["weighted_ssr"].as_f64().unwrap();
        let s_re = res["relax_metrics"]["weighted_ssr"].as_f64().unwrap();
        assert!(s_re < s_no);
        assert!(res["f_test_p"].as_f64().unwrap() < 0.01);
        assert_eq!(c["relaxation_improves"], true);
        for key in ["izz_rule_of_thumb", "sigma"] {
            assert!(!res[key].is_null(), "{key}");
        }
        for key in ["sigma1", "sigma2"] {
            assert!(c[key]["value"].as_f64().unwrap() > 0.0, "{key}");
        }
        assert_eq!(c["matrices"]["a"].as_array().unwrap().len(), 4);
    }
    let t: toml::Table =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
            .unwrap();
    for s in ["cornering", "yaw_inertia", "relaxation", "vehicle", "meta"] {
        assert!(t.contains_key(s), "{s}");
    }
    assert!(w.path().join("results/frf/fig_2h_bode_loaded.svg").exists());
    let e = vdyn(w.path(), &["--json", "eigen", "--speeds", "50,100,150"]);
    assert_eq!(e.code, 0, "{}", e.stderr);
    let j: serde_json::Value = serde_json::from_str(&e.stdout).unwrap();
    assert_eq!(j["rows"].as_array().unwrap().len(), 2 * 2 * 3);
    assert!(w
        .path()
        .join("results/eigen/fig_2i_eigen_speed.svg")
        .exists());
}

#[test]
fn bad_input_for_the_frf_fit() {
    let w = bundled_workspace();
    assert_eq!(
        vdyn(
            w.path(),
            &["fit", "cornering", "--case", "loaded", "--no-figures"]
        )
        .code,
        0
    );
    let r = vdyn(
        w.path(),
        &["fit", "frf", "--case", "loaded", "--window", "100000"],
    );
    assert_input_error(&r, "shorter than one window");
    let r = vdyn(
        w.path(),
        &["fit", "frf", "--case", "loaded", "--coherence", "0.99999"],
    );
    assert_input_error(&r, "have coherence ≥ 0.99999");
    // A record whose speed drifts by 10%.
    let mut a = handling_arrays(15000);
    let n = a[1].data.len();
    for (i, v) in a[1].data.iter_mut().enumerate() {
        *v = 27.0 * (1.0 + 0.1 * i as f64 / n as f64);
    }
    let mut rng = vdyn::synth::rng::Rng::new(1);
    let ds: Vec<f64> = (0..n).map(|_| 0.05 * rng.normal()).collect();
    a[4].data = ds.clone();
    a[3].data = ds.iter().map(|d| 0.4 * d).collect();
    a[2].data = ds.iter().map(|d| 11.0 * d).collect();
    write_mat(&w.path().join("data/pseudo_random_loaded.mat"), &a);
    let r = vdyn(
        w.path(),
        &["fit", "frf", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("warning: the speed varies by"),
        "{}",
        r.stdout
    );
}
