//! Figures of the manoeuvres (exercise 2j-2k).

use super::{Figure, Panel, Series, Style};
use crate::study::manoeuvres::{Manoeuvre, ManoeuvreStudy};

/// Figure 2j.1 or 2k.1: measured a_y and r with both models.
pub fn manoeuvre(res: &ManoeuvreStudy) -> Figure {
    let d = &res.data;
    let s = &res.sims;
    let mut pa = Panel::new("time t [s]", "lateral acceleration a_y [m/s²]");
    let mut pr = Panel::new("time t [s]", "yaw velocity r [deg/s]");
    pa.add(Series::new(
        "measured",
        d.t.clone(),
        d.ay.clone(),
        Style::Solid,
        0,
    ));
    pa.add(Series::new(
        "model, no relaxation",
        d.t.clone(),
        s[0].clone(),
        Style::Dashed,
        1,
    ));
    pa.add(Series::new(
        "model, relaxation",
        d.t.clone(),
        s[2].clone(),
        Style::Dotted,
        2,
    ));
    let deg = |x: &[f64]| x.iter().map(|v| v.to_degrees()).collect::<Vec<_>>();
    pr.add(Series::new(
        "measured",
        d.t.clone(),
        deg(&d.r),
        Style::Solid,
        0,
    ));
    pr.add(Series::new(
        "model, no relaxation",
        d.t.clone(),
        deg(&s[1]),
        Style::Dashed,
        1,
    ));
    pr.add(Series::new(
        "model, relaxation",
        d.t.clone(),
        deg(&s[3]),
        Style::Dotted,
        2,
    ));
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
    pa.legend_left = res.manoeuvre != Manoeuvre::Jturn;
    Figure::new(
        &stem,
        &num,
        &format!("{what}: measurement and fitted models at {}", res.speed),
        vec![pa, pr],
    )
}
