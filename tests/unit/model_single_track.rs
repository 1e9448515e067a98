//! The unit tests of `vdyn::model::single_track` (src/model/single_track.rs).

use vdyn::model::single_track::*;

fn p() -> Params {
    super::test_car()
}

#[test]
fn dc_gain_equals_steady_state_relations() {
    let p = p();
    let u = 20.0;
    let g = p.state_space(u).dc_gain().unwrap();
    // r/δ_s = yaw gain; a_y = u r.
    assert!((g[(R, 0)] - p.yaw_gain(u)).abs() < 1e-12);
    assert!((g[(AY, 0)] - u * p.yaw_gain(u)).abs() < 1e-10);
    // Consistency with δ_s = i_s (l/R + η a_y): R = u/r, a_y = u r.
    let r = g[(R, 0)];
    let rad = u / r;
    assert!((p.steer_ss(rad, u * r) - 1.0).abs() < 1e-12);
}

#[test]
fn closed_form_frequency_response_equals_the_state_space_one() {
    let p = p();
    for u in [5.0, 20.0, 45.0] {
        for f in [0.0, 0.05, 0.4, 1.3, 3.0, 12.0] {
            for k in [None, Some(2e5), Some(1e7)] {
                let ss = match k {
                    None => p.state_space(u),
                    Some(k) => p.state_space_relaxed(u, k),
                };
                let h = ss.freq_response(f);
                let (ay, r) = p.frequency_response(u, k, f);
                for (got, want) in [(ay, h[(AY, 0)]), (r, h[(R, 0)])] {
                    assert!(
                        (got - want).norm() < 1e-10 * want.norm(),
                        "u={u} f={f} k={k:?}: {got} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn relaxed_tends_to_rigid_for_stiff_tyres() {
    let p = p();
    let u = 25.0;
    let s2 = p.state_space(u);
    let s4 = p.state_space_relaxed(u, 1e10);
    for f in [0.1, 0.5, 1.0, 2.0] {
        let h2 = s2.freq_response(f);
        let h4 = s4.freq_response(f);
        for o in 0..2 {
            assert!((h2[(o, 0)] - h4[(o, 0)]).norm() < 1e-5 * h2[(o, 0)].norm());
        }
    }
    let g4 = p.state_space_relaxed(u, 2e5).dc_gain().unwrap();
    let g2 = s2.dc_gain().unwrap();
    assert!(
        (g4[(R, 0)] - g2[(R, 0)]).abs() < 1e-12,
        "relaxation leaves steady state"
    );
}
