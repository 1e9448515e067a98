//! Figures of the manoeuvres (exercise 2j-2k).

use super::{Figure, Panel, Style};
use crate::study::manoeuvres::{Manoeuvre, ManoeuvreStudy};

/// Figure 2j.1 or 2k.1: measured a_y and r with both models.
pub fn manoeuvre(res: &ManoeuvreStudy) -> Figure {
    let d = &res.data;
    let s = &res.sims;
    // Measured, rigid and relaxation model of one channel, over time.
    let panel = |ylabel: &str, [measured, rigid, relaxed]: [Vec<f64>; 3]| {
        Panel::over(
            "time t [s]",
            ylabel,
            &d.t,
            vec![
                ("measured", measured, Style::Solid, 0),
                ("model, no relaxation", rigid, Style::Dashed, 1),
                ("model, relaxation", relaxed, Style::Dotted, 2),
            ],
        )
    };
    let pa = panel(
        "lateral acceleration a_y [m/s²]",
        [d.ay.clone(), s[0].clone(), s[2].clone()],
    );
    let deg = |x: &[f64]| x.iter().map(|v| v.to_degrees()).collect::<Vec<_>>();
    let pr = panel(
        "yaw velocity r [deg/s]",
        [deg(&d.r), deg(&s[1]), deg(&s[3])],
    );
    let (stem, num, what) = if res.manoeuvre == Manoeuvre::Jturn {
        (
            format!("fig_2j_jturn_{}", res.case),
            format!("Figure 2j.1 ({})", res.case),
            "J-turn",
        )
    } else {
        (
            format!("fig_2k_lane_change_{}", res.case),
            format!("Figure 2k.1 ({})", res.case),
            "double lane change",
        )
    };
    Figure::new(
        &stem,
        &num,
        &format!("{what}: measurement and fitted models at {}", res.speed),
        vec![pa, pr],
    )
}
