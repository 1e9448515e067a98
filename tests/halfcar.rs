//! The half-car ride model and road analysis (exercise part 1) against hand calculations,
//! finer steps and the wheelbase-filtering prediction.

use crate::common;

use common::*;
use vdyn::io::road;
use vdyn::model::halfcar::drive::{self as ride, StepTest};
use vdyn::model::halfcar::modes::wheelbase_filter;
use vdyn::model::halfcar::{out, HalfCar};
use vdyn::signal::road as sroad;

fn car(pre: bool) -> HalfCar {
    HalfCar::new(
        vdyn::io::config::load_halfcar(&data_dir().join("halfcar.toml")).unwrap(),
        pre,
    )
}

#[test]
fn flat_road_settles_to_the_hand_calculation_and_preload_holds_still() {
    let c = car(false);
    let s = c.statics();
    let tr = ride::flat(&c, 15.0, 1e-3);
    let last = |o: usize| *tr.ch(o).last().unwrap();
    for (o, want) in [
        (out::DEF_S1, s.spring_deflection_front),
        (out::DEF_S2, s.spring_deflection_rear),
        (out::DEF_T1, s.tyre_deflection_front),
        (out::DEF_T2, s.tyre_deflection_rear),
        (out::Z_CG, s.z_cg),
        (out::PITCH, s.pitch),
    ] {
        assert!(
            (last(o) / want - 1.0).abs() < 1e-3,
            "output {o}: {} vs {want}",
            last(o)
        );
    }
    // Hand calculation: spring deflection = sprung corner weight / stiffness.
    assert!((s.spring_deflection_front - 320.0 * 9.81 / 24000.0).abs() < 1e-12);
    assert!((s.tyre_deflection_rear - 240.0 * 9.81 / 200000.0).abs() < 1e-12);
    let tp = ride::flat(&car(true), 15.0, 1e-3);
    for o in [
        out::ACC_CG,
        out::ACC_PITCH,
        out::ACC_U1,
        out::ACC_U2,
        out::ACC_S1,
        out::ACC_S2,
    ] {
        let m = tp.ch(o).iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(m < 1e-9, "output {o}: {m}");
    }
}

fn step_test() -> StepTest {
    StepTest {
        height: 0.1,
        at: 20.0,
        speed: 10.0,
        duration: 4.5,
        dt: 1e-3,
    }
}

#[test]
fn step_reaches_the_front_tyre_first_and_converges_in_the_step() {
    let c = car(true);
    let s = step_test();
    let (tr, lift) = ride::step(&c, &s, true, 10);
    let jump = |o: usize| {
        let f = tr.ch(o);
        (1..f.len())
            .find(|&k| (f[k] - f[k - 1]).abs() > 5000.0)
            .map(|k| tr.t[k])
            .unwrap()
    };
    assert!((jump(out::FT1) * s.speed - 20.0).abs() < 1e-6);
    assert!((jump(out::FT2) * s.speed - (20.0 + 2.6)).abs() < 1e-6);
    assert!(
        !lift.is_empty(),
        "a 0.1 m step at 10 m/s throws the wheels off the road"
    );
    assert!(tr.ch(out::FT1).iter().all(|f| *f >= 0.0));
    // Against a run with a step 4× finer: peak tyre forces within 1%.
    let (fine, _) = ride::step(&c, &s, true, 40);
    for o in [out::FT1, out::FT2] {
        let p = tr.ch(o).iter().fold(0.0f64, |m, v| m.max(*v));
        let pf = fine.ch(o).iter().fold(0.0f64, |m, v| m.max(*v));
        let dmax = tr
            .ch(o)
            .iter()
            .zip(fine.ch(o))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(dmax < 0.01 * pf, "output {o}: {dmax} vs peak {pf}");
        assert!((p / pf - 1.0).abs() < 0.01);
    }
    // The linear model pulls the road instead of lifting off.
    let (lin, none) = ride::step(&c, &s, false, 1);
    assert!(none.is_empty());
    assert!(lin.ch(out::FT1).iter().any(|f| *f < 0.0));
}

