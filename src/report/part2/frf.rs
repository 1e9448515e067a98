//! 2f-2h: the frequency responses of the random-steer test and the yaw inertia fitted to
//! them, the state space with tyre relaxation, and the relaxation fit with the answer to
//! "has the model become more accurate?".

use super::{row, Part2};
use crate::error::Result;
use crate::ident::frf_roll::{FrfModel, ParamStatus};
use crate::model::single_track_roll::GivenSource;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{ci, f, fill, interval_decimals, iv, ivr, p_value, plain, sig};
use crate::study::all::CaseStudy;
use crate::study::relaxation::{Cause, Relaxation};
use crate::study::wording::undetermined_note;

/// Magnitude and phase errors of a fitted model, a_y / r.
fn metric(m: &crate::ident::frf::FrfMetrics) -> String {
    format!(
        "{} dB {}° / {} dB {}°",
        f(m.mag_err_db_ay, 2),
        f(m.phase_err_deg_ay, 2),
        f(m.mag_err_db_r, 2),
        f(m.phase_err_deg_r, 2)
    )
}

/// Sections 2f, 2g and 2h.
pub fn frf(s: &Part2, head: &[&str]) -> Result<[Section; 3]> {
    let cases = s.cases;
    let mut s2f = transfer_functions(s, head);
    let mut s2g = state_space();
    let mut s2h = relaxation_table(cases, head);
    for c in cases {
        let figs = plot::frf::frf_figures(&c.frf, true);
        let mut it = figs.into_iter();
        if let Some(a) = it.next() {
            fig(&mut s2f, a)?;
        }
        for b in it {
            fig(&mut s2h, b)?;
        }
        let m = &c.frf.matrices;
        let mut t = format!("{} at {} m/s:\n", c.frf.case, f(m.speed_ms, 2));
        for (n, mm) in [("A", &m.a), ("B", &m.b), ("C", &m.c), ("D", &m.d)] {
            t.push_str(&format!("{n} =\n"));
            t.push_str(&crate::report::text::matrix(mm));
        }
        s2g.pre(t.trim_end());
        for w in &c.frf.warnings {
            s2h.p(format!("Warning ({}): {w}.", c.frf.case));
        }
    }
    s2h.p(relaxation_answer(cases));
    model_comparison(&mut s2h, cases, head);
    Ok([s2f, s2g, s2h])
}

/// The held C1, C2 in words without values (one source for all cases, or per case).
fn held_words(cases: &[CaseStudy]) -> String {
    let mut v: Vec<String> = cases
        .iter()
        .map(|c| c.frf.stiffness.source.word().to_string())
        .collect();
    v.dedup();
    v.join(" / ")
}

