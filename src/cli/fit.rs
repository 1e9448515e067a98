//! `vdyn fit ...`: identification commands that write `fits/<case>.toml`.

use super::{Globals, Output};
use crate::error::{Error, Result};
use crate::ident::cornering::{self, CorneringResult, Formulation, Options, RadiusMode};
use crate::io::config::{VehicleCase, VehicleFile};
use crate::io::fitfile;
use crate::io::handling::{self, FileKind, HandlingData};
use crate::plot;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Arguments of `vdyn fit`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub what: What,
}

/// The identifications.
#[derive(clap::Subcommand, Debug)]
pub enum What {
    /// Cornering stiffnesses C1, C2 and the understeer gradient from the steady-state circular
    /// test (steady_state_circular_<case>.mat); writes [vehicle] and [cornering] of
    /// fits/<case>.toml and the figures of results/cornering/.
    Cornering(CorneringArgs),
    /// Brush-model parameters c_p, μ (and the contact-length scale) from measured Fy(α)
    /// and/or Fx(κ) curves; writes [brush] of fits/tyre.toml.
    Tyre(super::tyre::FitArgs),
    /// Yaw inertia Izz (and with --relaxation the tyre lateral stiffness k) from the
    /// random-steer FRFs of pseudo_random_<case>.mat; needs [cornering] of fits/<case>.toml.
    Frf(super::frf::FrfArgs),
}

/// Arguments of `vdyn fit cornering`.
#[derive(clap::Args, Debug)]
pub struct CorneringArgs {
    /// Load case(s) of vehicle.toml; repeat for several (a side-by-side table follows).
    #[arg(long)]
    pub case: Vec<String>,
    /// Every case of vehicle.toml.
    #[arg(long)]
    pub all: bool,
    /// Smallest |a_y| of the runs used [m/s²].
    #[arg(long, default_value_t = 0.0)]
    pub ay_min: f64,
    /// Largest |a_y| of the runs used: the linear range [m/s²].
    #[arg(long, default_value_t = 4.0)]
    pub ay_max: f64,
    /// Radius for the geometric terms l/R and b/R: one average radius for all runs (default:
    /// the test is one circle, and per-run estimates carry the sensors' offsets) or each
    /// run's V/r.
    #[arg(long, value_enum, default_value_t = RadiusMode::Average)]
    pub radius: RadiusMode,
    /// Fit every sample of the runs instead of the run means.
    #[arg(long)]
    pub samples: bool,
    /// Do not write figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Runs `vdyn fit`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    match a.what {
        What::Cornering(c) => cornering_cmd(g, c),
        What::Tyre(t) => super::tyre::fit_exec(g, t),
        What::Frf(f) => super::frf::frf_exec(g, f),
    }
}

/// The cases a command works on: `--case` (repeatable) or `--all`.
pub fn cases(
    g: &Globals,
    case: &[String],
    all: bool,
) -> Result<(PathBuf, VehicleFile, Vec<VehicleCase>)> {
    let vpath = g.data_dir.join("vehicle.toml");
    let vf = VehicleFile::load(&vpath)?;
    let names: Vec<String> = if all {
        vf.case_names()
    } else if case.is_empty() {
        return Err(Error::Usage(
            "no case given — use --case <name> (repeatable) or --all".into(),
        ));
    } else {
        case.to_vec()
    };
    let cs = names
        .iter()
        .map(|n| vf.case(&vpath, n))
        .collect::<Result<Vec<_>>>()?;
    Ok((vpath, vf, cs))
}

/// Everything the cornering fit of one case produced.
pub struct CorneringRun {
    /// The identification.
    pub result: CorneringResult,
    /// The measurement.
    pub data: HandlingData,
    /// Figures written.
    pub figures: Vec<plot::Figure>,
}

fn fmt_iv(v: &cornering::Interval, scale: f64, prec: usize) -> String {
    format!(
        "{:.p$} [{:.p$}, {:.p$}]",
        v.value * scale,
        v.ci95[0] * scale,
        v.ci95[1] * scale,
        p = prec
    )
}

