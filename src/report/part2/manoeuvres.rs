//! 2j and 2k: the J-turn and the double lane change, both models against the measurement,
//! the ISO 7401 response times, what relaxation does to each prediction, and why the lane
//! change may be predicted less accurately than the J-turn.

use super::Part2;
use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, f};
use crate::study::all::CaseStudy;
use crate::study::manoeuvres::ManoeuvreStudy;
use crate::study::verdict::{Reason, RelaxEffect, RelaxVerdict};

/// The columns of Tables 2j.1 and 2k.1.
const HEAD: [&str; 6] = [
    "case",
    "model",
    "RMS error a_y [m/s²]",
    "fit a_y [%]",
    "RMS error r [rad/s]",
    "fit r [%]",
];

/// Sections 2j and 2k.
pub fn manoeuvres(s: &Part2) -> Result<[Section; 2]> {
    Ok([jturn(s.cases)?, lane_change(s.cases)?])
}

/// The rows of Table 2j.1 or 2k.1 of one case: each model against the measurement.
fn model_rows(m: &ManoeuvreStudy) -> Vec<Vec<String>> {
    let mut rows = vec![
        vec![
            "no relaxation".to_string(),
            f(m.rigid.ay.rms_error, 4),
            f(m.rigid.ay.fit_percent, 1),
            f(m.rigid.r.rms_error, 4),
            f(m.rigid.r.fit_percent, 1),
        ],
        vec![
            "relaxation".to_string(),
            f(m.relaxed.ay.rms_error, 4),
            f(m.relaxed.ay.fit_percent, 1),
            f(m.relaxed.r.rms_error, 4),
            f(m.relaxed.r.fit_percent, 1),
        ],
    ];
    rows.iter_mut().for_each(|r| r.insert(0, m.case.clone()));
    rows
}

pub fn fit_pair(m: &crate::study::manoeuvres::ModelMetrics) -> String {
    format!("{} / {}", f(m.ay.fit_percent, 1), f(m.r.fit_percent, 1))
}

pub fn relax_sentence(m: &ManoeuvreStudy) -> String {
    let e = &m.relaxation_effect;
    let change = |name: &str, effect: RelaxEffect, from: f64, to: f64| match effect {
        RelaxEffect::Raises => format!(
            "raises the {name} fit from {}% to {}%",
            f(from, 1),
            f(to, 1)
        ),
        RelaxEffect::Lowers => format!(
            "lowers the {name} fit from {}% to {}%",
            f(from, 1),
            f(to, 1)
        ),
        RelaxEffect::Same => format!("leaves the {name} fit at {}%", f(from, 1)),
    };
    let mut parts = vec![
        change(
            "a_y",
            e.fit[0],
            m.rigid.ay.fit_percent,
            m.relaxed.ay.fit_percent,
        ),
        change(
            "r",
            e.fit[1],
            m.rigid.r.fit_percent,
            m.relaxed.r.fit_percent,
        ),
    ];
    for (name, err, effect) in [
        ("a_y", e.ay_response_time_error_s, e.response_time_error[0]),
        ("r", e.r_response_time_error_s, e.response_time_error[1]),
    ] {
        if let (Some([a, b]), Some(effect)) = (err, effect) {
            parts.push(match effect {
                RelaxEffect::Lowers => format!(
                    "moves the {name} response time closer to the measured one (error {} s → {} s)",
                    f(a, 3),
                    f(b, 3)
                ),
                RelaxEffect::Raises => format!(
                    "moves the {name} response time away from the measured one (error {} s → {} s)",
                    f(a, 3),
                    f(b, 3)
                ),
                RelaxEffect::Same => {
                    format!("leaves the {name} response-time error at {} s", f(a, 3))
                }
            });
        }
    }
    let verdict = match e.verdict {
        RelaxVerdict::Improves => "improves the prediction",
        RelaxVerdict::Unchanged => "changes the prediction by less than 0.1 points",
        RelaxVerdict::DoesNotImprove => "does not improve the prediction",
        RelaxVerdict::Mixed => "improves one output and not the other",
    };
    format!(
        "{}: relaxation {verdict} — it {}.",
        m.case,
        and_list(&parts)
    )
}

/// The sentence of one number that makes the lane change harder to predict than the J-turn.
fn reason(r: Reason) -> String {
    match r {
        Reason::BeyondLinearRange { peak_ay, linear_range, jturn_peak_ay } => format!(
            "its peak |a_y| of {} m/s² lies beyond the {} m/s² linear range where C1 and C2 were fitted (the J-turn peaks at {} m/s²), so the tyres work where their force no longer grows linearly",
            f(peak_ay, 2),
            linear_range,
            f(jturn_peak_ay, 2)
        ),
        Reason::InsideLinearRange { peak_ay, linear_range } => format!(
            "its peak |a_y| of {} m/s² stays inside the {} m/s² linear range, so non-linearity explains little",
            f(peak_ay, 2),
            linear_range
        ),
        Reason::SpeedVaries { lane_percent, jturn_percent } => format!(
            "its speed varies by {}% (the J-turn's by {}%) while the model runs at one speed",
            f(lane_percent, 1),
            f(jturn_percent, 1)
        ),
        Reason::SteerBandwidth { lane_hz, jturn_hz, higher } => format!(
            "90% of its steering power lies below {} Hz against {} Hz for the J-turn{}",
            f(lane_hz, 2),
            f(jturn_hz, 2),
            if higher {
                ", so its input reaches the frequencies where the single-track model's phase errors matter"
            } else {
                ""
            }
        ),
    }
}

