//! Figures of the steady-state identification (exercise 2b, 2c, 2e).

use super::{Figure, Panel, Series, Style};
use crate::study::cornering::CorneringStudy;

/// The fitted |a_y| range of a study's figures.
fn range(st: &CorneringStudy) -> (f64, f64) {
    (st.result.options.ay_min, st.result.options.ay_max)
}

/// Figure 2b: the three radius estimates per run and the average.
pub fn radius(st: &CorneringStudy, num: &str) -> Figure {
    let (case, s) = (&st.case, &st.series.radius);
    let mut p = Panel::new("run", "corner radius |R| [m]");
    for (label, y, style, color) in [
        ("V/r", &s.v_r, Style::Points, 1),
        ("V²/a_y", &s.v2_ay, Style::Crosses, 2),
        ("a_y/r²", &s.ay_r2, Style::Points, 3),
    ] {
        p.add(Series::new(label, s.runs.clone(), y.clone(), style, color));
    }
    p.add(Series::new(
        &format!("average {:.2} m", s.average),
        s.span.to_vec(),
        vec![s.average; 2],
        Style::Dashed,
        0,
    ));
    Figure::new(
        &format!("fig_2b_radius_{case}"),
        num,
        "corner radius per run, three ways",
        vec![p],
    )
}

/// Figure 2c: δ_s (or β) against a_y, right turns mirrored onto left ones (|a_y|, value ×
/// turn direction): raw samples, run means ±1σ, both models over the whole measured range.
pub fn steady_state(st: &CorneringStudy, beta: bool, num: &str) -> Figure {
    let case = &st.case;
    let s = if beta {
        &st.series.beta
    } else {
        &st.series.steer
    };
    let range = range(st);
    let (name, unit) = if beta {
        ("side-slip angle β", "β × turn direction [deg]")
    } else {
        ("steering-wheel angle δ_s", "δ_s × turn direction [deg]")
    };
    let mut p = Panel::new("lateral acceleration |a_y| [m/s²]", unit);
    p.legend_left = !beta;
    p.add(Series::new(
        &format!("samples (1 in {})", s.stride),
        s.samples.x.clone(),
        s.samples.y.clone(),
        Style::Faint,
        7,
    ));
    for (m, label, style) in [
        (&s.left, "left-turn run means ±1σ", Style::Points),
        (&s.right, "right-turn run means ±1σ", Style::Crosses),
    ] {
        let mut sr = Series::new(label, m.ay.clone(), m.value_deg.clone(), style, 0);
        sr.err = Some(m.sd_deg.clone());
        p.add(sr);
    }
    for (xy, style, color, label) in [
        (&s.free, Style::Solid, 1, "model, free intercepts (default)"),
        (&s.fixed, Style::Dashed, 2, "model, fixed intercepts"),
    ] {
        p.add(Series::new(label, xy.x.clone(), xy.y.clone(), style, color));
    }
    p.bands.push((range.0, range.1, fit_range(range)));
    Figure::new(
        &format!("fig_2c_{}_{case}", if beta { "beta" } else { "steer" }),
        num,
        &format!("{name} against lateral acceleration"),
        vec![p],
    )
}

fn fit_range(range: (f64, f64)) -> String {
    format!("fit range {}-{} m/s²", range.0, range.1)
}

/// Figure 2c: residuals of the run means against the default model.
pub fn residuals(st: &CorneringStudy, num: &str) -> Figure {
    let (case, s, range) = (&st.case, &st.series.residuals, range(st));
    let panel = |ylabel: &str, y: &[f64], color: usize| {
        Panel::over(
            "lateral acceleration a_y [m/s²]",
            ylabel,
            &s.ay,
            vec![("run means", y.to_vec(), Style::Points, color)],
        )
    };
    let mut p1 = panel("δ_s residual [deg]", &s.steer_deg, 1);
    let mut p2 = panel("β residual [deg]", &s.beta_deg, 2);
    for p in [&mut p1, &mut p2] {
        let lim = s.extent;
        p.add(Series::new(
            "",
            vec![-lim, lim],
            vec![0.0, 0.0],
            Style::Dotted,
            0,
        ));
        p.bands.push((-range.1, -range.0, fit_range(range)));
        p.bands.push((range.0, range.1, String::new()));
    }
    Figure::new(
        &format!("fig_2c_residuals_{case}"),
        num,
        "residuals of the steady-state model, free intercepts",
        vec![p1, p2],
    )
}

