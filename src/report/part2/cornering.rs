//! 2c-2e: cornering stiffness from the steady-state circular test (both formulations),
//! the understeer gradient with its verdict per case and the changes between cases, and the
//! yaw-velocity gain.

use super::{row, Part2};
use crate::error::Result;
use crate::ident::cornering::Formulation;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{and_list, ci, f, fill, iv};
use crate::study::all::CaseStudy;
use crate::study::cornering::Steer;
use crate::study::wording::with_interval;

pub fn gof_rows(cases: &[CaseStudy], pick: fn(&CaseStudy) -> &Formulation) -> Vec<Vec<String>> {
    vec![
        row("C1 [N/rad], default 95%", cases, |c| iv(&pick(c).c1, 0)),
        row("C2 [N/rad], default 95%", cases, |c| iv(&pick(c).c2, 0)),
        row("C1 / C2 noise-only 95%", cases, |c| {
            let u = &pick(c).uncertainty;
            format!("{} / {}", ci(u[0].noise.ci95, 0), ci(u[1].noise.ci95, 0))
        }),
        row("default interval from", cases, |c| {
            pick(c).uncertainty[0].default_kind.clone()
        }),
        row("correlation C1-C2", cases, |c| {
            f(pick(c).correlation_c1_c2, 3)
        }),
        row("η [deg/g], default 95%", cases, |c| {
            iv(&pick(c).understeer_gradient_deg_per_g, 3)
        }),
        row("reduced χ² (s²)", cases, |c| f(pick(c).fit.s2, 2)),
        row("R² steering / side slip", cases, |c| {
            format!("{} / {}", f(pick(c).r2_steer, 4), f(pick(c).r2_beta, 4))
        }),
        row("RMS residual δ_s / β [deg]", cases, |c| {
            format!(
                "{} / {}",
                f(pick(c).rms_steer.to_degrees(), 3),
                f(pick(c).rms_beta.to_degrees(), 4)
            )
        }),
        row("offsets δ_s / β [deg]", cases, |c| {
            match (pick(c).steer_offset, pick(c).beta_offset) {
                (Some(a), Some(b)) => format!(
                    "{} / {}",
                    f(a.value.to_degrees(), 3),
                    f(b.value.to_degrees(), 4)
                ),
                _ => "fixed at 0".into(),
            }
        }),
        row("points, dof, s²", cases, |c| {
            let x = &pick(c).fit;
            format!("{}, {}, {}", x.n, x.dof, f(x.s2, 2))
        }),
        row("data range used", cases, |c| {
            let r = &c.cornering.result;
            format!(
                "a_y {}-{} m/s², runs {:?}",
                r.options.ay_min, r.options.ay_max, r.runs_used
            )
        }),
        row("QP vs argmin", cases, |c| {
            crate::report::text::sci(pick(c).qp_argmin_difference, 2)
        }),
    ]
}

