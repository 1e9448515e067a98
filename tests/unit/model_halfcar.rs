//! The unit tests of `vdyn::model::halfcar` (src/model/halfcar/mod.rs).

use vdyn::model::halfcar::*;

/// The exercise's half car (item 1 of the study).
fn car(pre: bool) -> HalfCar {
    HalfCar::new(
        HalfCarParams {
            wheelbase: 2.6,
            corner_mass_front: 365.0,
            corner_mass_rear: 240.0,
            pitch_inertia: 1000.0,
            unsprung_mass_front: 45.0,
            unsprung_mass_rear: 40.0,
            spring_front: 24000.0,
            spring_rear: 21500.0,
            damper_front: 1800.0,
            damper_rear: 1500.0,
            tyre_stiffness: 200000.0,
            gravity: 9.81,
        },
        pre,
    )
}

#[test]
fn exercise_statics() {
    let s = car(true).statics();
    assert!((s.m_s - 520.0).abs() < 1e-12);
    assert!((s.a - 1.0).abs() < 1e-12 && (s.b - 1.6).abs() < 1e-12);
    // Preloads equal the static loads they replace.
    assert!((s.spring_preload_front - 320.0 * 9.81).abs() < 1e-9);
    assert!((s.spring_preload_rear - 200.0 * 9.81).abs() < 1e-9);
    assert!((s.tyre_preload_front - 365.0 * 9.81).abs() < 1e-9);
    assert!((s.tyre_preload_rear - 240.0 * 9.81).abs() < 1e-9);
}

#[test]
fn preloaded_car_is_in_equilibrium_and_unloaded_settles_to_statics() {
    let ss = car(true).state_space();
    let dx = &ss.b * nalgebra::DVector::from_vec(vec![0.0, 0.0, 1.0]);
    assert!(dx.norm() < 1e-12, "preload balances gravity");
    let c = car(false);
    let s = c.statics();
    let ss = c.state_space();
    let xeq = -ss
        .a
        .clone()
        .lu()
        .solve(&ss.b.column(2).into_owned())
        .unwrap();
    assert!((xeq[0] - s.z_cg).abs() < 1e-12);
    assert!((xeq[1] - s.pitch).abs() < 1e-12);
    assert!((xeq[2] + s.tyre_deflection_front).abs() < 1e-12);
}