/// Section 2j.
fn jturn(cases: &[CaseStudy]) -> Result<Section> {
    let mut s2j = Section::new("2j", "J-turn");
    s2j.table(
        "Table 2j.1: J-turn, models against measurement",
        &HEAD,
        cases.iter().flat_map(|c| model_rows(&c.jturn)).collect(),
    );
    let mut rt_rows = Vec::new();
    for c in cases {
        for r in &c.jturn.response_times {
            let t = |x: Option<f64>, ci: Option<[f64; 2]>| match (x, ci) {
                (Some(v), Some(ci)) => crate::study::derived::with_interval(v, ci, 3),
                (Some(v), None) => f(v, 3),
                (None, _) => "-".to_string(),
            };
            rt_rows.push(vec![
                c.jturn.case.clone(),
                r.source.clone(),
                t(r.ay.response_time, r.response_time_ci95[0]),
                crate::study::wording::peak(
                    r.ay.peak,
                    r.peak_ci95[0],
                    r.overshooting_draws.map(|n| n[0]),
                ),
                t(r.r.response_time, r.response_time_ci95[1]),
                crate::study::wording::peak(
                    r.r.peak,
                    r.peak_ci95[1],
                    r.overshooting_draws.map(|n| n[1]),
                ),
            ]);
        }
    }
    s2j.table(
        &format!(
            "Table 2j.2: ISO 7401 response times [s] with 95% intervals (measured: sensor noise and the sampling period; models: {} draws of C1, C2, Izz and k) and peaks (peak response time and overshoot over the steady state; a response without overshoot has no peak)",
            crate::study::manoeuvres::RESPONSE_DRAWS
        ),
        &[
            "case",
            "record",
            "a_y response [s]",
            "a_y peak",
            "r response [s]",
            "r peak",
        ],
        rt_rows,
    );
    for c in cases {
        fig(&mut s2j, plot::sim::manoeuvre(&c.jturn))?;
    }
    s2j.p(format!(
        "The measured steering drives both models (Izz and k of 2h, holding {}) at {}; each record is first zeroed on its straight lead-in, since the models start at rest and a sensor zero would otherwise count as model error: {}. {}",
        super::cornering::held_c(cases),
        cases
            .first()
            .map(|c| c.jturn.speed.to_string())
            .unwrap_or_default(),
        cases
            .iter()
            .map(|c| format!(
                "{} {}",
                c.jturn.case,
                crate::study::wording::zeroing(c.jturn.zeros.as_ref())
            ))
            .collect::<Vec<_>>()
            .join("; "),
        cases
            .iter()
            .map(|c| relax_sentence(&c.jturn))
            .collect::<Vec<_>>()
            .join(" ")
    ));
    Ok(s2j)
}

/// Section 2k.
fn lane_change(cases: &[CaseStudy]) -> Result<Section> {
    let mut s2k = Section::new("2k", "Double lane change");
    s2k.table(
        "Table 2k.1: lane change, models against measurement",
        &HEAD,
        cases
            .iter()
            .flat_map(|c| model_rows(&c.lane_change))
            .collect(),
    );
    for c in cases {
        fig(&mut s2k, plot::sim::manoeuvre(&c.lane_change))?;
    }
    s2k.p(cases
        .iter()
        .map(|c| {
            format!(
                "{} (at the {}, which ranges {}-{} km/h; the record {})",
                relax_sentence(&c.lane_change).trim_end_matches('.'),
                c.lane_change.speed,
                f(crate::units::ms_to_kmh(c.lane_change.speed_min), 1),
                f(crate::units::ms_to_kmh(c.lane_change.speed_max), 1),
                crate::study::wording::zeroing(c.lane_change.zeros.as_ref())
            )
        })
        .collect::<Vec<_>>()
        .join(". ")
        + ".");
    s2k.table(
        "Table 2k.2: J-turn against lane change, fit % a_y / r, and the numbers that can explain a difference",
        &[
            "case",
            "J-turn no relax.",
            "J-turn relax.",
            "lane change no relax.",
            "lane change relax.",
            "peak |a_y| J / LC [m/s²]",
            "speed variation J / LC [%]",
            "90% steering power below J / LC [Hz]",
        ],
        cases
            .iter()
            .map(|c| {
                let k = &c.comparison;
                vec![
                    c.cornering.case.clone(),
                    fit_pair(&c.jturn.rigid),
                    fit_pair(&c.jturn.relaxed),
                    fit_pair(&c.lane_change.rigid),
                    fit_pair(&c.lane_change.relaxed),
                    format!("{} / {}", f(k.peak_ay[0], 2), f(k.peak_ay[1], 2)),
                    format!(
                        "{} / {}",
                        f(k.speed_variation_percent[0], 1),
                        f(k.speed_variation_percent[1], 1)
                    ),
                    format!("{} / {}", f(k.steer_f90_hz[0], 2), f(k.steer_f90_hz[1], 2)),
                ]
            })
            .collect(),
    );
    for c in cases {
        let k = &c.comparison;
        let verdict = match k.verdict.worse {
            4 => "the lane change is predicted less accurately than the J-turn for both models and both outputs".to_string(),
            0 => "the lane change is predicted at least as accurately as the J-turn for both models and both outputs".to_string(),
            n => format!("the lane change is predicted less accurately than the J-turn in {n} of the 4 model/output pairs"),
        };
        let reasons: Vec<String> = k.verdict.reasons.iter().map(|r| reason(*r)).collect();
        // With no deficit to explain, the same numbers are what could have made it harder.
        let lead = if k.verdict.worse == 0 {
            "The numbers that could have made it harder: "
        } else {
            ""
        };
        s2k.p(format!("{}: {verdict}. {lead}{}.", c.cornering.case, {
            let mut r = and_list(&reasons);
            if lead.is_empty() {
                if let Some(first) = r.get(..1) {
                    r = first.to_uppercase() + &r[1..];
                }
            }
            r
        }));
    }
    Ok(s2k)
}
