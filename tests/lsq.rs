//! The damped (Levenberg-Marquardt) solver against Gauss-Newton on every least-squares fit
//! vdyn has, on the bundled data and on tests/fixtures/other_car's records made by `vdyn
//! synth`: the same minimum, or a lower one. One test in this binary: the solver is chosen
//! process-wide.
//!
//! The fits, all through `ident::lsq`:
//! - the whole study's (`study::all::run`): cornering (C1, C2 and the intercept
//!   formulations), axle curves, the FRF fits (rigid, relaxation, roll, roll + relaxation,
//!   rigid + delay, relaxation + delay, their half-band refits and the delay's profile), the
//!   time-domain output-error fits of Izz, k (J-turn, lane change, random steer);
//! - the time-domain fit with C1, C2 free too (`vdyn fit timedomain --stiffness`) on each
//!   case's random-steer record;
//! - the brush tyre fits (`vdyn fit tyre`): each folder's brush.toml as the start, fitted to
//!   its proving ground's Magic-Formula tyre (a model-form misfit: c_p, μ) and to a noisy
//!   brush curve with aligning moments (c_p, μ and the contact scale).
//!
//! The damper optimisation (`ident::damper`) is not least squares: Nelder-Mead on a comfort
//! cost, outside this comparison.

use crate::common;

use common::*;
use vdyn::ident::lsq::{self, Method};
use vdyn::ident::tyre::{Sweep, TyrePoint};
use vdyn::study::timedomain::{self, Record};
use vdyn::study::{Folder, Test};

/// (path, cost, values) of a fit.
/// A fit: where it is, its cost, its estimates and their standard errors (NaN where not given).
type Fit = (String, f64, Vec<f64>, Vec<f64>);