/// Section 2c.
pub fn stiffness(s: &Part2, head: &[&str]) -> Result<Section> {
    let cases = s.cases;
    let mut s2c = Section::new(
        "2c",
        "Cornering stiffness from the steady-state circular test",
    );
    s2c.eq(
        "δ_s/i_s = l/R + c_δ + (m/l)(b/C1 − a/C2)·a_y",
        r"\frac{\delta_s}{i_s} = \frac{l}{R} + c_\delta + \frac{m}{l}\left(\frac{b}{C_1} - \frac{a}{C_2}\right) a_y",
    );
    s2c.eq(
        "β = b/R + c_β − (m·a/(l·C2))·a_y",
        r"\beta = \frac{b}{R} + c_\beta - \frac{m\,a}{l\,C_2}\, a_y",
    );
    let o = &s.options.cornering;
    s2c.p(fill(
        include_str!("cornering_method.md"),
        &[
            ("ay_min", &o.ay_min.to_string()),
            ("ay_max", &o.ay_max.to_string()),
        ],
    ));
    s2c.table(
        "Table 2c.1: goodness of fit, free intercepts (default)",
        head,
        gof_rows(cases, |c| &c.cornering.result.free),
    );
    s2c.table(
        "Table 2c.2: goodness of fit, fixed intercepts (exercise)",
        head,
        gof_rows(cases, |c| &c.cornering.result.fixed),
    );
    for c in cases {
        let cs = &c.cornering;
        let n = &cs.case;
        fig(
            &mut s2c,
            plot::cornering::steady_state(cs, false, &format!("Figure 2c.1 ({n})")),
        )?;
        fig(
            &mut s2c,
            plot::cornering::steady_state(cs, true, &format!("Figure 2c.2 ({n})")),
        )?;
        fig(
            &mut s2c,
            plot::cornering::residuals(cs, &format!("Figure 2c.3 ({n})")),
        )?;
        let fch = cs.chosen();
        let dep = match &cs.departure {
            Some(d) => format!(
                "Inside the fitted range the steering-wheel residuals stay within {} deg; beyond it the measured steering departs from the linear model by up to {} deg at |a_y| = {} m/s² ({} than the model: {}).",
                f(d.inside_max_deg, 2),
                f(d.residual_deg, 2),
                f(d.ay, 2),
                if d.residual_deg > 0.0 { "more steering" } else { "less steering" },
                if d.residual_deg > 0.0 { "the understeer grows towards the limit, as the tyres' load sensitivity and saturation let the front axle lose stiffness first" } else { "the car becomes less understeering towards the limit, the rear axle losing stiffness first" }
            ),
            None => format!(
                "No run lies beyond the fitted range (highest |a_y| {} m/s²): the data say nothing about the non-linear range.",
                f(cs.result.runs.iter().map(|m| m.ay.abs()).fold(0.0, f64::max), 2)
            ),
        };
        let ss = &c.axle.small_signal;
        s2c.p(format!(
            "{n}: C1 = {} kN/rad, C2 = {} kN/rad (the linear-range secant, as the exercise asks); the small-signal tangent of the same runs (2l) is C1 = {} kN/rad, C2 = {} kN/rad ({:+.2}% / {:+.2}% against the secant). {dep}",
            f(fch.c1.value / 1e3, 1),
            f(fch.c2.value / 1e3, 1),
            f(ss[0].value / 1e3, 1),
            f(ss[1].value / 1e3, 1),
            c.axle.tangent_vs_secant_percent[0],
            c.axle.tangent_vs_secant_percent[1]
        ));
        for w in &cs.warnings {
            s2c.p(format!("Warning ({n}): {w}."));
        }
    }
    s2c.p(format!(
        "Which C1, C2 the items after 2e hold: the FRF fits of 2f-2h (every model), the eigenvalues of 2i, the manoeuvres of 2j-2k and the time-domain fits of 2m take {}, with its covariance propagated into their intervals; 2c-2e use the secant above.",
        held_c(cases)
    ));
    Ok(s2c)
}

/// The C1, C2 the dynamic chain of each case holds, in words with their values:
/// "the small-signal C1, C2 (unloaded 111.0 / 86.7 kN/rad, loaded …)", or per case when the
/// sources differ.
pub fn held_c(cases: &[CaseStudy]) -> String {
    let values = |c: &CaseStudy| {
        let h = &c.frf.stiffness;
        format!(
            "{} {} / {} kN/rad",
            c.cornering.case,
            f(h.c1.value / 1e3, 1),
            f(h.c2.value / 1e3, 1)
        )
    };
    let one = cases
        .windows(2)
        .all(|w| w[0].frf.stiffness.source == w[1].frf.stiffness.source);
    match cases.first() {
        None => "no C1, C2 (no case)".into(),
        Some(c0) if one => format!(
            "{} ({})",
            c0.frf.stiffness.source.word(),
            cases.iter().map(values).collect::<Vec<_>>().join(", ")
        ),
        Some(_) => cases
            .iter()
            .map(|c| format!("{}: {}", values(c), c.frf.stiffness.source.word()))
            .collect::<Vec<_>>()
            .join("; "),
    }
}