/// 2f without its figures: the method and Table 2f.1.
fn transfer_functions(s: &Part2, head: &[&str]) -> Section {
    let cases = s.cases;
    let fo = &s.options.frf;
    let mut s2f = Section::new("2f", "Transfer functions and yaw inertia");
    s2f.p(fill(
        include_str!("frf_method.md"),
        &[
            ("window", &fo.window.to_string()),
            ("overlap", &f(100.0 * fo.overlap, 0)),
            ("coherence", &fo.band.coherence.to_string()),
            ("f_min", &fo.band.f_min.to_string()),
            ("f_max", &fo.band.f_max.to_string()),
        ],
    ));
    if let Some(c) = cases.first() {
        s2f.p(format!(
            "Intervals: {}. The noise-only interval assumes the weights are right; the jackknife sees what they miss. Every FRF model holds {}, with their own uncertainty.",
            c.frf.interval_method,
            super::cornering::held_c(cases)
        ));
    }
    s2f.table(
        "Table 2f.1: yaw inertia",
        head,
        vec![
            row("speed [km/h]", cases, |c| {
                f(crate::units::ms_to_kmh(c.frf.speed_ms), 2)
            }),
            row("C1 / C2 held [N/rad]", cases, |c| {
                let h = &c.frf.stiffness;
                format!(
                    "{} / {} ({})",
                    f(h.c1.value, 0),
                    f(h.c2.value, 0),
                    h.source.short()
                )
            }),
            row("Izz rule of thumb m·a·b [kg m²]", cases, |c| {
                f(c.frf.result.izz_rule_of_thumb, 0)
            }),
            row("Izz fitted, default 95% [kg m²]", cases, |c| {
                format!(
                    "{}{}",
                    iv(&c.frf.izz(), 0),
                    undetermined_note(c.frf.izz_u.determination)
                )
            }),
            row("Izz noise-only 95% / jackknife 95%", cases, |c| {
                let u = &c.frf.izz_u;
                format!(
                    "{} / {}",
                    ci(u.noise.ci95, 0),
                    u.resampled.map_or("-".into(), |r| ci(r.ci95, 0))
                )
            }),
            row("default interval from", cases, |c| {
                c.frf.izz_u.default_kind.clone()
            }),
            row("reduced χ², runs test p (no relaxation)", cases, |c| {
                format!(
                    "{}, {}",
                    f(c.frf.result.reduced_chi2[0], 2),
                    p_value(c.frf.result.runs_test_p[0])
                )
            }),
            row("band: points, Hz", cases, |c| {
                let b = &c.frf.result.band_f;
                format!(
                    "{}, {}-{}",
                    b.len(),
                    f(*b.first().unwrap_or(&f64::NAN), 2),
                    f(*b.last().unwrap_or(&f64::NAN), 2)
                )
            }),
            row("|error| a_y / r, rule of thumb", cases, |c| {
                metric(&c.frf.result.rule_metrics)
            }),
            row("|error| a_y / r, fitted Izz", cases, |c| {
                metric(&c.frf.result.yaw_metrics)
            }),
        ],
    );
    s2f
}

/// 2g without its matrices: the equations.
fn state_space() -> Section {
    let mut s2g = Section::new("2g", "State space with tyre relaxation");
    s2g.eq(
        "(σ_i/u)·dFy_i/dt + Fy_i = C_i·α_i,   σ_i = C_i/k,   α1 = δ − (v + a r)/u,   α2 = −(v − b r)/u",
        r"\frac{\sigma_i}{u} \dot{F}_{y,i} + F_{y,i} = C_i \alpha_i, \quad \sigma_i = \frac{C_i}{k}, \quad \alpha_1 = \delta - \frac{v + a r}{u}, \quad \alpha_2 = -\frac{v - b r}{u}",
    );
    s2g.eq(
        "A = [0, −u, 1/m, 1/m; 0, 0, a/Izz, −b/Izz; −k, −k·a, −u·k/C1, 0; −k, k·b, 0, −u·k/C2]",
        r"A = \begin{bmatrix} 0 & -u & 1/m & 1/m \\ 0 & 0 & a/I_{zz} & -b/I_{zz} \\ -k & -k a & -u k/C_1 & 0 \\ -k & k b & 0 & -u k/C_2 \end{bmatrix}",
    );
    s2g.eq(
        "B = [0; 0; u·k/i_s; 0],   C = [0, 0, 1/m, 1/m; 0, 1, 0, 0],   D = [0; 0]   (states v, r, Fy1, Fy2; outputs a_y, r)",
        r"B = \begin{bmatrix} 0 \\ 0 \\ u k/i_s \\ 0 \end{bmatrix}, \quad C = \begin{bmatrix} 0 & 0 & 1/m & 1/m \\ 0 & 1 & 0 & 0 \end{bmatrix}, \quad D = \begin{bmatrix} 0 \\ 0 \end{bmatrix}, \quad x = (v, r, F_{y1}, F_{y2}), \quad y = (a_y, r)",
    );
    s2g
}

/// What Table 2h.1 shows instead of a relaxation fit's k that did not converge.
const NOT_CONVERGED: &str = "not converged: no estimate";

/// Instead of k: the fit did not converge, or the lag is a delay (k not the tyres').
fn unconverged_or_delay(c: &CaseStudy) -> Option<&'static str> {
    if !c.frf.result.relax.converged {
        Some(NOT_CONVERGED)
    } else if c.frf.relaxation == Relaxation::NotRelaxation(Cause::Delay) {
        Some("not the tyres': the lag is a constant delay")
    } else {
        None
    }
}