fn formulation_lines(t: &mut String, f: &Formulation) {
    let _ = writeln!(
        t,
        "  {:<17} C1 {} N/rad   C2 {} N/rad   corr {:+.3}",
        f.name,
        fmt_iv(&f.c1, 1.0, 0),
        fmt_iv(&f.c2, 1.0, 0),
        f.correlation_c1_c2
    );
    let _ = writeln!(
        t,
        "  {:<17} eta {} deg/g (front wheel); R² steer {:.4}, beta {:.4}; RMS residual steer {:.2e} rad, beta {:.2e} rad",
        "",
        fmt_iv(&f.understeer_gradient_deg_per_g, 1.0, 3),
        f.r2_steer,
        f.r2_beta,
        f.rms_steer,
        f.rms_beta
    );
    if let (Some(o), Some(b)) = (f.steer_offset, f.beta_offset) {
        let _ = writeln!(
            t,
            "  {:<17} estimated offsets: steering wheel {} deg, side slip {} deg",
            "",
            fmt_iv(&o, 180.0 / std::f64::consts::PI, 4),
            fmt_iv(&b, 180.0 / std::f64::consts::PI, 4)
        );
    }
    let _ = writeln!(
        t,
        "  {:<17} N {} residuals, dof {}, s² {:.3}, cond(JᵀJ) {:.2e}, {} iterations ({}); QP vs argmin {:.1e}",
        "",
        f.fit.n,
        f.fit.dof,
        f.fit.s2,
        f.fit.condition,
        f.fit.iterations,
        f.fit.termination,
        f.qp_argmin_difference
    );
}

/// Characteristic (or critical) speed text.
fn speed_text(eta: f64, l: f64) -> (String, Option<f64>) {
    if eta.abs() < 1e-12 {
        return ("neutral: no characteristic speed".into(), None);
    }
    let v = (l / eta.abs()).sqrt() * 3.6;
    if eta > 0.0 {
        (format!("characteristic speed {v:.1} km/h"), Some(v))
    } else {
        (format!("critical speed {v:.1} km/h"), Some(v))
    }
}

/// Runs the cornering fit of one case: reads, fits, writes the fit file and figures.
pub fn cornering_case(
    g: &Globals,
    vf: &VehicleFile,
    veh: &VehicleCase,
    opts: Options,
    figures: bool,
) -> Result<CorneringRun> {
    let file = g
        .data_dir
        .join(format!("steady_state_circular_{}.mat", veh.case));
    let data = handling::load(&file, FileKind::SteadyState, &vf.channels)?;
    let result = cornering::fit(&data, veh, opts)?;
    let f = result.chosen();
    let (_, vchar) = speed_text(f.understeer_gradient.value, veh.wheelbase);
    let vehicle = json!({
        "mass": result.mass, "a": result.a, "b": result.b,
        "wheelbase": veh.wheelbase, "steering_ratio": veh.steering_ratio,
        "front_axle_mass": veh.front_axle_mass, "rear_axle_mass": veh.rear_axle_mass,
    });
    let corner = json!({
        "c1": f.c1.value, "c1_ci95": f.c1.ci95, "c2": f.c2.value, "c2_ci95": f.c2.ci95,
        "correlation_c1_c2": f.correlation_c1_c2,
        "understeer_gradient": f.understeer_gradient.value,
        "understeer_gradient_ci95": f.understeer_gradient.ci95,
        "understeer_gradient_deg_per_g": f.understeer_gradient_deg_per_g.value,
        "understeer_gradient_deg_per_g_ci95": f.understeer_gradient_deg_per_g.ci95,
        "verdict": cornering::verdict(f.understeer_gradient_deg_per_g.value),
        "characteristic_speed_kmh": vchar,
        "formulation": f.name,
        "radius_m": result.radius.average,
        "radius_mode": format!("{:?}", opts.radius).to_lowercase(),
        "radius_spread_m": result.radius.spread,
        "ay_range": [opts.ay_min, opts.ay_max],
        "runs_used": result.runs_used,
        "points": if opts.samples { "samples" } else { "run means" },
        "n": f.fit.n, "dof": f.fit.dof, "s2": f.fit.s2,
        "r2_steer": f.r2_steer, "r2_beta": f.r2_beta,
        "rms_steer_rad": f.rms_steer, "rms_beta_rad": f.rms_beta,
        "steer_offset_rad": f.steer_offset.map(|o| o.value),
        "steer_offset_rad_ci95": f.steer_offset.map(|o| o.ci95),
        "beta_offset_rad": f.beta_offset.map(|o| o.value),
        "beta_offset_rad_ci95": f.beta_offset.map(|o| o.ci95),
        "condition_number": f.fit.condition,
        "qp_argmin_difference": f.qp_argmin_difference,
        "warnings": result.warnings,
        "fixed_intercepts": {
            "c1": result.fixed.c1.value, "c1_ci95": result.fixed.c1.ci95,
            "c2": result.fixed.c2.value, "c2_ci95": result.fixed.c2.ci95,
            "understeer_gradient_deg_per_g": result.fixed.understeer_gradient_deg_per_g.value,
            "r2_steer": result.fixed.r2_steer, "r2_beta": result.fixed.r2_beta,
        },
    });
    let mut figs = Vec::new();
    if figures {
        let dir = g.results_dir.join("cornering");
        let is = veh.steering_ratio;
        let c = &veh.case;
        figs.push(plot::cornering::radius(
            &result,
            &format!("Figure 2b.1 ({c})"),
        ));
        figs.push(plot::cornering::steady_state(
            &result,
            &data,
            is,
            false,
            &format!("Figure 2c.1 ({c})"),
        ));
        figs.push(plot::cornering::steady_state(
            &result,
            &data,
            is,
            true,
            &format!("Figure 2c.2 ({c})"),
        ));
        figs.push(plot::cornering::residuals(
            &result,
            is,
            &format!("Figure 2c.3 ({c})"),
        ));
        figs.push(plot::cornering::yaw_gain(
            &[&result],
            is,
            &format!("fig_2e_yaw_gain_{c}"),
            &format!("Figure 2e.1 ({c})"),
        ));
        for fig in &figs {
            fig.save(&dir)?;
        }
    }
    let fname = file
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    fitfile::update(
        &fitfile::path(&g.fits_dir, &veh.case),
        &veh.case,
        &[(fname, fitfile::sha256(&file)?)],
        vec![
            ("vehicle".into(), fitfile::to_table(&vehicle)?),
            ("cornering".into(), fitfile::to_table(&corner)?),
        ],
    )?;
    Ok(CorneringRun {
        result,
        data,
        figures: figs,
    })
}

