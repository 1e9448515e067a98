//! 1d and 1e: the time-domain tests of the half car, the drop onto a flat road (with and
//! without preload) and the road step.

use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, f, fill};
use crate::study::all::Part1;
use crate::study::wording::largest_acceleration;

/// Section 1d.
pub fn flat_road(p1: &Part1) -> Result<Section> {
    let hp = &p1.statics.params;
    let st = &p1.statics.statics;
    let mut s1d = Section::new("1d", "Flat road");
    let fl = &p1.flat_free;
    let se = &fl.settled;
    s1d.p(fill(
        include_str!("flat_road.md"),
        &[
            ("hand_mm", &f(1e3 * fl.hand_difference, 3)),
            ("spring_front_mm", &f(1e3 * se.spring_deflection_front, 2)),
            ("preload_front", &f(st.spring_preload_front, 1)),
            ("spring_front", &f(hp.spring_front, 0)),
            ("spring_rear_mm", &f(1e3 * se.spring_deflection_rear, 2)),
            ("preload_rear", &f(st.spring_preload_rear, 1)),
            ("spring_rear", &f(hp.spring_rear, 0)),
            ("tyre_front_mm", &f(1e3 * se.tyre_deflection_front, 2)),
            ("tyre_rear_mm", &f(1e3 * se.tyre_deflection_rear, 2)),
            ("cg_moves", if se.z_cg <= 0.0 { "sinks" } else { "rises" }),
            ("cg_mm", &f(1e3 * se.z_cg.abs(), 2)),
            (
                "max_acc",
                &largest_acceleration(p1.flat_preload.max_acceleration),
            ),
        ],
    ));
    fig(&mut s1d, plot::halfcar::flat(&fl.trace, false))?;
    fig(&mut s1d, plot::halfcar::flat(&p1.flat_preload.trace, true))?;
    Ok(s1d)
}

/// Section 1e.
pub fn road_step(p1: &Part1) -> Result<Section> {
    let mut s1e = Section::new("1e", "Road step");
    let sp = &p1.step;
    let so = &sp.options;
    let opt_t = |x: Option<f64>| x.map_or("never".to_string(), |v| format!("t = {} s", f(v, 3)));
    s1e.p(format!(
        "A {} m step after {} m at {} km/h; tyre contact is {}. The front tyre force jumps at {} and the rear one at {} (geometry: {} s and {} s): {}. Peak tyre forces {} N front and {} N rear.",
        so.height,
        so.at,
        so.speed_kmh,
        if so.unilateral { "unilateral (a tyre cannot pull the road)" } else { "linear (bilateral)" },
        opt_t(sp.front_first_change_s),
        opt_t(sp.rear_first_change_s),
        f(sp.arrival_expected_s[0], 3),
        f(sp.arrival_expected_s[1], 3),
        if sp.front_first { "the front tyre meets the step first" } else { "the front tyre does not react first" },
        f(sp.peak_tyre_force_front, 0),
        f(sp.peak_tyre_force_rear, 0)
    ));
    if sp.lift_off.is_empty() {
        s1e.p("No tyre leaves the road.");
    } else {
        let l: Vec<String> = sp
            .lift_off
            .iter()
            .map(|l| {
                format!(
                    "the {} tyre from {} to {} s",
                    ["front", "rear"][l.wheel],
                    f(l.from, 3),
                    f(l.to, 3)
                )
            })
            .collect();
        s1e.p(format!("The tyres lose contact: {}.", and_list(&l)));
    }
    fig(
        &mut s1e,
        plot::halfcar::step(
            &sp.trace,
            sp.linear.as_ref(),
            sp.arrival_expected_s,
            so.height,
        ),
    )?;
    Ok(s1e)
}