#[test]
fn notches_of_the_cg_acceleration_psd_lie_at_the_wheelbase_filter_frequencies() {
    let c = car(true);
    let r = road::load(&data_dir().join("mroad.mat")).unwrap();
    let v = 80.0 / 3.6;
    let s = vdyn::study::ride::ride(&c.p, &r, "mroad", vdyn::study::ride::RideOptions::default())
        .unwrap();
    let (f, ps) = (s.psd_f, s.psd);
    let df = f[1];
    let (heave, pitch) = wheelbase_filter(v, 2.6, 25.0);
    let notch = |p: &[f64], f0: f64| {
        // Deepest local minimum within ±1.2 Hz of the prediction.
        let lo = ((f0 - 1.2) / df).floor() as usize;
        let hi = ((f0 + 1.2) / df).ceil() as usize;
        (lo..=hi)
            .min_by(|a, b| p[*a].total_cmp(&p[*b]))
            .map(|k| f[k])
            .unwrap()
    };
    // Heave input cancels in the CG (bounce) acceleration, pitch input in the pitch
    // acceleration; the bin spacing is 0.244 Hz (4096 points at 1 kHz).
    for h in &heave {
        let got = notch(&ps[0], *h);
        assert!(
            (got - h).abs() <= 1.01 * df,
            "heave notch {h:.2} Hz found at {got:.2}"
        );
    }
    for q in &pitch {
        let got = notch(&ps[1], *q);
        assert!(
            (got - q).abs() <= 1.01 * df,
            "pitch notch {q:.2} Hz found at {got:.2}"
        );
    }
}