/// 2h's Table 2h.1.
fn relaxation_table(cases: &[CaseStudy], head: &[&str]) -> Section {
    let mut s2h = Section::new("2h", "Tyre relaxation fitted");
    s2h.table(
        "Table 2h.1: relaxation fit",
        head,
        vec![
            row(
                "k, default 95% [kN/m]",
                cases,
                |c| match unconverged_or_delay(c) {
                    Some(w) => w.into(),
                    None => format!(
                        "{}{}",
                        ivr(&c.frf.k(), 1e-3),
                        undetermined_note(c.frf.k_u.determination)
                    ),
                },
            ),
            row("k noise-only 95% [kN/m]", cases, |c| {
                let k = c.frf.k_u.noise;
                let d = interval_decimals(1e-3 * k.value, k.ci95.map(|x| 1e-3 * x));
                match unconverged_or_delay(c) {
                    Some(w) => w.into(),
                    None => format!(
                        "[{}, {}]",
                        plain(1e-3 * k.ci95[0], d),
                        plain(1e-3 * k.ci95[1], d)
                    ),
                }
            }),
            row("Izz with relaxation, default 95% [kg m²]", cases, |c| {
                if c.frf.result.relax.converged {
                    format!(
                        "{}{}",
                        iv(&c.frf.izz_relaxed(), 0),
                        undetermined_note(c.frf.izz_relaxed_u.determination)
                    )
                } else {
                    NOT_CONVERGED.into()
                }
            }),
            row("Izz with relaxation, noise-only 95%", cases, |c| {
                ci(c.frf.izz_relaxed_u.noise.ci95, 0)
            }),
            row("default intervals from", cases, |c| {
                c.frf.k_u.default_kind.clone()
            }),
            row(
                "C1, C2 fitted too: equivalent-linear / held; Izz, k shift (model form, in the default intervals)",
                cases,
                |c| {
                    let a = c.frf.amplitude;
                    format!(
                        "{}, {}; {:+.2}%, {:+.2}%",
                        f(a.c_ratio[0], 3),
                        f(a.c_ratio[1], 3),
                        100.0 * (a.izz_ratio - 1.0),
                        100.0 * (a.k_ratio - 1.0)
                    )
                },
            ),
            row("reduced χ², runs test p (relaxation)", cases, |c| {
                format!(
                    "{}, {}",
                    f(c.frf.result.reduced_chi2[1], 2),
                    p_value(c.frf.result.runs_test_p[1])
                )
            }),
            row("adequacy", cases, |c| {
                match c.frf.relaxation {
                    Relaxation::Supported if c.frf.result.remainder => {
                        "tyre relaxation, structured remainder"
                    }
                    Relaxation::Supported => "tyre relaxation",
                    Relaxation::NotRelaxation(Cause::Roll) => "the lag is roll",
                    Relaxation::NotRelaxation(Cause::Delay) => {
                        "a constant delay, not tyre relaxation"
                    }
                    Relaxation::NotRelaxation(_) => "not tyre relaxation",
                    Relaxation::NoImprovement => "no measurable lag",
                }
                .into()
            }),
            row("σ1 / σ2 [m]", cases, |c| match unconverged_or_delay(c) {
                Some(w) => w.into(),
                None => format!(
                    "{} / {}",
                    f(c.frf.sigma1.value, 3),
                    f(c.frf.sigma2.value, 3)
                ),
            }),
            row("correlation Izz-k", cases, |c| {
                f(c.frf.result.relax.correlation[0][1], 3)
            }),
            row("weighted residual S: none / relaxation", cases, |c| {
                format!(
                    "{} / {}",
                    f(c.frf.result.yaw_metrics.weighted_ssr, 1),
                    f(c.frf.result.relax_metrics.weighted_ssr, 1)
                )
            }),
            row("|error| a_y / r with relaxation", cases, |c| {
                metric(&c.frf.result.relax_metrics)
            }),
            row("F-test: F, p", cases, |c| {
                format!(
                    "{}, {}",
                    f(c.frf.result.f_statistic, 1),
                    p_value(c.frf.result.f_test_p)
                )
            }),
        ],
    );
    s2h
}

