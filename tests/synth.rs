//! The virtual proving ground: its integrator, its agreement with the linear model where the
//! linear model holds, and that the bundled data behave as real data should.

use crate::common;

use common::*;
use vdyn::io::handling::{self, FileKind};
use vdyn::io::mat;
use vdyn::signal::{iso8608, Welch};
use vdyn::synth::{self, manoeuvres, vehicles};

fn truth() -> toml::Value {
    toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap()
}

#[test]
fn integration_step_is_converged() {
    // A J-turn with 2 ms steps against 1 ms steps: the differences stay below 1% of the
    // sensor noise (0.05 m/s², 0.002 rad/s). The steering ramp's kinks limit the order.
    for v in vehicles(&data_dir()).unwrap() {
        let level = synth::jturn_level(&v);
        let a = manoeuvres::jturn(&v, level, manoeuvres::SUBSTEPS);
        let b = manoeuvres::jturn(&v, level, 2 * manoeuvres::SUBSTEPS);
        let dmax = |x: &[f64], y: &[f64]| {
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        assert!(dmax(&a.ay, &b.ay) < 5e-4, "ay {}", dmax(&a.ay, &b.ay));
        assert!(dmax(&a.r, &b.r) < 2e-5, "r {}", dmax(&a.r, &b.r));
    }
}

#[test]
fn low_ay_steady_state_agrees_with_the_linear_model() {
    for v in vehicles(&data_dir()).unwrap() {
        let p = v.linear_params();
        let ss = manoeuvres::steady_state(&v, manoeuvres::SUBSTEPS);
        // The bundled cars drive the whole standard programme.
        assert!(ss.limits.is_empty(), "{:?}", ss.limits);
        let tr = ss.trace;
        let mut checked = 0;
        for k in 1..=14 {
            let idx: Vec<usize> = (0..tr.t.len()).filter(|&i| tr.run[i] == k as f64).collect();
            let mean = |x: &[f64]| idx.iter().map(|&i| x[i]).sum::<f64>() / idx.len() as f64;
            let ay = mean(&tr.ay);
            if ay.abs() > 1.05 {
                continue;
            }
            let radius = mean(&tr.vx) / mean(&tr.r);
            let ds = mean(&tr.delta_s);
            let beta = mean(&tr.beta);
            let ds_lin = p.steer_ss(radius, ay);
            let beta_lin = p.beta_ss(radius, ay);
            assert!(
                (ds / ds_lin - 1.0).abs() < 0.02,
                "{} run {k}: {ds} vs {ds_lin}",
                v.case
            );
            assert!(
                (beta / beta_lin - 1.0).abs() < 0.02,
                "{} run {k}: {beta} vs {beta_lin}",
                v.case
            );
            checked += 1;
        }
        assert_eq!(checked, 2, "the runs at 0.5 and 1 m/s²");
    }
}

#[test]
fn steady_state_file_has_a_real_nonlinear_range() {
    for case in ["unloaded", "loaded"] {
        let d = handling::load(
            &data_dir().join(format!("steady_state_circular_{case}.mat")),
            FileKind::SteadyState,
            &Default::default(),
        )
        .unwrap();
        let run = d.run.as_ref().unwrap();
        let k = run.iter().fold(0.0f64, |m, v| m.max(*v)) as usize;
        assert!((10..=14).contains(&k));
        let mut pts = Vec::new();
        for j in 1..=k {
            let idx: Vec<usize> = (0..d.len()).filter(|&i| run[i] == j as f64).collect();
            let mean = |x: &[f64]| idx.iter().map(|&i| x[i]).sum::<f64>() / idx.len() as f64;
            let ay = mean(&d.ay);
            // Signed: a right turn mirrors a left one.
            pts.push((ay.abs(), mean(&d.delta_s) * ay.signum()));
        }
        let lin: Vec<&(f64, f64)> = pts.iter().filter(|p| p.0 <= 4.0).collect();
        let fit = vdyn::signal::line_fit(
            &lin.iter().map(|p| p.0).collect::<Vec<_>>(),
            &lin.iter().map(|p| p.1).collect::<Vec<_>>(),
        )
        .unwrap();
        let top = pts.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
        assert!(
            top.0 > 7.5 && pts.iter().any(|p| p.0 < 0.7),
            "ay range 0.5 .. 8"
        );
        let pred = fit.intercept + fit.slope * top.0;
        assert!(
            top.1 / pred - 1.0 > 0.10,
            "{case}: {} vs linear {pred}",
            top.1
        );
    }
}

#[test]
fn pseudo_random_test_is_coherent_and_mostly_linear() {
    for case in ["unloaded", "loaded"] {
        let d = handling::load(
            &data_dir().join(format!("pseudo_random_{case}.mat")),
            FileKind::Dynamic,
            &Default::default(),
        )
        .unwrap();
        assert!(d.duration() >= 120.0);
        let w = Welch::new(d.fs, 1024);
        for (name, y) in [("ay", &d.ay), ("r", &d.r)] {
            let e = w.h1(&d.delta_s, y, "pr").unwrap();
            for (f, c) in e.f.iter().zip(&e.coherence) {
                if (0.2..=2.0).contains(f) {
                    assert!(*c > 0.9, "{case} {name}: coherence {c} at {f} Hz");
                }
            }
        }
        let above = d.ay.iter().filter(|a| a.abs() > 4.0).count() as f64 / d.len() as f64;
        assert!(above < 0.01, "{case}: {above} of samples above 4 m/s²");
        let mean_v = vdyn::signal::mean(&d.vx);
        assert!((mean_v * 3.6 - 100.0).abs() < 0.5);
    }
}

#[test]
fn jturn_holds_100_kmh_and_lane_change_passes_the_gates() {
    for v in vehicles(&data_dir()).unwrap() {
        let tr = manoeuvres::jturn(&v, synth::jturn_level(&v), manoeuvres::SUBSTEPS);
        for u in &tr.vx {
            assert!(
                (u * 3.6 - 100.0).abs() < 1.0,
                "{}: {} km/h",
                v.case,
                u * 3.6
            );
        }
        let ay_end = tr.ay.last().unwrap();
        assert!(
            (4.0..=6.0).contains(ay_end),
            "{}: J-turn level {ay_end}",
            v.case
        );
        let lc = manoeuvres::lane_change(&v, synth::LANE_CHANGE_ENTRY, manoeuvres::SUBSTEPS);
        let viol = manoeuvres::lane_change_violation(&lc, &manoeuvres::course(v.body.width));
        assert!(viol <= 0.0, "{}: {viol} m outside a lane", v.case);
        assert!(
            lc.vx.first().unwrap() > lc.vx.last().unwrap(),
            "speed falls"
        );
    }
}

#[test]
fn road_psd_puts_it_in_the_stated_class() {
    let c = mat::read(&data_dir().join("mroad.mat")).unwrap();
    let m = c.get("mroad").unwrap();
    assert_eq!(m.shape().1, 3);
    assert!(m.col(0)[m.shape().0 - 1] >= 520.0);
    let t = truth();
    let class = t["road"]["class"].as_str().unwrap().chars().next().unwrap();
    for j in 1..3 {
        let (f, p) = Welch::new(20.0, 2048).psd(m.col(j), "mroad").unwrap();
        let cl = iso8608::estimate(&f, &p, 0.02, 2.83, 2.0).unwrap();
        assert_eq!(cl.class, class, "track {j}: Gd {}", cl.gd_n0);
    }
}

#[test]
fn synth_regenerates_the_committed_files() {
    let w = workspace();
    std::fs::copy(
        data_dir().join("reference_vehicle.toml"),
        w.path().join("data/reference_vehicle.toml"),
    )
    .unwrap();
    let r = vdyn(w.path(), &["synth", "--out", "gen"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut n = 0;
    for e in std::fs::read_dir(w.path().join("gen")).unwrap() {
        let e = e.unwrap();
        let name = e.file_name();
        let committed = std::fs::read(data_dir().join(&name)).unwrap();
        let fresh = std::fs::read(e.path()).unwrap();
        assert!(
            committed == fresh,
            "{name:?} differs from the committed file: run `vdyn synth`"
        );
        n += 1;
    }
    assert_eq!(n, 10);
}
