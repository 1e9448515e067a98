//! The damped (Levenberg-Marquardt) solver against Gauss-Newton on every fit of the whole
//! study that goes through `ident::lsq` and is kept in its results (cornering, axle curves,
//! FRF rigid/relaxation/roll/roll+relaxation/delay): the same minimum, on the bundled data
//! and on tests/fixtures/other_car's records made by `vdyn synth`. One test in this binary:
//! the solver is chosen process-wide.

use crate::common;

use common::*;
use vdyn::ident::lsq::{self, Method};
use vdyn::study::Folder;

/// (path, ssr, values) of every fit result (an object with `estimates` and `ssr`).
fn fits(v: &serde_json::Value, path: &str, out: &mut Vec<(String, f64, Vec<f64>)>) {
    match v {
        serde_json::Value::Object(m) => {
            if let (Some(serde_json::Value::Array(e)), Some(ssr)) =
                (m.get("estimates"), m.get("ssr"))
            {
                let vals = e.iter().filter_map(|x| x.get("value")?.as_f64()).collect();
                out.push((path.to_string(), ssr.as_f64().unwrap_or(f64::NAN), vals));
            }
            for (k, x) in m {
                fits(x, &format!("{path}.{k}"), out);
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                fits(x, &format!("{path}[{i}]"), out);
            }
        }
        _ => {}
    }
}

fn study(folder: &Folder, m: Method) -> Vec<(String, f64, Vec<f64>)> {
    lsq::set_method(m);
    let s = vdyn::study::all::run(folder, &Default::default(), &mut |_, _| {}).unwrap();
    lsq::set_method(Method::GaussNewtonFirst);
    let mut out = Vec::new();
    fits(&serde_json::to_value(&s).unwrap(), "", &mut out);
    out
}

#[test]
fn the_damped_solver_reaches_the_gauss_newton_minimum_on_every_fit() {
    let w = tempfile::tempdir().unwrap();
    let other = w.path().join("other_car");
    std::fs::create_dir_all(&other).unwrap();
    for f in std::fs::read_dir(vehicle_fixture("other_car")).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, other.join(f.file_name().unwrap())).unwrap();
    }
    vdyn::synth::generate(&other, &other, vdyn::synth::DEFAULT_SEED).unwrap();
    for folder in [
        bundled_folder(),
        Folder {
            fits_dir: other.join("fits"),
            data_dir: other.clone(),
        },
    ] {
        let gn = study(&folder, Method::GaussNewtonFirst);
        let lm = study(&folder, Method::Damped);
        assert_eq!(gn.len(), lm.len());
        // 14 fits per case: cornering (2), axle curves (6), FRF (6).
        assert!(gn.len() >= 28, "{} fits", gn.len());
        // The same minimum: the damped solver's weighted residual is never above
        // Gauss-Newton's by more than 1e-9 of it (both stop far below: Gauss-Newton on a
        // norm change of 1e-12, the damped step on a cost change of 1e-14), and where the
        // two agree to 1e-9 the parameters agree to 1e-4 (the loosest are magnitudes the
        // data barely determine, K_φ of a roll model, at 4e-5). Where it lies lower it
        // found a better minimum (the bundled cases' roll models: 1.9% and 0.06% lower).
        let (mut worst_ssr, mut worst_p, mut lower) = (0.0_f64, 0.0_f64, 0);
        for ((p, s_gn, v_gn), (_, s_lm, v_lm)) in gn.iter().zip(&lm) {
            let ds = (s_lm - s_gn) / s_gn.abs().max(1e-300);
            assert!(ds <= 1e-9, "{p}: ssr {s_gn:.6e} → {s_lm:.6e}");
            if ds < -1e-9 {
                lower += 1;
                continue;
            }
            worst_ssr = worst_ssr.max(ds.abs());
            for (a, b) in v_gn.iter().zip(v_lm) {
                let d = (a - b).abs() / a.abs().max(b.abs()).max(1e-12);
                assert!(d < 1e-4, "{p}: {v_gn:?} vs {v_lm:?}");
                worst_p = worst_p.max(d);
            }
        }
        eprintln!(
            "{} fits: {lower} with a lower minimum, the others within {worst_ssr:.1e} (ssr) and {worst_p:.1e} (parameters)",
            gn.len()
        );
    }
}
