//! 2+, beyond the exercise (synthetic data only): the identified values and sensor offsets
//! against the truth the proving ground recorded, and the coverage of the intervals.

use super::Part2;
use crate::report::document::Section;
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
                size; whether it is noise or a bias of the linear model on the nonlinear reference vehicle \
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

/// The rows of Table 2+.1: every case's identified values and offsets against the truth.
fn truth_rows(s: &Part2) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for c in s.cases {
        let Some(tr) = s.provenance.truth.get(&c.cornering.case) else {
            continue;
        };
        let ch = c.cornering.chosen();
        let dev = |x: f64, t: f64| format!("{:+.1}%", 100.0 * (x / t - 1.0));
        let inside = |v: &Interval, t: f64| TruthCover::of(v.ci95, t).word();
        for (name, v, truth) in [
            ("C1 [N/rad]", ch.c1, tr.c1),
            ("C2 [N/rad]", ch.c2, tr.c2),
            (
                "Izz (relaxation model) [kg m²]",
                c.frf.izz_relaxed(),
                tr.izz,
            ),
            ("k [N/m]", c.frf.k(), tr.k),
        ] {
            rows.push(vec![
                c.cornering.case.clone(),
                name.to_string(),
                format!("{:.4e}", v.value),
                format!("[{:.4e}, {:.4e}]", v.ci95[0], v.ci95[1]),
                format!("{truth:.4e}"),
                dev(v.value, truth),
                inside(&v, truth).into(),
            ]);
        }
        // The sensor offsets: 2c's free intercepts (with intervals) and the zeros of the
        // J-turn's straight lead-in (2j), against the offsets the proving ground added.
        let off = |k: &str| tr.sensor_offsets.get(k).copied();
        let mut offset_rows: Vec<(&str, f64, Option<Interval>, Option<f64>)> = Vec::new();
        if let Some(o) = ch.steer_offset {
            offset_rows.push((
                "δ_s offset, 2c intercept [rad]",
                o.value,
                Some(o),
                off("delta_s"),
            ));
        }
        if let Some(o) = ch.beta_offset {
            offset_rows.push((
                "β offset, 2c intercept [rad]",
                o.value,
                Some(o),
                off("beta"),
            ));
        }
        if let Some(z) = c.jturn.zeros {
            offset_rows.push((
                "δ_s zero, J-turn lead-in [rad]",
                z.delta_s,
                None,
                off("delta_s"),
            ));
            offset_rows.push(("a_y zero, J-turn lead-in [m/s²]", z.ay, None, off("ay")));
            offset_rows.push(("r zero, J-turn lead-in [rad/s]", z.r, None, off("r")));
        }
        for (name, value, iv95, truth) in offset_rows {
            let Some(truth) = truth else { continue };
            rows.push(vec![
                c.cornering.case.clone(),
                name.to_string(),
                format!("{value:.4e}"),
                iv95.map_or("–".into(), |v| {
                    format!("[{:.4e}, {:.4e}]", v.ci95[0], v.ci95[1])
                }),
                format!("{truth:.4e}"),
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
        "Every interval contains the noise-free target as often as a 95% interval should (no count lies in the binomial distribution's lower 2.5% tail): they measure the noise honestly, and the shortfall against the truth is the bias of the last column, of the linear model, not noise.".to_string()
    } else {
        format!("These intervals contain the noise-free target less often than a 95% interval may (a count in \
            the binomial distribution's lower 2.5% tail), so they are too narrow: {}. The others measure \
            the noise honestly, and their shortfall against the truth is the bias of the last column, of \
            the linear model, not noise.", narrow.join(", "))
    };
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
            "The small-signal C1, C2 on a further proving-ground car, {} ({}), over {} seeds.",
            car.car, car.about, car.table.seeds
        ));
        t.table(
            &format!(
                "Table 2+.2 ({}): coverage of the small-signal C1, C2",
                car.car
            ),
            &COVERAGE_HEAD,
            coverage_rows(&car.table),
        );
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
