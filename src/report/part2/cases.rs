//! 2all: every case side by side, one row per case of the study, sortable in the page.

use crate::report::document::{Section, SortTable};
use crate::report::text::{f, iv};
use crate::study::verdict::Steer;

/// Every case side by side: Table 2all.1, sortable in the page.
pub fn case_table(rows: &[crate::study::summary::CaseRow], links: &[Option<String>]) -> Section {
    let mut sec = Section::new("2all", "Every case side by side");
    let count = |v: Steer| rows.iter().filter(|r| r.verdict == v).count();
    sec.p(format!(
        "{} cases in the order of vehicle.toml: {} understeer, {} neutral, {} oversteer (2d's verdict). Click a column header to sort the table by it; click again to reverse.{}",
        rows.len(),
        count(Steer::Understeer),
        count(Steer::Neutral),
        count(Steer::Oversteer),
        if links.iter().any(|l| l.is_some()) {
            " Each case name links to the page with the case's part 2 (2a-2k and the items beyond the exercise)."
        } else {
            ""
        }
    ));
    let body = rows
        .iter()
        .map(|r| {
            vec![
                r.case.clone(),
                format!("{} / {}", f(r.axle_masses[0], 1), f(r.axle_masses[1], 1)),
                f(r.a, 3),
                iv(&r.c1, 0),
                iv(&r.c2, 0),
                iv(&r.understeer_gradient_deg_per_g, 3),
                r.verdict.word().to_string(),
                r.special_speed_kmh.map_or("–".into(), |v| f(v, 0)),
                iv(&r.izz, 0),
                format!(
                    "{:.3e} [{:.3e}, {:.3e}]",
                    r.k.value, r.k.ci95[0], r.k.ci95[1]
                ),
                f(r.jturn_ay_fit_percent, 1),
                format!(
                    "{} / {}",
                    f(r.lane_ay_fit_percent[0], 1),
                    f(r.lane_ay_fit_percent[1], 1)
                ),
                f(r.lane_peak_ay, 2),
            ]
        })
        .collect();
    sec.sortable(SortTable {
        caption: "Table 2all.1: every case side by side (95% intervals)".into(),
        head: [
            "case",
            "front / rear axle mass [kg]",
            "a [m]",
            "C1 [N/rad]",
            "C2 [N/rad]",
            "η [deg/g]",
            "verdict",
            "characteristic / critical speed [km/h]",
            "Izz [kg m²]",
            "k [N/m]",
            "J-turn a_y fit [%]",
            "lane change a_y fit, linear / nonlinear [%]",
            "lane change peak a_y [m/s²]",
        ]
        .map(String::from)
        .to_vec(),
        rows: body,
        links: links.to_vec(),
    });
    sec
}
