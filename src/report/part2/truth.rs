//! 2+, beyond the exercise (synthetic data only): the identified values and sensor offsets
//! against the truth the proving ground recorded, and the coverage of the intervals.

use super::Part2;
use crate::report::document::Section;
use crate::report::text::{interval_decimals, plain, sig_decimals};
use crate::stats::Interval;
use crate::study::verdict::TruthCover;

/// Section 2+.
pub fn truth(s: &Part2) -> Section {
    let mut t = Section::new(
        "2+",
        "Beyond the exercise: identified values against the truth of the synthetic data",
    );
    let rows = truth_rows(s);
    t.p(format!(
        "The synthetic data record the reference vehicle's effective linear parameters (C1, C2 at the \
            static axle loads, Izz, k) and the constant offsets added to its sensors. The intervals are \
            the default ones. {} The offsets are estimated twice: as the intercepts of 2c, which also carry \
            the accelerometer's offset Δ (every run slides along the fitted lines, moving the δ_s intercept \
            by −i_s·η·Δ and the β intercept by +m·a/(l·C2)·Δ), and as the channels' means on the J-turn's \
            straight lead-in (2j), which see each sensor alone.",
        if s.provenance.coverage.is_some() {
            "Where the truth of C1, C2, Izz or k lies outside an interval, the coverage study below tells noise from bias."
        } else {
            "Where the truth of C1, C2, Izz or k lies outside an interval, the deviation column gives its \
                size; whether it is noise or a bias of the estimator on the nonlinear reference vehicle \
                cannot be told from one data set (the bundled proving ground has a coverage study, data/coverage.toml; \
                this folder has none)."
        }
    ));
    t.table(
        "Table 2+.1: identified against true values",
        &[
            "case",
            "parameter",
            "identified",
            "95% interval",
            "truth",
            "deviation",
            "truth inside",
        ],
        rows,
    );
    if let Some(cov) = &s.provenance.coverage {
        coverage(&mut t, cov);
    }
    t
}

/// A sensor-offset row of Table 2+.1: name, estimate, its interval (if any), the truth (if
/// recorded) and the display scale.
type OffsetRow<'a> = (&'a str, f64, Option<Interval>, Option<f64>, f64);

