//! 1+: beyond the exercise, the damper optimisation on the measured road.

use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::f;
use crate::study::all::Part1;
use crate::study::verdict::{Axle, DamperLimit};

/// Section 1+.
pub fn dampers(p1: &Part1) -> Result<Section> {
    let d = &p1.dampers;
    let o = &d.optimum;
    let mut s1o = Section::new("1+", "Beyond the exercise: damper optimisation");
    s1o.p(format!(
        "Front/rear damping that minimises a_w on this road with dynamic tyre-load RMS ≤ {}% of static load (argmin Nelder-Mead, {} ms steps): {} / {} N s/m give a_w = {} m/s² against {} m/s² for the {} / {} N s/m of halfcar.toml ({:+.1}%), with tyre-load RMS {}% / {}% of static. {}",
        f(100.0 * d.options.limit, 0),
        f(1e3 * d.options.step_s, 0),
        f(o.best.damper_front, 0),
        f(o.best.damper_rear, 0),
        f(o.best.comfort_aw, 3),
        f(o.baseline.comfort_aw, 3),
        f(o.baseline.damper_front, 0),
        f(o.baseline.damper_rear, 0),
        d.comfort_change_percent,
        f(100.0 * o.best.tyre_load_front, 1),
        f(100.0 * o.best.tyre_load_rear, 1),
        match d.verdict {
            DamperLimit::TyreLoad { axle } => format!(
                "Softer damping is more comfortable until the wheels' hop is no longer controlled: the {} tyre-load RMS reaches the limit.",
                match axle { Axle::Front => "front", Axle::Rear => "rear" }
            ),
            DamperLimit::Comfort { worst } => format!(
                "The optimum lies inside the tyre-load limit (largest tyre-load RMS {}% against {}%): there a_w itself is smallest, and softer damping raises it again as the body's resonances are less damped.",
                f(100.0 * worst, 1),
                f(100.0 * d.options.limit, 0)
            ),
            DamperLimit::Firmer => "Here firmer damping is both more comfortable and within the tyre-load limit.".into(),
            DamperLimit::Mixed => "The optimum softens one axle and firms the other.".into(),
        }
    ));
    for w in &d.warnings {
        s1o.p(format!("Warning: {w}."));
    }
    fig(&mut s1o, plot::halfcar::tradeoff(o))?;
    Ok(s1o)
}
