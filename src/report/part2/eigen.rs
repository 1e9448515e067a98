//! 2i: the eigenvalues of both models against speed, the trend of the yaw/side-slip mode
//! and the critical speed, if any, in the swept range.

use super::Part2;
use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, f};
use crate::study::dynamics::EigenStudy;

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
    roll_table(&mut s2i, e);
    fig(&mut s2i, plot::frf::eigen_figure(e))?;
    let (lo, hi) = (
        e.speeds_kmh.iter().cloned().fold(f64::INFINITY, f64::min),
        e.speeds_kmh.iter().cloned().fold(0.0, f64::max),
    );
    let mut trends = Vec::new();
    for c in cases {
        for curve in e.curves.iter().filter(|x| x.case == c.frf.case) {
            // The tracked yaw branch at the sweep speed nearest each table speed.
            let at = |v: f64| {
                curve
                    .speeds_kmh
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - v).abs().total_cmp(&(b.1 - v).abs()))
                    .and_then(|(i, _)| curve.yaw_mode.get(i))
            };
            let zeta = |m: &crate::lti::Mode| {
                if m.oscillatory {
                    f(m.damping_ratio, 3)
                } else {
                    "real".to_string()
                }
            };
            if let (Some(a), Some(b)) = (at(lo), at(hi)) {
                trends.push(format!(
                    "{}, {}: f_n {} → {} Hz and ζ {} → {}",
                    c.frf.case,
                    curve.model.label(),
                    f(a.natural_frequency_hz, 3),
                    f(b.natural_frequency_hz, 3),
                    zeta(a),
                    zeta(b)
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
                    c.model.label(),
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
        concat!(
            "The yaw/side-slip mode from {} to {} km/h, followed by continuity over the sweep ",
            "(Figure 2i.1: at each speed the eigenvalues are assigned to the previous speed's by ",
            "the smallest squared distances, from the slowest oscillatory mode at {s1:.0} km/h ",
            "down; a stretch where the pair has split into two real eigenvalues is marked real, ",
            "without ζ): {}. {crit_text} The tyre-lag modes of the relaxation model are the fast ",
            "ones in the table."
        ),
        f(lo, 0),
        f(hi, 0),
        trends.join("; "),
        s1 = s1,
        crit_text = crit_text,
    ));
    Ok(s2i)
}

/// Table 2i.2: the modes of the roll models the FRF comparison selected, or the sentence
/// that none was selected.
fn roll_table(s2i: &mut Section, e: &EigenStudy) {
    if e.roll_rows.is_empty() {
        s2i.p("The FRF comparison (Table 2h.2) selected no roll model for any case, so the roll model's modes are not listed: the models above are the ones the data support.");
        return;
    }
    let mut rows = Vec::new();
    for r in &e.roll_rows {
        for (j, m) in r.modes.iter().enumerate() {
            let first = j == 0;
            rows.push(vec![
                if first { r.case.clone() } else { String::new() },
                match (first, r.relaxation) {
                    (false, _) => String::new(),
                    (true, true) => "roll + relaxation".into(),
                    (true, false) => "roll".into(),
                },
                if first {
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
                if m.oscillatory {
                    f(m.damping_ratio, 3)
                } else {
                    "real".into()
                },
                if r.roll_mode.as_ref() == Some(m) {
                    "roll".into()
                } else {
                    String::new()
                },
            ]);
        }
    }
    s2i.table(
        "Table 2i.2: eigenvalues of the roll model the FRF comparison selected (the roll mode is the one nearest √((K_φ − m_s g h)/I_xx)/2π)",
        &["case", "model", "speed [km/h]", "eigenvalue [1/s]", "f_n [Hz]", "ζ [-]", "mode"],
        rows,
    );
}