/// Text report of one cornering fit.
pub fn cornering_text(run: &CorneringRun, veh: &VehicleCase, fits: &Path) -> String {
    let r = &run.result;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Cornering stiffness, case {} ({})",
        r.case,
        run.data.path.display()
    );
    let _ = writeln!(
        t,
        "  2a  mass {:.1} kg, a = {:.4} m, b = {:.4} m (axle masses {} / {} kg, l = {} m)",
        r.mass, r.a, r.b, veh.front_axle_mass, veh.rear_axle_mass, veh.wheelbase
    );
    let _ = writeln!(
        t,
        "  2b  run   V [m/s]  a_y [m/s²]   R=V/r   R=V²/a_y  R=a_y/r²  [m]"
    );
    for m in &r.runs {
        let _ = writeln!(
            t,
            "      {:>3}  {:>7.2}  {:>9.3}  {:>8.2}  {:>8.2}  {:>8.2}{}",
            m.run,
            m.vx,
            m.ay,
            m.radius_v_r,
            m.radius_v2_ay,
            m.radius_ay_r2,
            if r.runs_used.contains(&m.run) {
                "  (fit)"
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        t,
        "      average radius {:.2} m (median of all estimates; per-run spread {:.2} m, {:.2} .. {:.2} m); the fit uses the {} radius",
        r.radius.average,
        r.radius.spread,
        r.radius.min,
        r.radius.max,
        match r.options.radius {
            RadiusMode::Average => "average",
            RadiusMode::PerRun => "per-run (V/r)",
        }
    );
    let _ = writeln!(
        t,
        "  2c  |a_y| in [{}, {}] m/s²: {} runs, {}",
        r.options.ay_min,
        r.options.ay_max,
        r.runs_used.len(),
        if r.options.samples {
            "all samples"
        } else {
            "run means"
        }
    );
    formulation_lines(&mut t, &r.free);
    formulation_lines(&mut t, &r.fixed);
    let f = r.chosen();
    let (sp, _) = speed_text(f.understeer_gradient.value, veh.wheelbase);
    let _ = writeln!(
        t,
        "  2d  understeer gradient {} deg/g = {} rad/(m/s²) at the front wheel ({}): {}; {}",
        fmt_iv(&f.understeer_gradient_deg_per_g, 1.0, 3),
        fmt_iv(&f.understeer_gradient, 1.0, 6),
        f.name,
        cornering::verdict(f.understeer_gradient_deg_per_g.value),
        sp
    );
    let p = r.params(veh.steering_ratio, 1.0);
    let _ = writeln!(
        t,
        "  2e  yaw-velocity gain r/δ_s: {:.4} 1/s at 50 km/h, {:.4} 1/s at 100 km/h",
        p.yaw_gain(50.0 / 3.6),
        p.yaw_gain(100.0 / 3.6)
    );
    for w in &r.warnings {
        let _ = writeln!(t, "  warning: {w}");
    }
    let _ = writeln!(
        t,
        "  wrote {} ([vehicle], [cornering]){}",
        fitfile::path(fits, &r.case).display(),
        if run.figures.is_empty() {
            String::new()
        } else {
            format!(" and {} figures", run.figures.len())
        }
    );
    t
}

fn cornering_cmd(g: &Globals, a: CorneringArgs) -> Result<Output> {
    let (_, vf, cases) = cases(g, &a.case, a.all)?;
    let opts = Options {
        ay_min: a.ay_min,
        ay_max: a.ay_max,
        radius: a.radius,
        samples: a.samples,
    };
    let mut text = String::new();
    let mut js = Vec::new();
    let mut runs = Vec::new();
    for c in &cases {
        let run = cornering_case(g, &vf, c, opts, !a.no_figures)?;
        text.push_str(&cornering_text(&run, c, &g.fits_dir));
        js.push(cornering_json(&run.result));
        runs.push(run);
    }
    if runs.len() > 1 {
        let _ = writeln!(text, "\nSide by side (free intercepts):");
        let _ = write!(text, "  {:<26}", "");
        for r in &runs {
            let _ = write!(text, "{:>22}", r.result.case);
        }
        let _ = writeln!(text);
        type Row = Box<dyn Fn(&CorneringResult) -> String>;
        let rows: [(&str, Row); 7] = [
            ("mass [kg]", Box::new(|r| format!("{:.1}", r.mass))),
            (
                "a / b [m]",
                Box::new(|r| format!("{:.3} / {:.3}", r.a, r.b)),
            ),
            (
                "C1 [N/rad]",
                Box::new(|r| format!("{:.0}", r.free.c1.value)),
            ),
            (
                "C2 [N/rad]",
                Box::new(|r| format!("{:.0}", r.free.c2.value)),
            ),
            (
                "eta [deg/g]",
                Box::new(|r| format!("{:.3}", r.free.understeer_gradient_deg_per_g.value)),
            ),
            (
                "verdict",
                Box::new(|r| {
                    cornering::verdict(r.free.understeer_gradient_deg_per_g.value).to_string()
                }),
            ),
            (
                "radius [m]",
                Box::new(|r| format!("{:.2}", r.radius.average)),
            ),
        ];
        for (name, f) in rows.iter() {
            let _ = write!(text, "  {name:<26}");
            for r in &runs {
                let _ = write!(text, "{:>22}", f(&r.result));
            }
            let _ = writeln!(text);
        }
        let (u, l) = (&runs[0].result, &runs[runs.len() - 1].result);
        let _ = writeln!(
            text,
            "  from {} to {}: C1 {:+.1}%, C2 {:+.1}%, understeer gradient {:+.3} deg/g (the CG moves {:+.3} m rearwards)",
            u.case,
            l.case,
            100.0 * (l.free.c1.value / u.free.c1.value - 1.0),
            100.0 * (l.free.c2.value / u.free.c2.value - 1.0),
            l.free.understeer_gradient_deg_per_g.value - u.free.understeer_gradient_deg_per_g.value,
            l.a - u.a
        );
        if !a.no_figures {
            let refs: Vec<&CorneringResult> = runs.iter().map(|r| &r.result).collect();
            let fig = plot::cornering::yaw_gain(
                &refs,
                cases[0].steering_ratio,
                "fig_2e_yaw_gain_cases",
                "Figure 2e.2",
            );
            fig.save(&g.results_dir.join("cornering"))?;
        }
    }
    let json = if js.len() == 1 {
        js.remove(0)
    } else {
        json!({ "cases": js })
    };
    Ok(Output { text, json })
}

/// The JSON of one cornering fit.
pub fn cornering_json(r: &CorneringResult) -> serde_json::Value {
    let f = r.chosen();
    json!({
        "case": r.case, "mass": r.mass, "a": r.a, "b": r.b,
        "radius_m": r.radius.average, "radius_spread_m": r.radius.spread,
        "runs": r.runs,
        "c1": f.c1.value, "c2": f.c2.value, "c1_ci95": f.c1.ci95, "c2_ci95": f.c2.ci95,
        "correlation_c1_c2": f.correlation_c1_c2,
        "understeer_gradient": f.understeer_gradient.value,
        "understeer_gradient_deg_per_g": f.understeer_gradient_deg_per_g.value,
        "understeer_gradient_deg_per_g_ci95": f.understeer_gradient_deg_per_g.ci95,
        "verdict": cornering::verdict(f.understeer_gradient_deg_per_g.value),
        "r2_steer": f.r2_steer, "r2_beta": f.r2_beta,
        "rms_steer_rad": f.rms_steer, "rms_beta_rad": f.rms_beta,
        "steer_offset_rad": f.steer_offset.map(|o| o.value),
        "beta_offset_rad": f.beta_offset.map(|o| o.value),
        "n": f.fit.n, "dof": f.fit.dof, "s2": f.fit.s2,
        "qp_c1_c2": f.qp_c1_c2, "qp_argmin_difference": f.qp_argmin_difference,
        "ay_range": [r.options.ay_min, r.options.ay_max],
        "runs_used": r.runs_used,
        "formulation": f.name,
        "fixed_intercepts": r.fixed,
        "warnings": r.warnings,
    })
}