/// Every fit result of a serialised study: an object with `estimates` and `ssr`, or (the
/// time-domain fits) `residual_variance_ratio`, ssr over the same degrees of freedom for both solvers.
fn fits(v: &serde_json::Value, path: &str, out: &mut Vec<Fit>) {
    match v {
        serde_json::Value::Object(m) => {
            let cost = m.get("ssr").or_else(|| m.get("residual_variance_ratio"));
            if let (Some(serde_json::Value::Array(e)), Some(c)) = (m.get("estimates"), cost) {
                let vals = e.iter().filter_map(|x| x.get("value")?.as_f64()).collect();
                let se = e
                    .iter()
                    .map(|x| {
                        x.get("std_err")
                            .and_then(|v| v.as_f64())
                            .unwrap_or(f64::NAN)
                    })
                    .collect();
                out.push((path.to_string(), c.as_f64().unwrap_or(f64::NAN), vals, se));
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

/// Tyre points: the proving ground's Magic-Formula lateral curves at three loads, and brush
/// curves (lateral with Mz, longitudinal) of brush.toml with c_p, μ and the contact scale
/// moved, with ±1% deterministic scatter on every force and moment.
fn tyre_curves(folder: &Folder) -> [(Vec<TyrePoint>, bool); 2] {
    let t = vdyn::synth::vehicles(&folder.data_dir).unwrap()[0].tyre;
    let base = folder.brush().unwrap();
    let moved = vdyn::io::config::BrushParams {
        c_p: 1.2 * base.c_p,
        mu: 0.9 * base.mu,
        contact_scale: 1.1 * base.contact_scale,
        ..base
    };
    let (mut mf, mut brush) = (Vec::new(), Vec::new());
    let mut k = 0u32;
    let mut scatter = || {
        k += 1;
        1.0 + 0.01 * (f64::from(k) * 2.399_963).sin()
    };
    for fz in [0.75 * t.fz0, t.fz0, 1.25 * t.fz0] {
        for i in -24..=24 {
            let a = (f64::from(i) * 0.5).to_radians();
            mf.push(TyrePoint {
                sweep: Sweep::Lateral,
                slip: a,
                force: t.force(a, fz, t.front_scale),
                fz,
                mz: None,
            });
            let f = vdyn::model::brush::forces(0.0, a, fz, &moved).unwrap();
            brush.push(TyrePoint {
                sweep: Sweep::Lateral,
                slip: a,
                force: f.fy * scatter(),
                fz,
                mz: Some(f.mz * scatter()),
            });
            let kappa = f64::from(i) * 0.01;
            let f = vdyn::model::brush::forces(kappa, 0.0, fz, &moved).unwrap();
            brush.push(TyrePoint {
                sweep: Sweep::Longitudinal,
                slip: kappa,
                force: f.fx * scatter(),
                fz,
                mz: None,
            });
        }
    }
    [(mf, false), (brush, true)]
}

/// Every fit of `folder` with solver `m`.
fn all_fits(folder: &Folder, m: Method) -> Vec<Fit> {
    lsq::set_method(m);
    let s = vdyn::study::all::run(folder, &Default::default(), &mut |_, _| {}).unwrap();
    let mut out = Vec::new();
    fits(&serde_json::to_value(&s).unwrap(), "", &mut out);
    let (vf, _) = folder.cases(&[], true).unwrap();
    for c in &s.cases {
        let case = &c.cornering.case;
        let pr = folder.load(&vf, Test::PseudoRandom, case).unwrap();
        let td = timedomain::fit(&c.models, &Record::pseudo_random(&pr), true).unwrap();
        let v = td.estimates.iter().map(|e| e.value).collect();
        let se = td.estimates.iter().map(|e| e.std_err).collect();
        out.push((
            format!("{case} timedomain C1, C2 free"),
            td.residual_variance_ratio,
            v,
            se,
        ));
    }
    let base = folder.brush().unwrap();
    for (i, (points, scale)) in tyre_curves(folder).into_iter().enumerate() {
        let r = vdyn::ident::tyre::fit(points, base, scale, "tyre curve").unwrap();
        let se = r.fit.estimates.iter().map(|e| e.std_err).collect();
        out.push((format!("tyre curve {i}"), r.fit.ssr, r.fit.values(), se));
    }
    lsq::set_method(Method::GaussNewtonFirst);
    out
}

#[test]
fn the_damped_solver_reaches_the_gauss_newton_minimum_on_every_fit() {
    for (folder, n_cases) in [(bundled_folder(), 2), (generated_folder("other_car"), 3)] {
        let gn = all_fits(&folder, Method::GaussNewtonFirst);
        let lm = all_fits(&folder, Method::Damped);
        assert_eq!(gn.len(), lm.len());
        // Per case: cornering (2), axle curves (6), FRF (6), time domain (3 + 1); the two
        // tyre fits per folder.
        let kinds = |s: &str| gn.iter().filter(|(p, ..)| p.contains(s)).count();
        assert!(gn.len() >= 18 * n_cases + 2, "{} fits", gn.len());
        assert_eq!(kinds("timedomain"), 4 * n_cases);
        assert_eq!(kinds("tyre curve"), 2);
        // The same minimum: the damped solver's weighted residual is never above
        // Gauss-Newton's by more than 1e-9 of it (both stop far below: Gauss-Newton on a
        // norm change of 1e-12, the damped step on a cost change of 1e-14), and where the
        // two agree to 1e-9 the parameters agree to 1e-4 of the larger (the loosest are
        // magnitudes the data barely determine, K_φ of a roll model, at 4e-5). Where it
        // lies lower it found a better minimum (the bundled cases' roll models: 1.9% and
        // 0.06% lower). Where it ends above by less than 1e-4 of the cost, it stopped in a
        // valley the data leave flat ("no downhill step left at the largest damping", a
        // central-difference gradient at the level of rounding): there every parameter is
        // within a tenth of its standard error of Gauss-Newton's, so the two are the same
        // estimate (the other car's cargo J-turn: k of the relaxation model 3.4% apart).
        for ((p, s_gn, v_gn, se), (_, s_lm, v_lm, _)) in gn.iter().zip(&lm) {
            assert!(s_gn.is_finite() && s_lm.is_finite(), "{p}");
            let ds = (s_lm - s_gn) / s_gn.abs().max(1e-300);
            if ds < -1e-9 {
                continue;
            }
            if ds > 1e-9 {
                assert!(ds <= 1e-4, "{p}: ssr {s_gn} → {s_lm}");
                for ((a, b), e) in v_gn.iter().zip(v_lm).zip(se) {
                    assert!(
                        (a - b).abs() <= 0.1 * e,
                        "{p}: {a} vs {b}, standard error {e}"
                    );
                }
                continue;
            }
            for (a, b) in v_gn.iter().zip(v_lm) {
                let d = (a - b).abs() / a.abs().max(b.abs()).max(1e-12);
                assert!(d < 1e-4, "{p}: {v_gn:?} vs {v_lm:?}");
            }
        }
    }
}
