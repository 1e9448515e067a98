//! `vdyn fit cornering`: recovery of known stiffnesses, honest intervals, the bundled data
//! against their truth, and bad input.

use crate::common;

use common::*;
use vdyn::ident::cornering::{fit, Options};
use vdyn::io::config::VehicleCase;
use vdyn::io::handling::HandlingData;
use vdyn::model::single_track::Params;

fn case() -> VehicleCase {
    VehicleCase {
        case: "test".into(),
        wheelbase: 2.51,
        steering_ratio: 17.0,
        front_axle_mass: 784.0,
        rear_axle_mass: 522.5,
    }
}

fn params(v: &VehicleCase) -> Params {
    Params {
        m: v.mass(),
        a: v.a(),
        b: v.b(),
        c1: 105_000.0,
        c2: 92_000.0,
        izz: 2000.0,
        is: v.steering_ratio,
    }
}

const AYS: [f64; 10] = [0.5, 1.5, 2.5, 3.5, 6.0, -1.0, -2.0, -3.0, -4.0, -7.0];

#[test]
fn noise_free_linear_data_give_back_the_stiffnesses() {
    let v = case();
    let p = params(&v);
    let d = linear_record(&p, &AYS, 50, 0.0, [0.0, 0.0], 1);
    let r = fit(&d, &v, Options::default()).unwrap();
    for f in [&r.free, &r.fixed] {
        assert!(
            (f.c1.value / p.c1 - 1.0).abs() < 1e-9,
            "{}: C1 {}",
            f.name,
            f.c1.value
        );
        assert!(
            (f.c2.value / p.c2 - 1.0).abs() < 1e-9,
            "{}: C2 {}",
            f.name,
            f.c2.value
        );
        assert!(f.qp_argmin_difference < 1e-6);
        let eta = p.understeer_gradient();
        assert!((f.understeer_gradient.value / eta - 1.0).abs() < 1e-9);
    }
    assert!((r.radius.average - 40.0).abs() < 1e-9);
}

#[test]
fn free_intercepts_absorb_sensor_offsets_that_bias_the_fixed_ones() {
    let v = case();
    let p = params(&v);
    // 0.1° steering-wheel zero error and a 0.03° slip-sensor misalignment, left turns only
    // (with both directions a constant offset largely cancels in the fixed formulation too).
    let left = [0.5, 1.5, 2.5, 3.5, 4.0];
    let d = linear_record(
        &p,
        &left,
        50,
        0.0,
        [0.1f64.to_radians(), 0.03f64.to_radians()],
        1,
    );
    let r = fit(&d, &v, Options::default()).unwrap();
    assert!((r.free.c1.value / p.c1 - 1.0).abs() < 1e-9);
    assert!((r.free.c2.value / p.c2 - 1.0).abs() < 1e-9);
    let off = r.free.steer_offset.unwrap().value;
    assert!((off - 0.1f64.to_radians()).abs() < 1e-12, "offset {off}");
    assert!(
        (r.fixed.c2.value / p.c2 - 1.0).abs() > 0.01,
        "fixed formulation is biased"
    );
}

#[test]
fn intervals_are_honest_on_noisy_replicas() {
    // 200 replicas of the linear model with white noise: the 95% intervals of C1 and C2
    // must contain the truth in 90-99% of them (binomial 95% range for 200 trials: 91-98%).
    let v = case();
    let p = params(&v);
    let (mut c1_in, mut c2_in) = (0, 0);
    for seed in 0..200 {
        let d = linear_record(&p, &AYS, 40, 0.02, [0.0, 0.0], 1000 + seed);
        let r = fit(&d, &v, Options::default()).unwrap();
        let f = &r.free;
        c1_in += (f.c1.ci95[0] <= p.c1 && p.c1 <= f.c1.ci95[1]) as usize;
        c2_in += (f.c2.ci95[0] <= p.c2 && p.c2 <= f.c2.ci95[1]) as usize;
    }
    for (n, k) in [("C1", c1_in), ("C2", c2_in)] {
        let cover = k as f64 / 200.0;
        assert!((0.90..=0.99).contains(&cover), "{n}: coverage {cover}");
    }
}

#[test]
fn narrower_ay_range_widens_the_interval() {
    let v = case();
    let p = params(&v);
    let d = linear_record(&p, &AYS, 40, 0.02, [0.0, 0.0], 5);
    let wide = fit(&d, &v, Options::default()).unwrap();
    let narrow = fit(
        &d,
        &v,
        Options {
            ay_max: 2.6,
            ..Options::default()
        },
    )
    .unwrap();
    let w = |f: &vdyn::ident::cornering::Formulation| f.c1.ci95[1] - f.c1.ci95[0];
    assert!(narrow.runs_used.len() < wide.runs_used.len());
    assert!(w(&narrow.free) > w(&wide.free));
}

fn truth(case: &str, key: &str) -> f64 {
    let t: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap();
    t["cases"][case][key].as_float().unwrap()
}

