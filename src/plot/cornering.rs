//! Figures of the steady-state identification (exercise 2b, 2c, 2e).

use super::{Figure, Panel, Series, Style};
use crate::ident::cornering::{CorneringResult, Formulation};
use crate::io::handling::HandlingData;

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// Figure 2b: the three radius estimates per run and the average.
pub fn radius(res: &CorneringResult, num: &str) -> Figure {
    let runs: Vec<f64> = res.runs.iter().map(|r| r.run as f64).collect();
    let mut p = Panel::new("run", "corner radius |R| [m]");
    p.add(Series::new(
        "V/r",
        runs.clone(),
        res.runs.iter().map(|r| r.radius_v_r.abs()).collect(),
        Style::Points,
        1,
    ));
    p.add(Series::new(
        "V²/a_y",
        runs.clone(),
        res.runs.iter().map(|r| r.radius_v2_ay.abs()).collect(),
        Style::Crosses,
        2,
    ));
    p.add(Series::new(
        "a_y/r²",
        runs.clone(),
        res.runs.iter().map(|r| r.radius_ay_r2.abs()).collect(),
        Style::Points,
        3,
    ));
    let (x0, x1) = (runs[0] - 0.5, runs[runs.len() - 1] + 0.5);
    p.add(Series::new(
        &format!("average {:.2} m", res.radius.average),
        vec![x0, x1],
        vec![res.radius.average; 2],
        Style::Dashed,
        0,
    ));
    Figure::new(
        &format!("fig_2b_radius_{}", res.case),
        num,
        "corner radius per run, three ways",
        vec![p],
    )
}

fn model_line(
    res: &CorneringResult,
    f: &Formulation,
    is: f64,
    beta: bool,
    dir: f64,
) -> (Vec<f64>, Vec<f64>) {
    // Mirrored into the first quadrant: x = |a_y|, y = value × direction.
    let top = res.runs.iter().map(|r| r.ay.abs()).fold(0.0, f64::max) * 1.05;
    let kappa = dir / res.radius.average;
    let l = res.a + res.b;
    let (cd, cb) = (
        f.steer_offset.map_or(0.0, |o| o.value / is),
        f.beta_offset.map_or(0.0, |o| o.value),
    );
    let xs: Vec<f64> = (0..=40).map(|i| top * i as f64 / 40.0).collect();
    let ys: Vec<f64> = xs
        .iter()
        .map(|&x| {
            let ay = dir * x;
            dir * if beta {
                deg(res.b * kappa + cb - res.mass * res.a / (l * f.c2.value) * ay)
            } else {
                deg(is * (l * kappa + cd + f.understeer_gradient.value * ay))
            }
        })
        .collect();
    (xs, ys)
}

/// Figure 2c: δ_s (or β) against a_y, right turns mirrored onto left ones (|a_y|, value ×
/// turn direction): raw samples, run means ±1σ, both models over the whole measured range.
pub fn steady_state(
    res: &CorneringResult,
    d: &HandlingData,
    is: f64,
    beta: bool,
    num: &str,
) -> Figure {
    let (name, unit) = if beta {
        ("side-slip angle β", "β × turn direction [deg]")
    } else {
        ("steering-wheel angle δ_s", "δ_s × turn direction [deg]")
    };
    let mut p = Panel::new("lateral acceleration |a_y| [m/s²]", unit);
    p.legend_left = !beta;
    let run = d.run.as_deref().unwrap_or(&[]);
    let raw: &[f64] = if beta {
        d.beta.as_deref().unwrap_or(&[])
    } else {
        &d.delta_s
    };
    let idx: Vec<usize> = (0..d.len())
        .filter(|&i| run.get(i).is_some_and(|r| *r > 0.5))
        .step_by(10)
        .collect();
    let sgn = |i: usize| if d.r[i] >= 0.0 { 1.0 } else { -1.0 };
    p.add(Series::new(
        "samples (every 10th)",
        idx.iter().map(|&i| d.ay[i].abs()).collect(),
        idx.iter().map(|&i| deg(raw[i]) * sgn(i)).collect(),
        Style::Faint,
        7,
    ));
    for (dir, label, style) in [
        (1.0, "left-turn run means ±1σ", Style::Points),
        (-1.0, "right-turn run means ±1σ", Style::Crosses),
    ] {
        let rs: Vec<_> = res.runs.iter().filter(|r| r.direction() == dir).collect();
        let mut s = Series::new(
            label,
            rs.iter().map(|r| r.ay.abs()).collect(),
            rs.iter()
                .map(|r| dir * deg(if beta { r.beta } else { r.delta_s }))
                .collect(),
            style,
            0,
        );
        s.err = Some(
            rs.iter()
                .map(|r| deg(if beta { r.sd_beta } else { r.sd_delta_s }))
                .collect(),
        );
        p.add(s);
    }
    for (f, style, color, label) in [
        (
            &res.free,
            Style::Solid,
            1,
            "model, free intercepts (default)",
        ),
        (&res.fixed, Style::Dashed, 2, "model, fixed intercepts"),
    ] {
        let (x, y) = model_line(res, f, is, beta, 1.0);
        p.add(Series::new(label, x, y, style, color));
    }
    p.bands.push((
        res.options.ay_min,
        res.options.ay_max,
        format!(
            "fit range {}-{} m/s²",
            res.options.ay_min, res.options.ay_max
        ),
    ));
    Figure::new(
        &format!(
            "fig_2c_{}_{}",
            if beta { "beta" } else { "steer" },
            res.case
        ),
        num,
        &format!("{name} against lateral acceleration"),
        vec![p],
    )
}

