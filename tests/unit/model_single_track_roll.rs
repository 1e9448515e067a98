//! The unit tests of `vdyn::model::single_track_roll` (src/model/single_track_roll.rs).

use vdyn::model::single_track::Params;
use vdyn::model::single_track_roll::*;
use vdyn::units::G;

/// The single-track roll model's planar part: the shared test car.
fn planar() -> Params {
    super::test_car()
}

fn roll() -> RollParams {
    RollParams {
        ms: 1150.0,
        h: 0.45,
        ixx: 550.0,
        k_phi: 70e3,
        d_phi: 4e3,
        e1: -6e3,
        e2: 3e3,
    }
}

fn model(k: Option<f64>) -> RollModel {
    RollModel {
        p: planar(),
        roll: roll(),
        k,
    }
}

#[test]
fn analytic_jacobian_equals_central_differences() {
    // Central differences with a relative step of 1e-5 (≈ ε^(1/3)): truncation error
    // ~ step² ≈ 1e-10 and rounding ~ ε/step ≈ 2e-11 of the derivative, so 1e-6
    // relative is four orders above the reference's own error. The floor (1e-9 of
    // the response per unit of the parameter) only matters where a derivative is
    // (near) zero, such as dφ/dI_zz at f = 0.
    for k in [None, Some(2.4e5)] {
        let m = model(k);
        let mut by = vec![
            RollParam::Izz,
            RollParam::KPhi,
            RollParam::DPhi,
            RollParam::E1,
        ];
        if k.is_some() {
            by.push(RollParam::K);
        }
        let set = |w: RollParam, v: f64| {
            let mut x = m;
            match w {
                RollParam::Izz => x.p.izz = v,
                RollParam::K => x.k = Some(v),
                RollParam::KPhi => x.roll.k_phi = v,
                RollParam::DPhi => x.roll.d_phi = v,
                RollParam::E1 => x.roll.e1 = v,
            }
            x
        };
        let get = |w: RollParam| match w {
            RollParam::Izz => m.p.izz,
            RollParam::K => m.k.unwrap_or(0.0),
            RollParam::KPhi => m.roll.k_phi,
            RollParam::DPhi => m.roll.d_phi,
            RollParam::E1 => m.roll.e1,
        };
        for u in [8.0, 27.8, 45.0] {
            for f in [0.0, 0.07, 0.5, 1.3, 2.9, 11.0] {
                let (h, jac) = m.frequency_response_jacobian(u, f, &by);
                let h0 = m.frequency_response(u, f);
                for o in 0..3 {
                    assert!((h[o] - h0[o]).norm() <= 1e-10 * h0[o].norm().max(1e-300));
                }
                for (w, col) in by.iter().zip(&jac) {
                    let p = get(*w);
                    let st = 1e-5 * p.abs();
                    let hp = set(*w, p + st).frequency_response(u, f);
                    let hm = set(*w, p - st).frequency_response(u, f);
                    for o in 0..3 {
                        let fd = (hp[o] - hm[o]) / (2.0 * st);
                        let floor = 1e-9 * h0[o].norm() / p.abs();
                        assert!(
                            (col[o] - fd).norm() <= 1e-6 * fd.norm() + floor,
                            "{w:?} k={k:?} u={u} f={f} output {o}: {} vs {fd}",
                            col[o]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn closed_form_frequency_response_equals_the_state_space_one() {
    for k in [None, Some(2.4e5)] {
        let m = model(k);
        for u in [8.0, 27.8, 45.0] {
            let ss = m.state_space(u);
            for f in [0.0, 0.07, 0.5, 1.3, 2.9, 11.0] {
                let h = ss.freq_response(f);
                let got = m.frequency_response(u, f);
                for (o, g) in got.iter().enumerate() {
                    let want = h[(o, 0)];
                    assert!(
                        (g - want).norm() < 1e-10 * want.norm().max(1e-12),
                        "k={k:?} u={u} f={f} output {o}: {g} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn stiff_roll_tends_to_the_two_state_model() {
    // K_φ → ∞: φ → 0 and the 2-state (or relaxation) model's responses, to the order
    // 1/K_φ (1e12 N m/rad against 7e4: 1e-7 relative).
    for k in [None, Some(2.4e5)] {
        let mut m = model(k);
        m.roll.k_phi = 1e12;
        m.roll.d_phi = 1e8;
        for f in [0.0, 0.3, 1.0, 2.5] {
            let h = m.frequency_response(27.8, f);
            let (ay, r) = m.p.frequency_response(27.8, k, f);
            assert!((h[AY] - ay).norm() < 1e-6 * ay.norm(), "f={f}");
            assert!((h[R] - r).norm() < 1e-6 * r.norm(), "f={f}");
            assert!(h[PHI].norm() < 1e-6 * ay.norm());
        }
    }
}

#[test]
fn simulated_step_settles_on_the_steady_state_and_stiff_roll_is_the_planar_simulation() {
    use vdyn::lti::drive::Speed;
    use vdyn::model::single_track::{simulate, Model};
    // A 0.02 rad steering step held 12 s at 25 m/s: the slowest mode (the roll mode,
    // ζ ≈ 0.4 at about 1.5 Hz, or the yaw mode) has decayed by e^-30 or more, so the
    // end is the steady state of the module docs: r = yaw_gain δ_s, a_y = u r,
    // φ = (φ/a_y) a_y, to 1e-6 relative (the discretisation is exact for a held input).
    let (u, dt, level) = (25.0, 0.01, 0.02);
    let steps = vec![level; 1200];
    for k in [None, Some(2.4e5)] {
        let m = model(k);
        let [ay, r, phi] = m.simulate(&steps, dt, &Speed::Constant(u));
        let r_ss = m.yaw_gain(u) * level;
        let (ay_end, r_end, phi_end) = (ay[1199], r[1199], phi[1199]);
        assert!(
            (r_end / r_ss - 1.0).abs() < 1e-6,
            "{k:?}: r {r_end} vs {r_ss}"
        );
        assert!(
            (ay_end / (u * r_ss) - 1.0).abs() < 1e-6,
            "{k:?}: a_y {ay_end}"
        );
        let phi_ss = m.roll.roll_gradient() * u * r_ss;
        assert!(
            (phi_end / phi_ss - 1.0).abs() < 1e-6,
            "{k:?}: φ {phi_end} vs {phi_ss}"
        );
        // K_φ → ∞ (1e10 N m/rad against 7e4): the planar model's time history, to 1e-5
        // of its peak (the roll's share is of the order m_s h/K_φ ≈ 5e-8 rad per m/s²).
        let mut stiff = m;
        stiff.roll.k_phi = 1e10;
        stiff.roll.d_phi = 1e6;
        let [ay_s, r_s, _] = stiff.simulate(&steps, dt, &Speed::Constant(u));
        let planar = match k {
            Some(k) => Model::Relaxed(m.p, k),
            None => Model::Rigid(m.p),
        };
        let (ay_p, r_p) = simulate(&planar, &steps, dt, &Speed::Constant(u));
        let peak = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..steps.len() {
            assert!(
                (ay_s[i] - ay_p[i]).abs() < 1e-5 * peak(&ay_p),
                "{k:?} a_y at {i}"
            );
            assert!(
                (r_s[i] - r_p[i]).abs() < 1e-5 * peak(&r_p),
                "{k:?} r at {i}"
            );
        }
    }
}

#[test]
fn steady_state_roll_gradient_and_yaw_gain() {
    let m = model(None);
    for u in [10.0, 30.0] {
        let g = m.state_space(u).dc_gain().unwrap();
        let q = roll();
        let grad = q.ms * q.h / (q.k_phi - q.ms * G * q.h);
        assert!((g[(PHI, 0)] / g[(AY, 0)] - grad).abs() < 1e-12 * grad);
        assert!((m.roll.roll_gradient() - grad).abs() < 1e-15);
        assert!((g[(R, 0)] - m.yaw_gain(u)).abs() < 1e-12 * g[(R, 0)]);
        // a_y = u r in steady state.
        assert!((g[(AY, 0)] - u * g[(R, 0)]).abs() < 1e-10 * g[(AY, 0)]);
    }
    // Without roll steer the yaw gain is the 2-state one.
    let mut m0 = model(None);
    m0.roll.e1 = 0.0;
    m0.roll.e2 = 0.0;
    assert!((m0.yaw_gain(25.0) - m0.p.yaw_gain(25.0)).abs() < 1e-15);
    // Relaxation does not change the steady state.
    let g4 = model(Some(2.4e5)).state_space(20.0).dc_gain().unwrap();
    let g2 = m.state_space(20.0).dc_gain().unwrap();
    for o in 0..3 {
        assert!((g4[(o, 0)] - g2[(o, 0)]).abs() < 1e-12 * g2[(o, 0)].abs());
    }
}

#[test]
fn decoupled_eigenvalues_are_the_planar_and_the_roll_ones() {
    // h = 0 and e_i = 0: the roll mode I_xx λ² + D_φ λ + K_φ = 0 separates from the
    // 2-state model's eigenvalues.
    let mut m = model(None);
    m.roll.h = 0.0;
    m.roll.e1 = 0.0;
    m.roll.e2 = 0.0;
    let u = 25.0;
    let mut got: Vec<(f64, f64)> = m
        .state_space(u)
        .modes()
        .iter()
        .map(|x| (x.re, x.im.abs()))
        .collect();
    let q = m.roll;
    let disc = 4.0 * q.ixx * q.k_phi - q.d_phi * q.d_phi;
    let mut want: Vec<(f64, f64)> = planar()
        .state_space(u)
        .modes()
        .iter()
        .map(|x| (x.re, x.im.abs()))
        .collect();
    want.push((-q.d_phi / (2.0 * q.ixx), disc.sqrt() / (2.0 * q.ixx)));
    let key = |a: &(f64, f64), b: &(f64, f64)| a.0.total_cmp(&b.0);
    got.sort_by(key);
    want.sort_by(key);
    // Modes list oscillatory pairs once.
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g.0 - w.0).abs() < 1e-8 * w.0.abs().max(1.0),
            "{got:?} vs {want:?}"
        );
        assert!(
            (g.1 - w.1).abs() < 1e-8 * w.1.abs().max(1.0),
            "{got:?} vs {want:?}"
        );
    }
    // Coupled (h > 0) it stays stable and keeps a roll mode near the uncoupled one.
    let modes = model(None).state_space(u).modes();
    assert!(modes.iter().all(|x| x.re < 0.0));
    let fr = roll().roll_frequency_hz();
    assert!(modes
        .iter()
        .any(|x| (x.natural_frequency_hz - fr).abs() < 0.3 * fr));
}
