//! 2all: every case side by side, one row per case of the study in two tables by topic
//! (steady state, dynamics), each sortable in the page.

use crate::report::document::{Section, SortTable};
use crate::report::text::{f, ivr};
use crate::study::summary::CaseRow;
use crate::study::verdict::Steer;

/// One column of the side-by-side tables: its header ("name [unit]"), the cell of a case
/// and the number the column sorts by (None: by the cell's text).
struct Column {
    head: &'static str,
    cell: fn(&CaseRow) -> String,
    value: fn(&CaseRow) -> Option<f64>,
}

/// The two tables of the section, by topic: the steady state (2a-2e) and the dynamics
/// (2f-2k). Each stays a few columns wide, so the page's column holds it with any number of
/// cases (the cases are rows), and each starts with the case name, so either sorts alone.
fn tables() -> [(&'static str, Vec<Column>); 2] {
    let col = |head, cell, value| Column { head, cell, value };
    [
        (
            "Table 2all.1: every case side by side, steady-state cornering (2a-2e, 95% intervals)",
            vec![
                col("case", |r| r.case.clone(), |_| None),
                col("axle mass front / rear [kg]", |r| format!("{} / {}", f(r.axle_masses[0], 1), f(r.axle_masses[1], 1)), |r| Some(r.axle_masses[0])),
                col("a [m]", |r| f(r.a, 3), |r| Some(r.a)),
                col("C1 [kN/rad]", |r| ivr(&r.c1, 1e-3), |r| Some(r.c1.value)),
                col("C2 [kN/rad]", |r| ivr(&r.c2, 1e-3), |r| Some(r.c2.value)),
                col("η [deg/g]", |r| ivr(&r.understeer_gradient_deg_per_g, 1.0), |r| Some(r.understeer_gradient_deg_per_g.value)),
                col("verdict", |r| r.verdict.word().to_string(), |_| None),
                col("characteristic / critical speed [km/h]", |r| r.special_speed.cell(), |r| r.special_speed.sort_key_kmh()),
            ],
        ),
        (
            "Table 2all.2: every case side by side, yaw inertia, tyre relaxation and the manoeuvres (2f-2k, 95% intervals)",
            vec![
                col("case", |r| r.case.clone(), |_| None),
                col("Izz [kg m²]", |r| ivr(&r.izz, 1.0), |r| Some(r.izz.value)),
                col("k [kN/m]", |r| ivr(&r.k, 1e-3), |r| Some(r.k.value)),
                col("yaw mode f_n at 100 km/h [Hz]", |r| mode_cell(r.yaw_mode.map(|m| m.natural_frequency_hz)), |r| r.yaw_mode.map(|m| m.natural_frequency_hz.value)),
                col("yaw mode ζ at 100 km/h [-]", |r| mode_cell(r.yaw_mode.map(|m| m.damping_ratio)), |r| r.yaw_mode.map(|m| m.damping_ratio.value)),
                col("J-turn a_y fit [%]", |r| f(r.jturn_ay_fit_percent, 1), |r| Some(r.jturn_ay_fit_percent)),
                col("lane change a_y fit, lin. / nonlin. [%]", |r| format!("{} / {}", f(r.lane_ay_fit_percent[0], 1), f(r.lane_ay_fit_percent[1], 1)), |r| Some(r.lane_ay_fit_percent[0])),
                col("lane change peak a_y [m/s²]", |r| f(r.lane_peak_ay, 2), |r| Some(r.lane_peak_ay)),
            ],
        ),
    ]
}

/// Every case side by side: Tables 2all.1 and 2all.2, one row per case in the order of
/// vehicle.toml, each sortable in the page.
pub fn case_table(rows: &[CaseRow], links: &[Option<String>]) -> Section {
    let mut sec = Section::new("2all", "Every case side by side");
    let count = |v: Steer| rows.iter().filter(|r| r.verdict == v).count();
    sec.p(format!(
        "{} cases in the order of vehicle.toml: {} understeer, {} neutral, {} oversteer (2d's verdict). Table 2all.1 holds the steady state, Table 2all.2 the dynamics, one row per case in both. Click a column header to sort a table by it; click again to reverse.{}",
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
    for (caption, cols) in tables() {
        sec.sortable(SortTable {
            caption: caption.into(),
            head: cols.iter().map(|c| c.head.to_string()).collect(),
            rows: rows
                .iter()
                .map(|r| cols.iter().map(|c| (c.cell)(r)).collect())
                .collect(),
            links: links.to_vec(),
            // Each numeric column sorts by its value, not by the text "1.23 [1.10, 1.36]".
            values: rows
                .iter()
                .map(|r| cols.iter().map(|c| (c.value)(r)).collect())
                .collect(),
        });
    }
    sec
}

/// A derived number with its interval, rounded as the interval allows; "–" without one.
fn mode_cell(x: Option<crate::ident::Interval>) -> String {
    x.map_or("–".into(), |m| {
        crate::study::derived::with_interval(m.value, m.ci95, 3)
    })
}
