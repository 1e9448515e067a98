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
