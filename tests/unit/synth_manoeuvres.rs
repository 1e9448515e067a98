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
fn the_multisine_s_turned_phasors_give_its_sines_at_every_half_step() {
    // The pseudo-random programme's 391 components with random phases: the phasor turns of
    // `half_steps` against one sine per component and instant, over a 200 s record (the
    // fades included). Both evaluate sin(ωᵢ t + pᵢ) with an argument rounded to the ulp of
    // its size: up to 2π·4 Hz·200 s ≈ 5030 rad, a half ulp of 4.5e-13 rad, a few roundings
    // each, so one component may differ by about 2e-12·A and the sum of N = 391 by
    // N·2e-12·A at worst (random signs make it about 20 times less). A turn by a wrong angle
    // (h instead of h/2) is off by the order of A.
    let freqs: Vec<f64> = (10..=400).map(|k| k as f64 * 0.01).collect();
    let mut rng = vdyn::synth::rng::Rng::new(3);
    let phases: Vec<f64> = freqs
        .iter()
        .map(|_| 2.0 * std::f64::consts::PI * rng.uniform())
        .collect();
    let (amp, duration, h) = (0.002, 200.0, 1.0 / (FS * SUBSTEPS as f64));
    let m = Multisine::new(&freqs, &phases, amp, duration);
    let mut out = vec![0.0; 2 * SUBSTEPS];
    let mut worst = 0.0f64;
    for k in (0..20_000).step_by(7) {
        let t = k as f64 / FS;
        m.half_steps(t, h, &mut out);
        for (i, o) in out.iter().enumerate() {
            worst = worst.max((o - m.at(t + i as f64 * 0.5 * h)).abs());
        }
    }
    let bound = freqs.len() as f64 * 2e-12 * amp;
    assert!(worst <= bound, "{worst:e} > {bound:e}");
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
