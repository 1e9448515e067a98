//! 2i: the eigenvalues of both models against speed, the trend of the yaw/side-slip mode
//! and the critical speed, if any, in the swept range.

use super::Part2;
use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, f};
use crate::study::dynamics::row_yaw_mode;

/// Section 2i.
pub fn eigen(s: &Part2) -> Result<Section> {
    let cases = s.cases;
    let e = &s.eigen;
    let mut s2i = Section::new("2i", "Eigenvalues against speed");
    let mut rows = Vec::new();
    for r in &e.rows {
        for (j, m) in r.modes.iter().enumerate() {
            rows.push(vec![
                if j == 0 {
                    r.case.clone()
                } else {
                    String::new()
                },
                if j > 0 {
                    String::new()
                } else if r.relaxation {
                    "relaxation".into()
                } else {
                    "no relaxation".into()
                },
                if j == 0 {
                    f(r.speed_kmh, 0)
                } else {
                    String::new()
                },
                if m.oscillatory {
                    format!("{} ± {}i", f(m.re, 3), f(m.im, 3))
                } else {
                    f(m.re, 3)
                },
                f(m.natural_frequency_hz, 3),
                f(m.damping_ratio, 3),
            ]);
        }
    }
    s2i.table(
        "Table 2i.1: eigenvalues, natural frequencies and damping ratios",
        &[
            "case",
            "model",
            "speed [km/h]",
            "eigenvalue [1/s]",
            "f_n [Hz]",
            "ζ [-]",
        ],
        rows,
    );
    fig(&mut s2i, plot::frf::eigen_figure(e))?;
    let (lo, hi) = (
        e.speeds_kmh.iter().cloned().fold(f64::INFINITY, f64::min),
        e.speeds_kmh.iter().cloned().fold(0.0, f64::max),
    );
    let mut trends = Vec::new();
    for c in cases {
        for relax in [false, true] {
            let at = |v: f64| {
                e.rows
                    .iter()
                    .find(|r| r.case == c.frf.case && r.relaxation == relax && r.speed_kmh == v)
                    .and_then(row_yaw_mode)
            };
            if let (Some(a), Some(b)) = (at(lo), at(hi)) {
                trends.push(format!(
                    "{}, {}: f_n {} → {} Hz and ζ {} → {}",
                    c.frf.case,
                    if relax { "relaxation" } else { "no relaxation" },
                    f(a.natural_frequency_hz, 3),
                    f(b.natural_frequency_hz, 3),
                    f(a.damping_ratio, 3),
                    f(b.damping_ratio, 3)
                ));
            }
        }
    }
    let (s0, s1, _) = e.sweep_kmh;
    let crit: Vec<String> = e
        .curves
        .iter()
        .filter_map(|c| {
            c.critical_kmh.map(|v| {
                format!(
                    "{} ({}) from about {} km/h",
                    c.case,
                    if c.relaxation {
                        "relaxation"
                    } else {
                        "no relaxation"
                    },
                    f(v, 0)
                )
            })
        })
        .collect();
    let crit_text = if crit.is_empty() {
        format!("No mode becomes unstable between {s0:.0} and {s1:.0} km/h: no critical speed in the swept range.")
    } else {
        format!("Unstable within {s0:.0}-{s1:.0} km/h: {}.", and_list(&crit))
    };
    s2i.p(format!(
        "The yaw/side-slip mode (the slowest mode) from {} to {} km/h: {}. {crit_text} The tyre-lag modes of the relaxation model are the fast ones in the table.",
        f(lo, 0),
        f(hi, 0),
        trends.join("; ")
    ));
    Ok(s2i)
}