/// The rows of Table 2+.1: every case's identified values and offsets against the truth.
fn truth_rows(s: &Part2) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for c in s.cases {
        let Some(tr) = s.provenance.truth.get(&c.cornering.case) else {
            continue;
        };
        let ch = c.cornering.chosen();
        let dev = |x: f64, t: f64| format!("{:+.2}%", 100.0 * (x / t - 1.0));
        let inside = |v: &Interval, t: f64| TruthCover::of(v.ci95, t).word();
        let held = c.frf.stiffness.source.short();
        let izz_name = format!("Izz (relaxation model, {held} C) [kg m²]");
        let k_name = format!("k ({held} C) [kN/m]");
        // Plain numbers in the unit of the row (kN for the stiffnesses), rounded where two significant digits of the interval's half-width end;
        // the truth at the same decimal place, so the two columns compare digit by digit.
        for (name, v, truth, scale) in [
            ("C1, secant of 2c [kN/rad]", ch.c1, tr.c1, 1e-3),
            ("C2, secant of 2c [kN/rad]", ch.c2, tr.c2, 1e-3),
            (
                "C1, small-signal [kN/rad]",
                c.axle.small_signal[0],
                tr.c1,
                1e-3,
            ),
            (
                "C2, small-signal [kN/rad]",
                c.axle.small_signal[1],
                tr.c2,
                1e-3,
            ),
            (izz_name.as_str(), c.frf.izz_relaxed(), tr.izz, 1.0),
            (k_name.as_str(), c.frf.k(), tr.k, 1e-3),
        ] {
            let [lo, hi] = v.ci95.map(|x| x * scale);
            let d = interval_decimals(v.value * scale, [lo, hi]);
            rows.push(vec![
                c.cornering.case.clone(),
                name.to_string(),
                plain(v.value * scale, d),
                format!("[{}, {}]", plain(lo, d), plain(hi, d)),
                plain(truth * scale, d),
                dev(v.value, truth),
                inside(&v, truth).into(),
            ]);
        }
        // The sensor offsets: 2c's free intercepts (with intervals) and the zeros of the
        // J-turn's straight lead-in (2j), against the offsets the proving ground added, in SI
        // units (scale 1).
        let off = |k: &str| tr.sensor_offsets.get(k).copied();
        let mut offset_rows: Vec<OffsetRow> = Vec::new();
        if let Some(o) = ch.steer_offset {
            offset_rows.push((
                "δ_s offset, 2c intercept [rad]",
                o.value,
                Some(o),
                off("delta_s"),
                1.0,
            ));
        }
        if let Some(o) = ch.beta_offset {
            offset_rows.push((
                "β offset, 2c intercept [rad]",
                o.value,
                Some(o),
                off("beta"),
                1.0,
            ));
        }
        if let Some(z) = c.jturn.zeros {
            offset_rows.push((
                "δ_s zero, J-turn lead-in [rad]",
                z.delta_s,
                None,
                off("delta_s"),
                1.0,
            ));
            offset_rows.push((
                "a_y zero, J-turn lead-in [m/s²]",
                z.ay,
                None,
                off("ay"),
                1.0,
            ));
            offset_rows.push(("r zero, J-turn lead-in [rad/s]", z.r, None, off("r"), 1.0));
        }
        for (name, value, iv95, truth, scale) in offset_rows {
            let Some(truth) = truth else { continue };
            // With an interval: its half-width sets the digits; without: three significant
            // digits of the estimate.
            let d = match iv95 {
                Some(v) => interval_decimals(value * scale, v.ci95.map(|x| x * scale)),
                None => sig_decimals(value * scale, 3),
            };
            rows.push(vec![
                c.cornering.case.clone(),
                name.to_string(),
                plain(value * scale, d),
                iv95.map_or("–".into(), |v| {
                    format!(
                        "[{}, {}]",
                        plain(v.ci95[0] * scale, d),
                        plain(v.ci95[1] * scale, d)
                    )
                }),
                plain(truth * scale, d),
                if truth != 0.0 {
                    dev(value, truth)
                } else {
                    "–".into()
                },
                iv95.map_or("–".into(), |v| inside(&v, truth).to_string()),
            ]);
        }
    }
    rows
}

/// The coverage study of the default intervals: its verdict and Table 2+.2.
fn coverage(t: &mut Section, cov: &crate::study::coverage::CoverageTable) {
    let n_seeds = cov.seeds;
    let narrow: Vec<String> = cov
        .too_narrow()
        .into_iter()
        .map(|r| {
            format!(
                "{} {} ({}/{})",
                r.case, r.parameter, r.covers_target, n_seeds
            )
        })
        .collect();
    let verdict = if narrow.is_empty() {
        "Every interval contains the noise-free target as often as a 95% interval should (no count lies in the binomial distribution's lower 2.5% tail): they measure the noise honestly.".to_string()
    } else {
        format!("These intervals contain the noise-free target less often than a 95% interval may (a count in \
            the binomial distribution's lower 2.5% tail), so they are too narrow: {}. The others measure \
            the noise honestly.", narrow.join(", "))
    };
    let verdict = format!(
        "{verdict} {} {}",
        shortfall_sentence(cov),
        targets_sentence(cov)
    );
    t.p(format!("Coverage of the default intervals over {} seeds of this proving ground (data/coverage.toml, \
        written by `cargo run --release --example coverage`): how often they contain the truth, and \
        how often they contain the target that the same pipeline reaches on noise-free data of the \
        same vehicle. The last column is that target's bias against the truth. {verdict}", cov.seeds));
    t.table(
        "Table 2+.2: coverage of the default 95% intervals",
        &COVERAGE_HEAD,
        coverage_rows(cov),
    );
    for car in &cov.other_cars {
        t.p(format!(
            "The small-signal C1, C2 and the chain's Izz, k on a further proving-ground car, {} ({}), over {} seeds. {} {}",
            car.car,
            car.about,
            car.table.seeds,
            shortfall_sentence(&car.table),
            targets_sentence(&car.table)
        ));
        t.table(
            &format!(
                "Table 2+.2 ({}): coverage of the small-signal C1, C2 and the chain's Izz, k",
                car.car
            ),
            &COVERAGE_HEAD,
            coverage_rows(&car.table),
        );
    }
}

