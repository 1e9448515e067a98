//! 2l, beyond the exercise: the axle characteristics fitted to the steady-state runs, the
//! small-signal cornering stiffness, and the nonlinear single-track model in the manoeuvres.

use super::{row, Part2};
use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{f, fill, iv};
use crate::study::verdict::LaneFit;

/// Section 2l.
pub fn nonlinear(s: &Part2, head: &[&str]) -> Result<Section> {
    let cases = s.cases;
    let mut sec = Section::new(
        "2l",
        "Beyond the exercise: axle characteristics and a nonlinear single-track model",
    );
    sec.p(fill(
        include_str!("nonlinear_method.md"),
        &[
            (
                "window_ay_max",
                &crate::ident::small_signal::WINDOW_AY_MAX.to_string(),
            ),
            ("held_c", &super::cornering::held_c(cases)),
        ],
    ));
    sec.eq(
        "Fy = D sin(C atan(Bα − E(Bα − atan Bα))),   C_α = B·C·D",
        r"F_y = D \sin\left(C \arctan\left(B\alpha - E\,(B\alpha - \arctan B\alpha)\right)\right), \quad C_\alpha = B C D",
    );
    let axle_row = |label: &str, i: usize| {
        row(label, cases, move |c| {
            let a = &c.axle.axles[i];
            format!(
                "{} (AIC {} vs {}), R² {}",
                a.chosen.label(),
                f(a.best().aic, 1),
                f(
                    a.aic(if a.chosen == crate::ident::axle::CurveKind::MagicFormula {
                        crate::ident::axle::CurveKind::Brush
                    } else {
                        crate::ident::axle::CurveKind::MagicFormula
                    }),
                    1
                ),
                f(a.best().r2, 5)
            )
        })
    };
    sec.table(
        "Table 2l.1: axle characteristics and small-signal stiffness",
        head,
        vec![
            axle_row("front axle: chosen (AIC chosen vs other), R²", 0),
            axle_row("rear axle: chosen (AIC chosen vs other), R²", 1),
            row("small-signal C1, 95% [N/rad]", cases, |c| {
                iv(&c.axle.small_signal[0], 0)
            }),
            row("small-signal C2, 95% [N/rad]", cases, |c| {
                iv(&c.axle.small_signal[1], 0)
            }),
            row(
                "small-signal window front / rear: runs, up to |a_y| [m/s²]",
                cases,
                |c| {
                    let w = |e: &crate::ident::small_signal::SmallSignalFit| {
                        format!("{}, {}", e.chosen.runs, f(e.chosen.max_abs_ay, 2))
                    };
                    format!("{} / {}", w(&c.axle.detail.front), w(&c.axle.detail.rear))
                },
            ),
            row(
                "model form in the interval C1 / C2 [% of the variance]",
                cases,
                |c| {
                    format!(
                        "{:.0} / {:.0}",
                        100.0 * c.axle.detail.front.model_form_share,
                        100.0 * c.axle.detail.rear.model_form_share
                    )
                },
            ),
            row(
                "chosen characteristic's tangent against the small-signal C1 / C2 [%]",
                cases,
                |c| {
                    format!(
                        "{:+.1} / {:+.1}",
                        c.axle.characteristic_vs_small_signal_percent[0],
                        c.axle.characteristic_vs_small_signal_percent[1]
                    )
                },
            ),
            row("secant C1 / C2 of 2c [N/rad]", cases, |c| {
                format!(
                    "{} / {}",
                    f(c.axle.secant[0].value, 0),
                    f(c.axle.secant[1].value, 0)
                )
            }),
            row("small-signal against secant C1 / C2 [%]", cases, |c| {
                format!(
                    "{:+.1} / {:+.1}",
                    c.axle.tangent_vs_secant_percent[0], c.axle.tangent_vs_secant_percent[1]
                )
            }),
            row("saturation visible front / rear", cases, |c| {
                let y = |b: bool| if b { "yes" } else { "no" };
                format!(
                    "{} / {}",
                    y(c.axle.axles[0].saturation_visible),
                    y(c.axle.axles[1].saturation_visible)
                )
            }),
        ],
    );
    for c in cases {
        fig(&mut sec, plot::cornering::handling_diagram(&c.axle))?;
        fig(&mut sec, plot::cornering::axle_curves(&c.axle))?;
        for w in &c.axle.warnings {
            sec.p(format!("Warning ({}): {w}.", c.axle.case));
        }
    }
    sec.table(
        "Table 2l.2: fit % a_y / r of the linear relaxation model and of the nonlinear model (with relaxation) at constant and at measured speed",
        &["case", "manoeuvre", "linear", "nonlinear, constant speed", "nonlinear, measured speed"],
        cases
            .iter()
            .flat_map(|c| {
                [("J-turn", &c.jturn_nonlinear), ("lane change", &c.lane_nonlinear)].map(|(n, r)| {
                    vec![
                        c.cornering.case.clone(),
                        n.to_string(),
                        format!("{} / {}", f(r.ay_fit[0], 1), f(r.r_fit[0], 1)),
                        format!("{} / {}", f(r.ay_fit[1], 1), f(r.r_fit[1], 1)),
                        format!("{} / {}", f(r.ay_fit[2], 1), f(r.r_fit[2], 1)),
                    ]
                })
            })
            .collect(),
    );
    let parts: Vec<String> = cases
        .iter()
        .map(|c| {
            let g = &c.lane_gap;
            let (gap, nonlin, speed, left) = (
                g.linear_gap,
                g.from_nonlinearity,
                g.from_speed_variation,
                g.remaining_gap,
            );
            format!(
                "{}: the linear model's a_y fit is {} points {} in the lane change than in the J-turn; the non-linear characteristics change the lane change's fit by {:+.1} points and following the measured speed by {:+.1} more, {}",
                c.cornering.case,
                f(gap.abs(), 2),
                c.lane_gap_sides.linear.word(),
                nonlin,
                speed,
                match c.lane_gap_sides.remaining {
                    LaneFit::Lower => format!("leaving the nonlinear model's lane change {} points below its J-turn", f(left, 1)),
                    LaneFit::Higher => format!("after which the nonlinear model fits the lane change {} points better than its J-turn", f(-left, 1)),
                }
            )
        })
        .collect();
    sec.p(format!("{}.", parts.join("; ")));
    Ok(sec)
}
