//! The unit tests of `vdyn::ident::frf_roll` (src/ident/frf_roll.rs).

use num_complex::Complex64;
use vdyn::ident::frf::FrfData;
use vdyn::ident::frf::RollFrf;
use vdyn::ident::frf_roll::*;
use vdyn::ident::lsq::{self, Problem};
use vdyn::model::single_track::Params;
use vdyn::model::single_track_roll::GivenSource;
use vdyn::model::single_track_roll::{RollGiven, RollModel, RollParams};

#[test]
fn analytic_jacobian_of_the_residuals_equals_central_differences() {
    // Against lsq::jacobian (central differences, relative step 1e-6: truncation
    // ~1e-12, rounding ~ε·|r|/step ≈ 1e-9 of a column): 1e-6 of each column's norm.
    // FRFs of one model fitted at another parameter vector, so the residuals are not
    // zero; with and without relaxation, e1 and a roll channel.
    let base = Params {
        m: 1500.0,
        a: 1.15,
        b: 1.45,
        c1: 150e3,
        c2: 120e3,
        izz: 2100.0,
        is: 16.0,
    };
    let given = RollGiven {
        ms: 1350.0,
        h: 0.5,
        ixx: 750.0,
        source: GivenSource::Defaults,
    };
    let u = 22.0;
    for (relaxation, e1_free, roll) in [
        (false, true, false),
        (true, true, true),
        (true, false, false),
    ] {
        let truth = RollModel {
            p: base,
            roll: RollParams {
                ms: given.ms,
                h: given.h,
                ixx: given.ixx,
                k_phi: 75e3,
                d_phi: 5e3,
                e1: -6e3,
                e2: 0.0,
            },
            k: Some(2.6e5),
        };
        let f: Vec<f64> = (1..=40).map(|k| 0.075 * k as f64).collect();
        let h: Vec<[Complex64; 3]> = f.iter().map(|&x| truth.frequency_response(u, x)).collect();
        let data = FrfData {
            h_ay: h.iter().map(|x| x[0]).collect(),
            h_r: h.iter().map(|x| x[1]).collect(),
            coh_ay: vec![0.98; f.len()],
            coh_r: vec![0.95; f.len()],
            roll: roll.then(|| RollFrf {
                h: h.iter().map(|x| x[2]).collect(),
                coherence: vec![0.97; f.len()],
            }),
            segments: 20,
            f,
        };
        let prob = RollProblem {
            data: &data,
            idx: (2..38).collect(),
            base,
            given,
            u,
            relaxation,
            e1_free,
        };
        let mut p = vec![2300.0];
        if relaxation {
            p.push(2.0e5);
        }
        p.extend([90e3, 4e3]);
        if e1_free {
            p.push(-4e3);
        }
        let ja = prob.analytic_jacobian(&p).expect("closed form");
        let jf = lsq::jacobian(&prob, &p);
        assert_eq!(ja.shape(), jf.shape());
        for k in 0..p.len() {
            let (a, b) = (ja.column(k), jf.column(k));
            let e = (a - b).norm();
            assert!(
                e <= 1e-6 * b.norm(),
                "column {k} ({relaxation}, {e1_free}, {roll}): {e} of {}",
                b.norm()
            );
        }
    }
}
