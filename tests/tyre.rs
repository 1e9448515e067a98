//! `vdyn tyre` and `vdyn fit tyre`: the commands, and the brush fit recovering known
//! parameters and giving sensible ones on a Magic-Formula curve.

use crate::common;

use common::*;
use vdyn::ident::tyre::{fit, Sweep, TyrePoint};
use vdyn::ident::warning::FitWarning;
use vdyn::model::brush::{exercise_params, forces};

fn brush_points(cp: f64, mu: f64) -> Vec<TyrePoint> {
    let p = vdyn::io::config::BrushParams {
        c_p: cp,
        mu,
        ..exercise_params()
    };
    let mut v = Vec::new();
    for fz in [2000.0, 4000.0, 6000.0] {
        for i in -20..=20 {
            let a = (i as f64 * 0.75f64).to_radians();
            let f = forces(0.0, a, fz, &p).unwrap();
            v.push(TyrePoint {
                sweep: Sweep::Lateral,
                slip: a,
                force: f.fy,
                fz,
                mz: None,
            });
            let k = i as f64 * 0.02;
            let f = forces(k, 0.0, fz, &p).unwrap();
            v.push(TyrePoint {
                sweep: Sweep::Longitudinal,
                slip: k,
                force: f.fx,
                fz,
                mz: None,
            });
        }
    }
    v
}

#[test]
fn brush_fit_recovers_brush_generated_parameters() {
    let r = fit(brush_points(7.3e6, 0.95), exercise_params(), false, "test").unwrap();
    assert!(
        (r.params.c_p / 7.3e6 - 1.0).abs() < 1e-6,
        "c_p {}",
        r.params.c_p
    );
    assert!(
        (r.params.mu / 0.95 - 1.0).abs() < 1e-6,
        "mu {}",
        r.params.mu
    );
}

#[test]
fn contact_scale_without_moment_is_flagged_non_identifiable() {
    let r = fit(brush_points(7.3e6, 0.95), exercise_params(), true, "test").unwrap();
    let w = &r.fit.warnings;
    assert!(
        w.iter().any(|w| matches!(
            w,
            FitWarning::RankDeficient { .. } | FitWarning::IllConditioned { .. }
        )),
        "{w:?}"
    );
}

#[test]
fn brush_fit_on_a_magic_formula_curve_is_sensible() {
    // The proving ground's tyre: its cornering stiffness at 4000 N and its peak friction.
    let vs = vdyn::synth::vehicles(&data_dir()).unwrap();
    let t = vs[0].tyre;
    let w = workspace();
    let mut csv = String::from("slip,force,fz\n");
    for fz in [3000.0, 4000.0, 5000.0] {
        for i in -24..=24 {
            let a = (i as f64 * 0.5f64).to_radians();
            csv.push_str(&format!("{a},{},{fz}\n", t.force(a, fz, t.front_scale)));
        }
    }
    std::fs::write(w.path().join("mf.csv"), csv).unwrap();
    let r = vdyn(
        w.path(),
        &[
            "--json",
            "fit",
            "tyre",
            "--model",
            "brush",
            "--lateral",
            "mf.csv",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let mu = j["fit"]["params"]["mu"].as_f64().unwrap();
    // The MF peak friction at these loads is mu0 (1 - 0.1 (Fz - fz0)/fz0) = 0.975 .. 1.025;
    // the brush reaches μ only in full sliding, so its μ lies near the MF peak.
    assert!((0.85..1.15).contains(&mu), "mu {mu}");
    let cp = j["fit"]["params"]["c_p"].as_f64().unwrap();
    let p = vdyn::io::config::BrushParams {
        c_p: cp,
        mu,
        ..exercise_params()
    };
    let c_brush = vdyn::model::brush::slip_stiffness(4000.0, &p);
    let c_mf = t.cornering_stiffness(4000.0, t.front_scale);
    // The brush's parabolic curve cannot follow the MF's long linear part and sharp peak
    // (E = -2): least squares over ±12° trades initial slope for the knee, so the slip
    // stiffness lands within about a third of the MF's, not closer.
    assert!(
        (c_brush / c_mf - 1.0).abs() < 0.35,
        "C {c_brush} vs MF {c_mf}"
    );
    assert!(j["fit"]["r2_force"].as_f64().unwrap() > 0.98);
    let f: toml::Table =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/tyre.toml")).unwrap()).unwrap();
    assert!(f["brush"]["params"]["c_p"].as_float().is_some());
}

#[test]
fn tyre_commands_work_and_refuse_bad_input() {
    let w = workspace();
    let r = vdyn(
        w.path(),
        &[
            "--json",
            "tyre",
            "brush",
            "--kappa=-1",
            "--alpha",
            "0",
            "--fz",
            "4000",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert!((j["fx"].as_f64().unwrap() + 4800.0).abs() < 1e-9);
    let r = vdyn(
        w.path(),
        &[
            "tyre",
            "brush",
            "--kappa=-1:0.01:1",
            "--alpha",
            "0,5",
            "--csv",
        ],
    );
    assert_eq!(r.code, 0);
    assert_eq!(r.stdout.lines().count(), 1 + 201 * 2);
    assert_input_error(&vdyn(w.path(), &["tyre", "brush", "--fz=-5"]), "negative");
    assert_input_error(
        &vdyn(w.path(), &["tyre", "brush", "--kappa", "x"]),
        "--kappa",
    );
    assert_input_error(
        &vdyn(w.path(), &["tyre", "brush", "--alpha", "1:0:5"]),
        "empty",
    );
    assert_input_error(
        &vdyn(w.path(), &["tyre", "brush", "--alpha", "120"]),
        "beyond ±90°",
    );
    let r = vdyn(w.path(), &["--png", "tyre", "plots"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for f in [
        "fig_3a_contact_length",
        "fig_3c_fx_kappa",
        "fig_3c_fy_alpha",
        "fig_3c_mz_alpha",
        "fig_3d_fx_kappa",
        "fig_3d_fy_kappa",
        "fig_3d_mz_kappa",
        "fig_3d_friction_circle",
    ] {
        for ext in ["svg", "png"] {
            assert!(
                w.path()
                    .join("results/tyre")
                    .join(format!("{f}.{ext}"))
                    .exists(),
                "{f}.{ext}"
            );
        }
    }
    let r = vdyn(w.path(), &["tyre", "contact-length"]);
    assert!(
        r.stdout.contains("60.160"),
        "a(4000 N) = 60.16 mm: {}",
        r.stdout
    );
    std::fs::write(w.path().join("bad.csv"), "slip,force\n0,1\n").unwrap();
    assert_input_error(
        &vdyn(w.path(), &["fit", "tyre", "--lateral", "bad.csv"]),
        "lacks slip, force or fz",
    );
}