/// Figure 2e: yaw-velocity gain r/δ_s against speed, model and measured runs, one or more
/// cases.
pub fn yaw_gain(studies: &[&CorneringStudy], stem: &str, num: &str) -> Figure {
    let mut p = Panel::new("forward speed [km/h]", "yaw-velocity gain r/δ_s [1/s]");
    for (i, st) in studies.iter().enumerate() {
        let (case, s) = (&st.case, &st.series.yaw_gain);
        p.add(Series::new(
            &format!("model ({case})"),
            s.model.x.clone(),
            s.model.y.clone(),
            if i == 0 { Style::Solid } else { Style::Dashed },
            1 + 2 * i,
        ));
        p.add(Series::new(
            &format!("measured runs ({case})"),
            s.runs.x.clone(),
            s.runs.y.clone(),
            if i == 0 {
                Style::Points
            } else {
                Style::Crosses
            },
            2 + 2 * i,
        ));
    }
    let names: Vec<&str> = studies.iter().map(|s| s.case.as_str()).collect();
    Figure::new(
        stem,
        num,
        &format!("steady-state yaw-velocity gain ({})", names.join(", ")),
        vec![p],
    )
}

/// Figure 2l.1: the handling diagram δ − l/R against |a_y| with the measured runs, the
/// linear model and the nonlinear axle characteristics.
pub fn handling_diagram(s: &crate::study::axle::AxleStudy) -> Figure {
    let mut p = Panel::new(
        "lateral acceleration |a_y| [m/s²]",
        "δ − l/R, front wheel [deg]",
    );
    p.legend_left = true;
    p.add(Series::new(
        "measured runs",
        s.diagram_measured.iter().map(|q| q.ay).collect(),
        s.diagram_measured.iter().map(|q| q.value_deg).collect(),
        Style::Points,
        0,
    ));
    p.line(
        "linear model (η from 2c)",
        s.diagram_linear.iter().map(|q| q.ay).collect(),
        s.diagram_linear.iter().map(|q| q.value_deg).collect(),
    );
    p.line(
        "nonlinear axle characteristics",
        s.diagram_nonlinear.iter().map(|q| q.ay).collect(),
        s.diagram_nonlinear.iter().map(|q| q.value_deg).collect(),
    );
    Figure::new(
        &format!("fig_2l_handling_{}", s.case),
        &format!("Figure 2l.1 ({})", s.case),
        "handling diagram: measured, linear and nonlinear",
        vec![p],
    )
}

/// Figure 2l.2: the axle characteristics Fy(α) with the runs' points.
pub fn axle_curves(s: &crate::study::axle::AxleStudy) -> Figure {
    let mut panels = Vec::new();
    for (ax, c) in s.axles.iter().zip(&s.curves) {
        let mut p = Panel::new(
            &format!("{} axle slip angle α [deg]", ax.axle),
            &format!("{} axle force Fy [kN]", ax.axle),
        );
        p.legend_left = true;
        p.add(Series::new(
            "runs",
            ax.points.iter().map(|q| q.alpha.to_degrees()).collect(),
            ax.points.iter().map(|q| q.force / 1e3).collect(),
            Style::Points,
            0,
        ));
        for (label, fy) in &c.characteristics {
            p.line(label, c.alpha_deg.clone(), fy.clone());
        }
        p.line(
            "tangent at α = 0",
            c.tangent.0.to_vec(),
            c.tangent.1.to_vec(),
        );
        panels.push(p);
    }
    Figure::new(
        &format!("fig_2l_axles_{}", s.case),
        &format!("Figure 2l.2 ({})", s.case),
        "axle characteristics from the steady-state runs",
        panels,
    )
}