#[test]
fn params_command_gives_the_exercise_numbers_exactly() {
    let w = workspace();
    let r = vdyn(w.path(), &["--json", "halfcar", "params"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["m_s"].as_f64(), Some(520.0));
    assert!((j["a"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!((j["b"].as_f64().unwrap() - 1.6).abs() < 1e-12);
    assert!((j["tyre_preload_front"].as_f64().unwrap() - 365.0 * 9.81).abs() < 1e-9);
}

#[test]
fn road_analysis_classifies_generated_roads_a_to_e() {
    for (i, c) in ['A', 'B', 'C', 'D', 'E'].iter().enumerate() {
        let mut rng = vdyn::synth::rng::Rng::new(40 + i as u64);
        let (z, _) = vdyn::synth::road::generate(
            vdyn::signal::iso8608::class_mean(i),
            2.0,
            12000,
            0.05,
            &mut rng,
        );
        let a = sroad::analyse("left", &z, 0.05).unwrap();
        assert_eq!(a.class, *c, "Gd {}", a.gd_n0);
        assert!(
            (a.slope.slope + 2.0).abs() < 0.15,
            "slope {}",
            a.slope.slope
        );
    }
}

#[test]
fn road_and_ride_commands_write_figures_and_refuse_bad_input() {
    let w = workspace();
    std::fs::copy(
        data_dir().join("mroad.mat"),
        w.path().join("data/mroad.mat"),
    )
    .unwrap();
    let r = vdyn(w.path(), &["--json", "road", "psd"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["tracks"][0]["class"], "B");
    assert!(j["tracks"][0]["iri"].as_f64().unwrap() > 0.5);
    let r = vdyn(w.path(), &["--json", "--png", "halfcar", "road"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["samples"], 22501);
    assert_eq!(j["table"].as_array().unwrap().len(), 8);
    assert!(w.path().join("results/halfcar/fig_1g_ride.png").exists());
    for f in [
        "fig_1f_road_psd.svg",
        "fig_1g_ride.svg",
        "fig_1h_spectra.svg",
    ] {
        assert!(w.path().join("results/halfcar").join(f).exists(), "{f}");
    }
    assert_input_error(
        &vdyn(w.path(), &["halfcar", "road", "--length", "900"]),
        "less than the 900 m",
    );
    assert_input_error(
        &vdyn(w.path(), &["halfcar", "step", "--speed", "0"]),
        "--speed",
    );
    write_mat(
        &w.path().join("bad.mat"),
        &[vdyn::io::mat::MatArray::column("mroad", vec![0.0; 100])],
    );
    assert_input_error(&vdyn(w.path(), &["road", "psd", "bad.mat"]), "not N×3");
}

#[test]
fn damper_search_ride_equals_the_full_ride_and_its_weighting() {
    // The damper search's ride (three outputs, road interpolated once, the Wk filter streamed)
    // against the general path: the 16-output `road_ride`, `iso2631::weighted_rms` and the
    // RMS of the dynamic tyre load. The same recursion in another order of evaluation:
    // agreement to 1e-12 relative (rounding only).
    use vdyn::ident::damper::DamperRide;
    use vdyn::signal::{iso2631, stats};
    let c = car(true);
    let r = road::load(&data_dir().join("mroad.mat")).unwrap();
    let (speed, length, dt) = (80.0 / 3.6, 300.0, 2e-3);
    let track = ride::Track {
        x: &r.x,
        z: &r.left,
        speed,
        length,
        dt,
    };
    let ride = DamperRide::new(&c, &track).unwrap();
    for d in [(900.0, 700.0), (2500.0, 3100.0)] {
        let p = ride.point(&c, d);
        let mut c2 = c.clone();
        c2.p.damper_front = d.0;
        c2.p.damper_rear = d.1;
        let tr = ride::road_ride(&c2, &track, "road").unwrap();
        let st = c2.statics();
        let dyn_rms = |o: usize, s: f64| {
            let v: Vec<f64> = tr.ch(o).iter().map(|f| f - s).collect();
            stats(&v).rms / s
        };
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        assert!(close(
            p.comfort_aw,
            iso2631::weighted_rms(tr.ch(out::ACC_CG), dt)
        ));
        assert!(close(
            p.tyre_load_front,
            dyn_rms(out::FT1, st.tyre_preload_front)
        ));
        assert!(close(
            p.tyre_load_rear,
            dyn_rms(out::FT2, st.tyre_preload_rear)
        ));
    }
}

#[test]
fn damper_optimum_is_a_minimum_and_says_whether_the_tyre_load_limit_stops_it() {
    // The report's sentence on the optimum is chosen by whether the tyre-load limit binds
    // (largest tyre-load RMS ≥ 98% of the limit) or comfort itself is smallest there. Both
    // claims are checked here against the forward model.
    use vdyn::ident::damper::{optimise_dampers, DamperRide};
    let c = car(true);
    let r = road::load(&data_dir().join("mroad.mat")).unwrap();
    let track = ride::Track {
        x: &r.x,
        z: &r.left,
        speed: 80.0 / 3.6,
        length: 300.0,
        dt: 2e-3,
    };
    let ride = DamperRide::new(&c, &track).unwrap();
    let worst = |p: &vdyn::ident::damper::DamperPoint| p.tyre_load_front.max(p.tyre_load_rear);
    // A generous limit: the optimum is interior, and a_w rises when both dampers are made
    // 20% softer or 25% firmer.
    let o = optimise_dampers(&c, &track, 0.4).unwrap();
    assert!(worst(&o.best) < 0.98 * 0.4, "{:?}", o.best);
    for s in [0.8, 1.25] {
        let p = ride.point(&c, (o.best.damper_front * s, o.best.damper_rear * s));
        assert!(
            p.comfort_aw > o.best.comfort_aw,
            "×{s}: {p:?} vs {:?}",
            o.best
        );
    }
    // A tight limit, below what the free optimum gives: the optimum sits on it (the
    // quadratic penalty allows a few per cent either side).
    let tight = 0.9 * worst(&o.best);
    let t = optimise_dampers(&c, &track, tight).unwrap();
    assert!((worst(&t.best) / tight - 1.0).abs() < 0.02, "{:?}", t.best);
    // Its a_w is no better than the free optimum's, to the Nelder-Mead tolerance (1e-4 on
    // the spread of the simplex's costs; the valley is flat along the rear damper).
    assert!(t.best.comfort_aw >= o.best.comfort_aw - 2e-4);
}

#[test]
fn road_psd_states_the_waviness_rule_of_the_report() {
    let w = workspace();
    std::fs::copy(
        data_dir().join("mroad.mat"),
        w.path().join("data/mroad.mat"),
    )
    .unwrap();
    let r = vdyn(w.path(), &["road", "psd"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The rule, worded once, as the report's paragraph 1f states it.
    let rule = vdyn::study::verdict::Waviness::rule();
    assert!(
        r.stdout.contains(&rule) && rule.contains("±0.1"),
        "{}",
        r.stdout
    );
    let j: serde_json::Value =
        serde_json::from_str(&vdyn(w.path(), &["--json", "road", "psd"]).stdout).unwrap();
    for (t, v) in j["tracks"]
        .as_array()
        .unwrap()
        .iter()
        .zip(j["minus_two_slope"].as_array().unwrap())
    {
        let (s, h) = (
            t["slope"]["slope"].as_f64().unwrap(),
            t["slope"]["slope_ci95"].as_f64().unwrap(),
        );
        // Independent of the verdict's code: −2 inside s ± h, else inside s ± 0.1.
        let want = if (s + 2.0).abs() <= h {
            "within_interval"
        } else if (s + 2.0).abs() <= 0.1 {
            "within_tolerance"
        } else {
            "departs"
        };
        assert_eq!(v, want, "{s} ± {h}");
    }
    // A slope of −1.946 ± 0.038 excludes −2 from its interval: the CLI says so.
    use vdyn::study::verdict::Waviness;
    let w = Waviness::of(-1.946, 0.038);
    assert_eq!(w, Waviness::WithinTolerance);
    assert!(w
        .phrase()
        .contains("outside its 95% interval but within the ±0.1 tolerance"));
}