/// 2h's answer: has relaxation made the model more accurate, per case and overall.
fn relaxation_answer(cases: &[CaseStudy]) -> String {
    let per: Vec<String> = cases
        .iter()
        .map(|c| {
            let r = &c.frf.result;
            let verdict = match c.frf.relaxation {
                Relaxation::Supported if !c.frf.relaxation_improves => {
                    "relaxation does not lower the weighted residual"
                }
                Relaxation::Supported if r.remainder => {
                    "relaxation makes the model more accurate, and a structured remainder is left"
                }
                Relaxation::Supported => "relaxation makes the model more accurate",
                Relaxation::NotRelaxation(Cause::Roll) => {
                    "the fit improves, but the lag in these data is roll: the roll model explains it, so k and σ of the relaxation fit are not the tyres'"
                }
                Relaxation::NotRelaxation(Cause::Delay) => {
                    "the lag in these data is a constant delay between δ_s and a_y, r (its warning gives it), so k and σ of the relaxation fit are not the tyres'"
                }
                Relaxation::NotRelaxation(_) => {
                    "the fit improves, but the lag in these data is not tyre relaxation, so its k and σ are not the tyres'"
                }
                Relaxation::NoImprovement => "the data do not support a tyre lag",
            };
            format!(
                "{}: {verdict} — the weighted residual goes from {} to {} ({:+.0}%), the a_y phase error from {}° to {}°, F-test {}",
                c.frf.case,
                f(r.yaw_metrics.weighted_ssr, 0),
                f(r.relax_metrics.weighted_ssr, 0),
                c.frf.relaxation_ssr_change_percent,
                f(r.yaw_metrics.phase_err_deg_ay, 2),
                f(r.relax_metrics.phase_err_deg_ay, 2),
                crate::study::wording::p_is(r.f_test_p)
            )
        })
        .collect();
    let n_better = cases.iter().filter(|c| c.frf.relaxation_improves).count();
    let n_fit_only = cases
        .iter()
        .filter(|c| {
            !c.frf.relaxation_improves && matches!(c.frf.relaxation, Relaxation::NotRelaxation(_))
        })
        .count();
    let lead = if n_better == cases.len() {
        "Yes, for every case."
    } else if n_better == 0 && n_fit_only == cases.len() {
        "In its fit, but not as a model of tyre relaxation, for every case."
    } else if n_better == 0 && n_fit_only == 0 {
        "No, for no case."
    } else {
        "For some cases only."
    };
    format!(
        "Has the model become more accurate? {lead} {}.",
        per.join("; ")
    )
}