#[test]
fn bundled_data_give_the_truth_within_5_percent() {
    let w = workspace();
    for f in [
        "steady_state_circular_unloaded.mat",
        "steady_state_circular_loaded.mat",
    ] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    let r = vdyn(w.path(), &["--json", "fit", "cornering", "--all"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    for c in j["cases"].as_array().unwrap() {
        let case = c["case"].as_str().unwrap();
        let free = &c["result"]["free"];
        for (k, t) in [("c1", "c1"), ("c2", "c2")] {
            let got = free[k]["value"].as_f64().unwrap();
            let want = truth(case, t);
            assert!(
                (got / want - 1.0).abs() < 0.05,
                "{case} {k}: {got} vs {want}"
            );
        }
        let eta = free["understeer_gradient_deg_per_g"]["value"]
            .as_f64()
            .unwrap();
        let want = truth(case, "understeer_gradient_deg_per_g");
        assert!((eta - want).abs() < 0.15, "{case}: eta {eta} vs {want}");
        assert_eq!(c["verdict"], "understeer");
        assert!(free["qp_argmin_difference"].as_f64().unwrap() < 1e-6);
        for key in ["mass", "a", "b", "radius"] {
            assert!(!c["result"][key].is_null(), "{key}");
        }
        assert_eq!(free["c1"]["ci95"].as_array().unwrap().len(), 2);
    }
    let fit_file = std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap();
    let t: toml::Table = toml::from_str(&fit_file).unwrap();
    assert!(t["cornering"]["c1_n_per_rad"]["value"].as_float().is_some());
    assert_eq!(
        t["meta"]["schema_version"].as_integer(),
        Some(vdyn::io::fitfile::SCHEMA_VERSION.into())
    );
    assert_eq!(t["vehicle"]["mass_kg"].as_float(), Some(1649.5));
    assert_eq!(
        t["meta"]["inputs"]["steady_state_circular_loaded.mat"]
            .as_str()
            .unwrap()
            .len(),
        64
    );
    for f in [
        "fig_2b_radius_loaded.svg",
        "fig_2c_steer_loaded.svg",
        "fig_2e_yaw_gain_cases.svg",
    ] {
        assert!(w.path().join("results/cornering").join(f).exists(), "{f}");
    }
}

fn steady_file(w: &std::path::Path, d: &HandlingData, drop: &str) {
    let mut arrays = vec![
        vdyn::io::mat::MatArray::column("t", d.t.clone()),
        vdyn::io::mat::MatArray::column("vx", d.vx.clone()),
        vdyn::io::mat::MatArray::column("ay", d.ay.clone()),
        vdyn::io::mat::MatArray::column("r", d.r.clone()),
        vdyn::io::mat::MatArray::column("delta_s", d.delta_s.clone()),
        vdyn::io::mat::MatArray::column("beta", d.beta.clone().unwrap()),
        vdyn::io::mat::MatArray::column("run", d.run.clone().unwrap()),
    ];
    arrays.retain(|a| a.name != drop);
    write_mat(&w.join("data/steady_state_circular_loaded.mat"), &arrays);
}

fn nothing_written(w: &std::path::Path) {
    assert!(
        !w.join("fits").exists() || std::fs::read_dir(w.join("fits")).unwrap().next().is_none()
    );
    assert!(!w.join("results").exists());
}

#[test]
fn bad_input_is_a_clear_error_and_writes_nothing() {
    let v = case();
    let p = params(&v);
    let w = ideal_workspace();
    let d = linear_record(&p, &AYS, 40, 0.01, [0.0, 0.0], 3);
    steady_file(w.path(), &d, "");
    let r = vdyn(
        w.path(),
        &[
            "fit",
            "cornering",
            "--case",
            "loaded",
            "--ay-min",
            "8.5",
            "--ay-max",
            "9",
        ],
    );
    assert_input_error(&r, "no run has |a_y| within [8.5, 9]");
    nothing_written(w.path());
    let r = vdyn(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--ay-max", "1.2"],
    );
    assert_input_error(&r, "only 2 run(s)");
    nothing_written(w.path());
    let r = vdyn(w.path(), &["fit", "cornering", "--case", "heavy"]);
    assert_input_error(&r, "unknown case 'heavy'");
    nothing_written(w.path());
    // A usage error: clap's whole message, with the choice it wants.
    let r = vdyn(w.path(), &["fit", "cornering"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("<--case <CASE>|--all>"), "{}", r.stderr);
    steady_file(w.path(), &d, "beta");
    let r = vdyn(w.path(), &["fit", "cornering", "--case", "loaded"]);
    assert_input_error(&r, "required variable 'beta'");
    nothing_written(w.path());
}

#[test]
fn a_radius_that_varies_between_runs_is_warned_about() {
    let v = case();
    let p = params(&v);
    let w = ideal_workspace();
    let mut d = linear_record(&p, &AYS, 40, 0.0, [0.0, 0.0], 3);
    // Run 3 driven on a 46 m circle: its yaw velocity is 40/46 of the nominal one.
    let run = d.run.clone().unwrap();
    for (ri, r) in run.iter().zip(d.r.iter_mut()) {
        if *ri == 3.0 {
            *r *= 40.0 / 46.0;
        }
    }
    steady_file(w.path(), &d, "");
    let r = vdyn(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("warning: the corner radius varies by"),
        "{}",
        r.stdout
    );
}

#[test]
fn an_accelerometer_offset_moves_the_intercepts_by_the_gradients_times_it() {
    // The free intercepts are not the δ_s and β sensors' offsets alone: with a_y measured
    // Δ too high every run slides along the fitted lines, so δ_s/i_s = l/R + c_δ + η a_y
    // becomes c_δ − η Δ and β = b/R + c_β − K a_y becomes c_β + K Δ (K = m a/(l C2)), the
    // slopes unchanged. The report's Table 2+.1 states this beside the offsets' truth.
    let v = case();
    let p = params(&v);
    let d = linear_record(&p, &AYS, 50, 0.0, [0.0, 0.0], 1);
    let mut shifted = d.clone();
    let delta = 0.03;
    shifted.ay.iter_mut().for_each(|a| *a += delta);
    let (a, b) = (
        fit(&d, &v, Options::default()).unwrap(),
        fit(&shifted, &v, Options::default()).unwrap(),
    );
    let eta = p.understeer_gradient();
    let k = p.m * p.a / (v.wheelbase * p.c2);
    let ds = b.free.steer_offset.unwrap().value - a.free.steer_offset.unwrap().value;
    let db = b.free.beta_offset.unwrap().value - a.free.beta_offset.unwrap().value;
    // Noise-free data: exact to rounding (the radius, from V/r, does not move).
    assert!((ds / (-p.is * eta * delta) - 1.0).abs() < 1e-6, "{ds}");
    assert!((db / (k * delta) - 1.0).abs() < 1e-6, "{db}");
    assert!((b.free.c1.value / a.free.c1.value - 1.0).abs() < 1e-9);
    assert!((b.free.c2.value / a.free.c2.value - 1.0).abs() < 1e-9);
}

#[test]
fn a_case_is_closer_to_neutral_only_beyond_the_changes_interval() {
    use vdyn::study::cornering;
    let folder = bundled_folder();
    let names = ["unloaded".to_string(), "loaded".to_string()];
    let (vf, cases) = folder.cases(&names, false).unwrap();
    let studies: Vec<_> = cases
        .iter()
        .map(|c| cornering::run(&folder, &vf, c, Default::default()).unwrap())
        .collect();
    let eta = |s: &cornering::CorneringStudy| s.chosen().understeer_gradient_deg_per_g;
    // The loaded car is clearly closer to neutral: its |η| is smaller by more than the
    // change's interval, √(h₁² + h₂²).
    let ch = &cornering::changes(&studies)[0];
    let h = |s: &cornering::CorneringStudy| 0.5 * (eta(s).ci95[1] - eta(s).ci95[0]);
    let want = h(&studies[0]).hypot(h(&studies[1]));
    assert!((ch.eta_change_half_width_deg_per_g - want).abs() < 1e-12);
    assert!(eta(&studies[0]).value.abs() - eta(&studies[1]).value.abs() > want);
    assert_eq!(ch.closer_to_neutral.as_deref(), Some("loaded"));
    // A case against a repeat of itself: no difference, so neither is closer.
    let same = [studies[0].clone(), studies[0].clone()];
    let ch = &cornering::changes(&same)[0];
    assert_eq!(ch.eta_change_deg_per_g, 0.0);
    assert!(ch.eta_change_half_width_deg_per_g > 0.0);
    assert_eq!(ch.closer_to_neutral, None);
}

#[test]
fn a_long_record_draws_at_most_the_stated_number_of_raw_samples_and_a_short_one_every_tenth() {
    use vdyn::study::cornering_series::{steady_state, MAX_SAMPLE_POINTS};
    let v = case();
    let p = params(&v);
    for (per_run, thinned) in [(50, false), (20_000, true)] {
        let d = linear_record(&p, &AYS, per_run, 0.0, [0.0, 0.0], 1);
        let r = fit(&d, &v, Options::default()).unwrap();
        let in_runs = d.run.as_ref().unwrap().iter().filter(|x| **x > 0.5).count();
        for beta in [false, true] {
            let s = steady_state(&r, &d, v.steering_ratio, beta);
            let n = s.samples.x.len();
            assert_eq!(n, in_runs.div_ceil(s.stride), "{per_run} per run");
            assert!(n <= MAX_SAMPLE_POINTS, "{n} points drawn");
            assert_eq!(
                s.stride == 10,
                !thinned,
                "stride {} for {in_runs}",
                s.stride
            );
        }
    }
}
