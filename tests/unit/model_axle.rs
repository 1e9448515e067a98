//! The unit tests of `vdyn::model::axle` (src/model/axle.rs).

use vdyn::lti::drive::Speed;
use vdyn::model::axle::*;
use vdyn::model::brush::{self};
use vdyn::model::single_track::Params;
use vdyn::model::single_track::{simulate, Model};

/// The single-track model's test car with a stiffer front axle and more yaw inertia.
fn params() -> Params {
    Params {
        c1: 110_000.0,
        izz: 2100.0,
        ..super::test_car()
    }
}

#[test]
fn with_linear_characteristics_it_is_the_linear_model() {
    let p = params();
    let dt = 0.01;
    let ds: Vec<f64> = (0..600)
        .map(|k| 0.05 * (k as f64 * dt * 2.0).sin() * (k as f64 / 100.0).min(1.0))
        .collect();
    let u = vdyn::units::kmh_to_ms(100.0);
    for sigma in [None, Some([110_000.0 / 240_000.0, 90_000.0 / 240_000.0])] {
        let nl = Nonlinear {
            p,
            front: AxleCurve::Linear { c: p.c1 },
            rear: AxleCurve::Linear { c: p.c2 },
            sigma,
        };
        let (ay, r) = nl.simulate(&ds, dt, &[u]);
        let model = match sigma {
            None => Model::Rigid(p),
            Some(_) => Model::Relaxed(p, 240_000.0),
        };
        let (ay2, r2) = simulate(&model, &ds, dt, &Speed::Constant(u));
        let peak = ay2.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = ay
            .iter()
            .zip(&ay2)
            .chain(r.iter().zip(&r2))
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        // RK4 at 1.25 ms against the exact discretisation: far below 1e-6 of the peak.
        assert!(err < 1e-6 * peak, "{sigma:?}: {err} vs peak {peak}");
    }
}

#[test]
fn magic_formula_tangent_and_inverse() {
    let mf = AxleCurve::MagicFormula {
        b: 10.0,
        c: 1.3,
        d: 9000.0,
        e: -1.0,
    };
    let h = 1e-7;
    let num = (mf.force(h) - mf.force(-h)) / (2.0 * h);
    assert!((num / mf.tangent() - 1.0).abs() < 1e-6);
    let a = mf.slip_for(5000.0).unwrap();
    assert!((mf.force(a) - 5000.0).abs() < 1e-6);
    assert!(mf.slip_for(9500.0).is_none());
    let br = AxleCurve::Brush {
        tyre: brush::exercise_params(),
        fz_tyre: 4000.0,
    };
    let num = (br.force(h) - br.force(-h)) / (2.0 * h);
    assert!((num / br.tangent() - 1.0).abs() < 1e-4);
}
