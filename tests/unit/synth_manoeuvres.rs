//! The unit tests of `vdyn::synth::manoeuvres` (src/synth/manoeuvres.rs).

use vdyn::synth::manoeuvres::*;
use vdyn::synth::vehicle::Vehicle;
use vdyn::synth::vehicles;

fn cars() -> Vec<Vehicle> {
    vehicles(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data")).unwrap()
}

#[test]
fn lane_change_passes_the_gates_with_peak_ay_above_the_linear_range() {
    for v in cars() {
        let tr = lane_change(&v, vdyn::synth::LANE_CHANGE_ENTRY, SUBSTEPS);
        let viol = lane_change_violation(&tr, &course(v.body.width));
        let peak = tr.ay.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        eprintln!(
            "{}: violation {viol:.3} m, peak ay {peak:.2}, v end {:.1}",
            v.case,
            vdyn::units::ms_to_kmh(*tr.vx.last().unwrap())
        );
        assert!(viol <= 0.0, "{}: {viol} m outside a lane", v.case);
        let rate = tr
            .delta_s
            .windows(2)
            .map(|w| ((w[1] - w[0]) * FS).abs())
            .fold(0.0, f64::max);
        assert!(
            rate <= vdyn::synth::driver::STEERING_RATE_LIMIT * 1.0001,
            "{}: steering rate {} deg/s",
            v.case,
            rate.to_degrees()
        );
        assert!(peak > 5.0, "{}: peak ay {peak}", v.case);
    }
}

#[test]
fn the_multisine_s_table_gives_its_sines_at_every_half_step() {
    // The pseudo-random programme's 391 components (harmonics 10-400 of 0.01 Hz) with
    // random phases: the tabulated period of `half_steps` against one sine per component
    // and instant, over a 200 s record (the fades included). The direct sum rounds each
    // argument 2π k f₀ t to the ulp of its size: up to 2π·4 Hz·200 s ≈ 5030 rad, a half ulp
    // of 4.5e-13 rad, a few roundings each, so one component may differ by about 2e-12·A
    // and the sum of N = 391 by N·2e-12·A at worst (random signs make it about 20 times
    // less); the table's own FFT rounding is near 1e-15·A. A table shifted by one half step
    // is off by the order of A.
    let harmonics: Vec<usize> = (10..=400).collect();
    let mut rng = vdyn::synth::rng::Rng::new(3);
    let phases: Vec<f64> = harmonics
        .iter()
        .map(|_| 2.0 * std::f64::consts::PI * rng.uniform())
        .collect();
    let (amp, duration, h) = (0.002, 200.0, 1.0 / (FS * SUBSTEPS as f64));
    let m = Multisine::new(0.01, &harmonics, &phases, amp, duration);
    let mut out = vec![0.0; 2 * SUBSTEPS];
    let mut worst = 0.0f64;
    for k in (0..20_000).step_by(7) {
        let t = k as f64 / FS;
        m.half_steps(t, h, &mut out);
        for (i, o) in out.iter().enumerate() {
            worst = worst.max((o - m.at(t + i as f64 * 0.5 * h)).abs());
        }
    }
    let bound = harmonics.len() as f64 * 2e-12 * amp;
    assert!(worst <= bound, "{worst:e} > {bound:e}");
    assert!(worst > 0.0, "the table was not used");
    // Off the table's grid (an instant between half steps, a step whose half does not
    // divide the period) the sines are summed: the same values as `at`, bit for bit.
    m.half_steps(3.0004, h, &mut out);
    for (i, o) in out.iter().enumerate() {
        assert_eq!(*o, m.at(3.0004 + i as f64 * 0.5 * h));
    }
    let odd = Multisine::new(0.01, &harmonics, &phases, amp, duration);
    odd.half_steps(3.0, 0.0021, &mut out);
    for (i, o) in out.iter().enumerate() {
        assert_eq!(*o, odd.at(3.0 + i as f64 * 0.5 * 0.0021));
    }
    // A plain function is evaluated at the same instants.
    let f = |t: f64| 3.0 * t;
    f.half_steps(2.0, h, &mut out);
    for (i, o) in out.iter().enumerate() {
        let j = (i / 2) as f64;
        let at = if i % 2 == 0 {
            2.0 + j * h
        } else {
            2.0 + (j + 0.5) * h
        };
        assert_eq!(*o, 3.0 * at);
    }
}

#[test]
fn the_tyre_s_cornering_stiffness_is_the_sine_of_twice_the_arctangent() {
    // Tyre::cornering_stiffness evaluates p_cy1 fz0 sin(2 atan(fz / (p_cy2 fz0))) as the
    // equal 2x/(1 + x²): the two within 1e-15 of p_cy1 fz0 (a few ulp) from no load to five
    // times the peak's load, the peak at fz = p_cy2 fz0, nothing at no load.
    for v in cars() {
        let t = &v.tyre;
        let top = t.p_cy1 * t.fz0;
        for i in 0..=500 {
            let fz = i as f64 * 0.01 * t.p_cy2 * t.fz0;
            let want = top * (2.0 * (fz / (t.p_cy2 * t.fz0)).atan()).sin();
            let got = t.cornering_stiffness(fz, 1.0);
            assert!(
                (got - want).abs() <= 1e-15 * top,
                "fz {fz}: {got} vs {want}"
            );
        }
        let peak = t.cornering_stiffness(t.p_cy2 * t.fz0, 1.0);
        assert!((peak / top - 1.0).abs() < 1e-15);
        assert_eq!(t.cornering_stiffness(0.0, 1.0), 0.0);
    }
}