/// Which rows miss the truth although their intervals are honest, and by how much: the bias
/// of the noise-free fit, from the numbers.
fn shortfall_sentence(cov: &crate::study::coverage::CoverageTable) -> String {
    use crate::study::coverage::TruthShortfall;
    let biased: Vec<String> = cov
        .rows
        .iter()
        .filter_map(|r| match TruthShortfall::of(r, cov.seeds) {
            TruthShortfall::Bias { percent } => Some(format!(
                "{} {} ({}/{}, {:+.2}%)",
                r.case, r.parameter, r.covers_truth, cov.seeds, percent
            )),
            TruthShortfall::None | TruthShortfall::TooNarrow => None,
        })
        .collect();
    if biased.is_empty() {
        "Where an honest interval contains the noise-free target, it contains the truth as often as a 95% interval may.".into()
    } else {
        format!(
            "These contain the noise-free target as they should but the truth too rarely: the estimate lies off the truth even without noise, by the bias in the last column, which their intervals do not include: {}.",
            biased.join(", ")
        )
    }
}

/// The targets of the small-signal C1, C2 and the chain's Izz, k: met or missed, with the
/// numbers.
fn targets_sentence(cov: &crate::study::coverage::CoverageTable) -> String {
    use crate::study::coverage::{Targets, BIAS_TARGET_PERCENT, TRUTH_COVER_TARGET};
    let rows: Vec<_> = cov.rows.iter().filter(|r| r.has_targets()).collect();
    if rows.is_empty() {
        return String::new();
    }
    let missed: Vec<String> = rows
        .iter()
        .filter_map(|r| {
            let t = Targets::of(r, cov.seeds);
            let mut why = Vec::new();
            if !t.coverage_met {
                why.push(format!("truth in {}/{}", r.covers_truth, cov.seeds));
            }
            if !t.bias_met {
                why.push(format!("bias {:+.2}%", r.bias_percent));
            }
            (!t.met()).then(|| format!("{} {} ({})", r.case, r.parameter, why.join(", ")))
        })
        .collect();
    let head = format!(
        "Targets for the small-signal C1, C2 and the chain's Izz, k: the truth inside in at least {:.0}% of the seeds and the bias within ±{BIAS_TARGET_PERCENT}%",
        100.0 * TRUTH_COVER_TARGET
    );
    if missed.is_empty() {
        format!("{head}: met by all {} rows.", rows.len())
    } else {
        format!(
            "{head}: met by {} of {} rows; missed by {}.",
            rows.len() - missed.len(),
            rows.len(),
            missed.join(", ")
        )
    }
}

const COVERAGE_HEAD: [&str; 6] = [
    "case",
    "parameter",
    "mean half-width",
    "covers the truth",
    "covers the noise-free target",
    "bias: target vs truth",
];

/// The rows of a coverage table.
fn coverage_rows(cov: &crate::study::coverage::CoverageTable) -> Vec<Vec<String>> {
    let n = cov.seeds as f64;
    let count = |k: usize| format!("{}/{} ({:.0}%)", k, cov.seeds, 100.0 * k as f64 / n);
    cov.rows
        .iter()
        .map(|r| {
            vec![
                r.case.clone(),
                r.parameter.clone(),
                format!("±{:.2}%", r.mean_half_width_percent),
                count(r.covers_truth),
                count(r.covers_target),
                format!("{:+.2}%", r.bias_percent),
            ]
        })
        .collect()
}