/// Figure 2c: residuals of the run means against the default model.
pub fn residuals(res: &CorneringResult, is: f64, num: &str) -> Figure {
    let f = &res.free;
    let l = res.a + res.b;
    let cd = f.steer_offset.map_or(0.0, |o| o.value / is);
    let cb = f.beta_offset.map_or(0.0, |o| o.value);
    let ay: Vec<f64> = res.runs.iter().map(|r| r.ay).collect();
    let mut p1 = Panel::new("lateral acceleration a_y [m/s²]", "δ_s residual [deg]");
    let mut p2 = Panel::new("lateral acceleration a_y [m/s²]", "β residual [deg]");
    let rd: Vec<f64> = res
        .runs
        .iter()
        .map(|r| {
            let k = r.direction() / res.radius.average;
            deg(r.delta_s - is * (l * k + cd + f.understeer_gradient.value * r.ay))
        })
        .collect();
    let rb: Vec<f64> = res
        .runs
        .iter()
        .map(|r| {
            let k = r.direction() / res.radius.average;
            deg(r.beta - (res.b * k + cb - res.mass * res.a / (l * f.c2.value) * r.ay))
        })
        .collect();
    p1.add(Series::new("run means", ay.clone(), rd, Style::Points, 1));
    p2.add(Series::new("run means", ay.clone(), rb, Style::Points, 2));
    for p in [&mut p1, &mut p2] {
        let lim = ay.iter().fold(0.0f64, |m, v| m.max(v.abs())) * 1.05;
        p.add(Series::new(
            "",
            vec![-lim, lim],
            vec![0.0, 0.0],
            Style::Dotted,
            0,
        ));
        p.bands.push((
            -res.options.ay_max,
            -res.options.ay_min,
            format!(
                "fit range {}-{} m/s²",
                res.options.ay_min, res.options.ay_max
            ),
        ));
        p.bands
            .push((res.options.ay_min, res.options.ay_max, String::new()));
    }
    Figure::new(
        &format!("fig_2c_residuals_{}", res.case),
        num,
        "residuals of the steady-state model, free intercepts",
        vec![p1, p2],
    )
}

/// Figure 2e: yaw-velocity gain r/δ_s against speed, model and measured runs, one or more
/// cases.
pub fn yaw_gain(results: &[&CorneringResult], is: f64, stem: &str, num: &str) -> Figure {
    let mut p = Panel::new("forward speed [km/h]", "yaw-velocity gain r/δ_s [1/s]");
    for (i, res) in results.iter().enumerate() {
        let par = res.params(is, 1.0);
        let v: Vec<f64> = (1..=100).map(|k| k as f64).collect();
        p.add(Series::new(
            &format!("model ({})", res.case),
            v.clone(),
            v.iter().map(|kmh| par.yaw_gain(kmh / 3.6)).collect(),
            if i == 0 { Style::Solid } else { Style::Dashed },
            1 + 2 * i,
        ));
        p.add(Series::new(
            &format!("measured runs ({})", res.case),
            res.runs.iter().map(|r| r.vx * 3.6).collect(),
            res.runs.iter().map(|r| r.r / r.delta_s).collect(),
            if i == 0 {
                Style::Points
            } else {
                Style::Crosses
            },
            2 + 2 * i,
        ));
    }
    let cases: Vec<&str> = results.iter().map(|r| r.case.as_str()).collect();
    Figure::new(
        stem,
        num,
        &format!("steady-state yaw-velocity gain ({})", cases.join(", ")),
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
    for ax in &s.axles {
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
        let top = ax.points.iter().map(|q| q.alpha.abs()).fold(0.0, f64::max) * 1.3;
        let grid: Vec<f64> = (-60..=60).map(|i| top * i as f64 / 60.0).collect();
        for (label, c) in [
            ("Magic Formula", ax.magic_formula.as_ref()),
            ("brush axle", ax.brush.as_ref()),
        ] {
            let Some(c) = c else { continue };
            p.line(
                &format!(
                    "{label}{}",
                    if c.kind == ax.chosen { " (chosen)" } else { "" }
                ),
                grid.iter().map(|a| a.to_degrees()).collect(),
                grid.iter().map(|a| c.curve.force(*a) / 1e3).collect(),
            );
        }
        p.line(
            "tangent at α = 0",
            vec![-top.to_degrees() * 0.5, top.to_degrees() * 0.5],
            vec![
                -ax.best().tangent.value * top * 0.5 / 1e3,
                ax.best().tangent.value * top * 0.5 / 1e3,
            ],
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
