//! 2all: every case side by side, one row per case of the study, sortable in the page.

use crate::report::document::{Section, SortTable};
use crate::report::text::{f, ivr};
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
                ivr(&r.c1, 1e-3),
                ivr(&r.c2, 1e-3),
                ivr(&r.understeer_gradient_deg_per_g, 1.0),
                r.verdict.word().to_string(),
                r.special_speed.cell(),
                ivr(&r.izz, 1.0),
                ivr(&r.k, 1e-3),
                mode_cell(r.yaw_mode.map(|m| m.natural_frequency_hz)),
                mode_cell(r.yaw_mode.map(|m| m.damping_ratio)),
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
    // Each numeric column sorts by its value, not by the text "1.23 [1.10, 1.36]".
    let values = rows
        .iter()
        .map(|r| {
            vec![
                None,
                Some(r.axle_masses[0]),
                Some(r.a),
                Some(r.c1.value),
                Some(r.c2.value),
                Some(r.understeer_gradient_deg_per_g.value),
                None,
                r.special_speed.sort_key_kmh(),
                Some(r.izz.value),
                Some(r.k.value),
                r.yaw_mode.map(|m| m.natural_frequency_hz.value),
                r.yaw_mode.map(|m| m.damping_ratio.value),
                Some(r.jturn_ay_fit_percent),
                Some(r.lane_ay_fit_percent[0]),
                Some(r.lane_peak_ay),
            ]
        })
        .collect();
    sec.sortable(SortTable {
        caption: "Table 2all.1: every case side by side (95% intervals)".into(),
        head: [
            "case",
            "front / rear axle mass [kg]",
            "a [m]",
            "C1 [kN/rad]",
            "C2 [kN/rad]",
            "η [deg/g]",
            "verdict",
            "characteristic / critical speed [km/h]",
            "Izz [kg m²]",
            "k [kN/m]",
            "yaw mode f_n at 100 km/h [Hz]",
            "yaw mode ζ at 100 km/h [-]",
            "J-turn a_y fit [%]",
            "lane change a_y fit, linear / nonlinear [%]",
            "lane change peak a_y [m/s²]",
        ]
        .map(String::from)
        .to_vec(),
        rows: body,
        links: links.to_vec(),
        values,
    });
    sec
}

/// A derived number with its interval, rounded as the interval allows; "–" without one.
fn mode_cell(x: Option<crate::ident::Interval>) -> String {
    x.map_or("–".into(), |m| {
        crate::study::derived::with_interval(m.value, m.ci95, 3)
    })
}