/// 2h's Table 2h.2: the four FRF models compared, and which the data support and why.
fn model_comparison(s2h: &mut Section, cases: &[CaseStudy], head: &[&str]) {
    let mut rows = Vec::new();
    for m in FrfModel::ALL {
        rows.push(row(
            &format!("{}: reduced χ² / AIC / misfit %", m.label()),
            cases,
            |c| {
                let r = c.frf.comparison.row(m);
                format!(
                    "{} / {} / {}",
                    f(r.reduced_chi2, 2),
                    f(r.aic, 1),
                    f(100.0 * r.misfit_rms, 2)
                )
            },
        ));
    }
    for (a, b) in [
        (FrfModel::Rigid, FrfModel::Roll),
        (FrfModel::Relaxation, FrfModel::RollRelaxation),
        (FrfModel::Roll, FrfModel::RollRelaxation),
    ] {
        rows.push(row(
            &format!("F-test {} → {}: F, p", a.label(), b.label()),
            cases,
            |c| match c.frf.comparison.test(a, b) {
                Some(t) => format!("{}, {}", f(t.f, 2), p_value(t.p)),
                None => "-".into(),
            },
        ));
    }
    for name in ["Izz", "K_phi", "D_phi", "e1", "e2"] {
        rows.push(row(
            &format!("roll model: {name} (noise-only 95%)"),
            cases,
            |c| {
                let r = c.frf.comparison.row(FrfModel::Roll);
                match r.params.iter().find(|p| p.name == name) {
                    Some(p) => match (p.status, p.ci95) {
                        (ParamStatus::Estimated, Some(v)) => {
                            let iv = crate::stats::Interval {
                                value: p.value,
                                ci95: v,
                            };
                            format!("{} {}", ivr(&iv, 1.0), p.unit)
                        }
                        (ParamStatus::Estimated, None) => format!("{} {}", sig(p.value, 4), p.unit),
                        (ParamStatus::AtBound, _) => "at its bound: not measurable".into(),
                        (ParamStatus::NotIdentifiable, _) => "fixed / not identifiable".into(),
                        (ParamStatus::NotMeasurable, _) => "not measurable from these data".into(),
                        (ParamStatus::Given, _) | (ParamStatus::SteadyState, _) => {
                            format!("{} {} (held)", sig(p.value, 4), p.unit)
                        }
                    },
                    None => "-".into(),
                }
            },
        ));
    }
    rows.push(row(
        "Izz of the roll model that goes with the choice, default 95% (noise + propagated C1, C2)",
        cases,
        |c| {
            format!(
                "{}: {}",
                c.frf.roll_model_for(c.frf.chosen).label(),
                iv(&c.frf.roll_izz_u.default, 0)
            )
        },
    ));
    rows.push(row("m_s, h, I_xx of the roll models", cases, |c| {
        let g = &c.frf.roll_given;
        format!(
            "{} kg, {} m, {} kg m² ({})",
            f(g.ms, 0),
            f(g.h, 3),
            f(g.ixx, 0),
            match g.source {
                GivenSource::VehicleFile => "vehicle.toml",
                GivenSource::Defaults => "defaults",
            }
        )
    }));
    rows.push(row("the data support", cases, |c| {
        c.frf.chosen.label().into()
    }));
    s2h.table(
        &format!("Table 2h.2: the FRF models compared (no relaxation, relaxation, roll, roll + relaxation; C1, C2 held at {})", held_words(cases)),
        head,
        rows,
    );
    let per: Vec<String> = cases.iter().map(model_why).collect();
    s2h.p(format!(
        "Which model do the data support? The roll model (states v, r, φ, φ̇; tyres on the roll axis, so their slip angles carry \
         h·φ̇/u beside the sprung CG's velocity; axle force e_i·φ for roll steer and camber) is fitted with m_s, h and I_xx held, e2 fixed (it trades with C2), and compared with the others on δ_s → a_y and δ_s → r by AIC and F-tests. {}.",
        per.join("; ")
    ));
}

/// Why case `c`'s data support its chosen model.
fn model_why(c: &CaseStudy) -> String {
    let s = &c.frf;
    let cmp = &s.comparison;
    let aic = |m: FrfModel| f(cmp.row(m).aic, 1);
    let why = match s.chosen {
        FrfModel::Relaxation => format!(
            "relaxation (AIC {}), which the roll models do not improve on: roll {}, roll + relaxation {}",
            aic(FrfModel::Relaxation),
            aic(FrfModel::Roll),
            aic(FrfModel::RollRelaxation)
        ),
        FrfModel::RollRelaxation => format!(
            "roll + relaxation (AIC {} against {} for relaxation alone): the car's roll adds to a tyre lag",
            aic(FrfModel::RollRelaxation),
            aic(FrfModel::Relaxation)
        ),
        FrfModel::Roll => format!(
            "roll (AIC {} against {} for relaxation, misfit {}% against {}%): the lag is the car's roll, and adding relaxation to the roll model is not supported",
            aic(FrfModel::Roll),
            aic(FrfModel::Relaxation),
            f(100.0 * cmp.row(FrfModel::Roll).misfit_rms, 2),
            f(100.0 * cmp.row(FrfModel::Relaxation).misfit_rms, 2)
        ),
        FrfModel::Rigid => format!(
            "the model without relaxation (AIC {}): neither relaxation nor roll improves it significantly",
            aic(FrfModel::Rigid)
        ),
    };
    format!(
        "{}: {why}; Izz of the roll model moves by at most {}% when h or I_xx change by ±25%",
        s.case,
        f(s.izz_sensitivity.max_change_percent, 1)
    )
}
