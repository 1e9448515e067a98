//! 2i: the eigenvalues of both models against speed, the trend of the yaw/side-slip mode
//! and the critical speed, if any, in the swept range.

use super::Part2;
use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, f};
use crate::study::dynamics::{EigenStudy, ModeInterval};

/// Section 2i.
pub fn eigen(s: &Part2) -> Result<Section> {
    let cases = s.cases;
    let e = &s.eigen;
    let mut s2i = Section::new("2i", "Eigenvalues against speed");
    let mut rows = Vec::new();
    for r in &e.rows {
        for (j, m) in r.modes.iter().enumerate() {
            let band = r.intervals.get(j);
            let mut row = vec![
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
            ];
            row.extend(mode_cells(m, band));
            rows.push(row);
        }
    }
    let caption = format!(
        "Table 2i.1: eigenvalues, natural frequencies and damping ratios, with 95% intervals ({} draws of C1, C2, Izz and k)",
        e.draws
    );
    s2i.table(
        &caption,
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
    s2i.p(interval_text(e));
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
            // Rounded as the table's interval of the same mode allows (3 decimals for the
            // roll models, whose trend is not looked up in Table 2i.2).
            let band = |m: &crate::lti::Mode, v: f64| {
                let r = e.rows.iter().find(|r| {
                    r.case == curve.case
                        && !curve.model.roll()
                        && r.relaxation == curve.relaxation
                        && (r.speed_kmh - v).abs() < 1e-9
                })?;
                let dist = |x: &crate::lti::Mode| (x.re - m.re).hypot(x.im - m.im);
                let j = (0..r.modes.len())
                    .min_by(|a, b| dist(&r.modes[*a]).total_cmp(&dist(&r.modes[*b])))?;
                r.intervals.get(j).copied()
            };
            let digits = |ci: Option<[f64; 2]>| {
                ci.map_or(3, |c| {
                    crate::study::derived::decimals(0.5 * (c[1] - c[0]), 3).min(3)
                })
            };
            let fnat = |m: &crate::lti::Mode, v: f64| {
                let d = digits(band(m, v).map(|b| b.natural_frequency_hz));
                crate::study::derived::rounded(m.natural_frequency_hz, d)
            };
            let zeta = |m: &crate::lti::Mode, v: f64| {
                if m.oscillatory {
                    let d = digits(band(m, v).map(|b| b.damping_ratio));
                    crate::study::derived::rounded(m.damping_ratio, d)
                } else {
                    "real".to_string()
                }
            };
            if let (Some(a), Some(b)) = (at(lo), at(hi)) {
                trends.push(format!(
                    "{}, {}: f_n {} → {} Hz and ζ {} → {}",
                    c.frf.case,
                    curve.model.label(),
                    fnat(a, lo),
                    fnat(b, hi),
                    zeta(a, lo),
                    zeta(b, hi)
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

/// How the intervals of Tables 2i.1 and 2i.2 were drawn: jointly, or, for the cases whose fit
/// file keeps no joint distribution (older vdyn), with Izz, k independent of C1, C2.
fn interval_text(e: &EigenStudy) -> String {
    let joint = concat!(
        "C1, C2 and the fitted Izz and k drawn jointly (the fit moves Izz and k with the C1, C2 ",
        "it holds so as to keep the measured response: their covariance with C1, C2 is the ",
        "propagation of C's interval through the fit; the fit files keep it as ",
        "[yaw_inertia.joint] and [relaxation.joint]), ",
        "C1, C2 normal, Izz and k log-normal with the widths of their intervals"
    );
    let how = if e.drawn_independently.is_empty() {
        format!("{joint}.")
    } else {
        format!(
            "{joint}; for {} the fit file keeps no joint distribution, so Izz and k are drawn independently of C1, C2, which errs on the wide side.",
            and_list(&e.drawn_independently)
        )
    };
    format!(
        concat!(
            "The intervals of Table 2i.1 are the 2.5% and 97.5% percentiles of each mode over {} ",
            "draws of the parameters (sampling rather than the delta method, since near the speed ",
            "where a pair splits into two real eigenvalues f_n and ζ are not smooth in the ",
            "parameters; where both apply they agree): {} Each number is rounded to two ",
            "significant digits of its interval's half-width."
        ),
        e.draws, how
    )
}

/// The eigenvalue, f_n and ζ cells of mode `m` with its interval `band`, if any.
fn mode_cells(m: &crate::lti::Mode, band: Option<&ModeInterval>) -> [String; 3] {
    let iv = crate::study::derived::with_interval;
    let nan = [f64::NAN; 2];
    [
        if m.oscillatory {
            format!(
                "{} ± {}i",
                iv(m.re, band.map_or(nan, |b| b.re), 3),
                iv(m.im, band.map_or(nan, |b| b.im), 3)
            )
        } else {
            iv(m.re, band.map_or(nan, |b| b.re), 3)
        },
        iv(
            m.natural_frequency_hz,
            band.map_or(nan, |b| b.natural_frequency_hz),
            3,
        ),
        match band {
            Some(b) if m.oscillatory && b.oscillatory_share < 1.0 => format!(
                "{} (real in {}% of the draws)",
                iv(m.damping_ratio, b.damping_ratio, 3),
                f(100.0 * (1.0 - b.oscillatory_share), 0)
            ),
            Some(b) if m.oscillatory => iv(m.damping_ratio, b.damping_ratio, 3),
            None if m.oscillatory => f(m.damping_ratio, 3),
            Some(b) if b.oscillatory_share > 0.0 => format!(
                "real (a pair in {}% of the draws)",
                f(100.0 * b.oscillatory_share, 0)
            ),
            _ => "real".into(),
        },
    ]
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
            let [c1, c2, c3] = mode_cells(m, r.intervals.get(j));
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
                c1,
                c2,
                c3,
                if r.roll_mode.as_ref() == Some(m) {
                    "roll".into()
                } else {
                    String::new()
                },
            ]);
        }
    }
    s2i.table(
        &format!(
            "Table 2i.2: eigenvalues of the roll model the FRF comparison selected (the roll mode is the one nearest √((K_φ − m_s g h)/I_xx)/2π){}",
            if e.roll_rows.iter().all(|r| r.intervals.is_empty()) {
                ", without intervals: the fit file keeps no joint distribution of the roll fit's parameters"
            } else {
                ", with 95% intervals from joint draws of C1, C2 and the roll fit's parameters (Izz, k, K_φ, D_φ, e1 where fitted)"
            }
        ),
        &["case", "model", "speed [km/h]", "eigenvalue [1/s]", "f_n [Hz]", "ζ [-]", "mode"],
        rows,
    );
}