/// Section 2d.
pub fn understeer(s: &Part2, head: &[&str]) -> Section {
    let cases = s.cases;
    let mut s2d = Section::new("2d", "Understeer gradient");
    s2d.eq(
        "η = (m/l)·(b/C1 − a/C2)   [rad per m/s², front wheel];   v_ch = √(l/η) (understeer),   v_crit = √(−l/η) (oversteer)",
        r"\eta = \frac{m}{l}\left(\frac{b}{C_1} - \frac{a}{C_2}\right), \quad v_{ch} = \sqrt{l/\eta}\ (\eta > 0), \quad v_{crit} = \sqrt{-l/\eta}\ (\eta < 0)",
    );
    let tol = cases
        .first()
        .map(|c| c.cornering.neutral_tolerance_deg_per_g)
        .unwrap_or(0.0);
    s2d.table(
        &format!("Table 2d.1: understeer gradient (neutral within ±{tol} deg/g)"),
        head,
        vec![
            row("η [deg/g], 95%", cases, |c| {
                iv(&c.cornering.chosen().understeer_gradient_deg_per_g, 3)
            }),
            row("η [rad/(m/s²)]", cases, |c| {
                crate::report::text::sig(c.cornering.chosen().understeer_gradient.value, 4)
            }),
            row("verdict", cases, |c| c.cornering.verdict.word().to_string()),
            row("characteristic / critical speed [km/h]", cases, |c| {
                c.cornering.special_speed.cell()
            }),
        ],
    );
    let verdicts: Vec<String> = cases
        .iter()
        .map(|c| {
            let e = c.cornering.chosen().understeer_gradient_deg_per_g;
            let why = match c.cornering.verdict {
                Steer::Understeer => format!("η = {} deg/g > +{tol}", f(e.value, 3)),
                Steer::Oversteer => format!("η = {} deg/g < −{tol}", f(e.value, 3)),
                Steer::Neutral => format!("|η| = {} deg/g ≤ {tol}", f(e.value.abs(), 3)),
            };
            let unsure = if c.cornering.verdict_range == [Steer::Oversteer, Steer::Understeer] {
                " (its interval spans both understeer and oversteer)"
            } else {
                ""
            };
            format!(
                "{} is {} ({why}){unsure}",
                c.cornering.case,
                c.cornering.verdict.adjective()
            )
        })
        .collect();
    let all_same = cases
        .windows(2)
        .all(|w| w[0].cornering.verdict == w[1].cornering.verdict);
    let lead = if all_same && cases.len() > 1 {
        format!("Every case is {}: ", cases[0].cornering.verdict.adjective())
    } else {
        String::new()
    };
    s2d.p(format!("{lead}{}.", and_list(&verdicts)));
    for ch in s.case_changes {
        let dir = ch.cg_shift.word();
        let load = |x: f64| {
            if x >= 0.0 {
                format!("rises by {}%", f(x, 0))
            } else {
                format!("falls by {}%", f(-x, 0))
            }
        };
        let closer = match &ch.closer_to_neutral {
            Some(n) => format!(
                "{n} is closer to neutral (the change's 95% interval is ±{} deg/g)",
                f(ch.eta_change_half_width_deg_per_g, 3)
            ),
            None => format!(
                "the two are equally close to neutral within the change's 95% interval of ±{} deg/g",
                f(ch.eta_change_half_width_deg_per_g, 3)
            ),
        };
        s2d.p(format!(
            "From {} to {} the CG moves {} m {dir}, the rear axle load {} and the front axle load {}: C1 changes by {:+.0}%, C2 by {:+.0}% (load-dependent cornering stiffness), and the understeer gradient by {:+.3} deg/g — {closer}.",
            ch.from,
            ch.to,
            f(ch.cg_shift.distance_m(), 3),
            load(ch.rear_axle_load_change_percent),
            load(ch.front_axle_load_change_percent),
            ch.c1_change_percent,
            ch.c2_change_percent,
            ch.eta_change_deg_per_g
        ));
    }
    s2d
}

/// Section 2e.
pub fn yaw_gain(s: &Part2) -> Result<Section> {
    let cases = s.cases;
    let mut s2e = Section::new("2e", "Yaw-velocity gain");
    s2e.eq(
        "r/δ_s = u / (i_s·(l + η·u²))",
        r"\frac{r}{\delta_s} = \frac{u}{i_s\,(l + \eta u^2)}",
    );
    let refs: Vec<_> = cases.iter().map(|c| &c.cornering).collect();
    if !refs.is_empty() {
        fig(
            &mut s2e,
            plot::cornering::yaw_gain(&refs, "fig_2e_yaw_gain_cases", "Figure 2e.1"),
        )?;
    }
    let gains: Vec<String> = cases
        .iter()
        .map(|c| {
            let cs = &c.cornering;
            let tail = cs.special_speed.gain_trend();
            format!(
                "{}: r/δ_s = {} 1/s at 50 km/h and {} 1/s at 100 km/h; {tail}",
                cs.case,
                with_interval(cs.yaw_gain_50_100[0], cs.yaw_gain_ci95_50_100[0], 4),
                with_interval(cs.yaw_gain_50_100[1], cs.yaw_gain_ci95_50_100[1], 4)
            )
        })
        .collect();
    s2e.p(format!(
        "Measured points: r/δ_s of each run's means against its speed; the model curves use the fitted C1, C2. {}.",
        gains.join("; ")
    ));
    Ok(s2e)
}
