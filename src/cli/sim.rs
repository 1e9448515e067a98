//! `vdyn sim jturn` and `vdyn sim lane-change`: the fitted models against the manoeuvres
//! (exercise 2j-2k).

use super::{to_json, Globals, Output};
use crate::error::{Error, Result};
use crate::io::mat::{self, MatArray};
use crate::plot;
use crate::study::dynamics::CaseModels;
use crate::study::manoeuvres::{
    self, Comparison, Manoeuvre, ManoeuvreStudy, ParamsUsed, SpeedChoice,
};
use crate::study::roll_sim::{self, RollRun};
use serde::Serialize;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Arguments of `vdyn sim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub what: What,
}

/// The manoeuvres.
#[derive(clap::Subcommand, Debug)]
pub enum What {
    /// 2j: the J-turn of Jturn_<case>.mat, models with and without relaxation.
    Jturn(SimArgs),
    /// 2k: the double lane change of lane_change_<case>.mat, and the comparison with the
    /// J-turn.
    LaneChange(SimArgs),
}

/// Options of a manoeuvre simulation.
#[derive(clap::Args, Debug)]
pub struct SimArgs {
    /// Load case.
    #[arg(long)]
    pub case: String,
    /// Fit file with [vehicle], [cornering], [yaw_inertia], [relaxation] (default
    /// <fits-dir>/<case>.toml).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Speed: km/h, `measured` (mean of vx) or `varying` (scheduled on vx sample by sample).
    /// Default: 100 km/h for the J-turn, the measured mean for the lane change.
    #[arg(long, value_parser = parse_speed)]
    pub speed: Option<SpeedChoice>,
    /// Which models: the linear ones (with and without relaxation), the nonlinear one (axle
    /// characteristics of [axle], with relaxation), the roll model of [roll] (roll or
    /// roll + relaxation, as `vdyn fit frf --model` wrote it), or all (the roll model too
    /// when the fit file has [roll]).
    #[arg(long, value_enum, default_value_t = ModelChoice::Linear)]
    pub model: ModelChoice,
    /// Write time, inputs, measured and simulated outputs to this MAT file.
    #[arg(long)]
    pub export: Option<PathBuf>,
    /// Do not write figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Use a `[relaxation]` whose fit did not converge (`converged = false`) as it stands.
    #[arg(long)]
    pub unconverged: bool,
}

/// The models a simulation runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelChoice {
    /// The linear models without and with relaxation.
    Linear,
    /// The nonlinear model (needs `vdyn fit axle`).
    Nonlinear,
    /// The single-track roll model of [roll] (needs `vdyn fit frf --model roll` or
    /// `roll+relaxation`).
    Roll,
    /// The linear and the nonlinear models, and the roll model when the fit file has [roll].
    All,
}

fn parse_speed(s: &str) -> std::result::Result<SpeedChoice, String> {
    match s {
        "measured" => Ok(SpeedChoice::Measured),
        "varying" => Ok(SpeedChoice::Varying),
        _ => match s.parse::<f64>() {
            Ok(v) if crate::plausible::SPEED_KMH.contains(v) => Ok(SpeedChoice::Kmh(v)),
            Ok(v) if v.is_finite() && v > 0.0 => Err(crate::plausible::SPEED_KMH
                .value_fault(v)
                .unwrap_or_default()),
            Ok(v) => Err(format!(
                "{v} km/h: the single-track model needs forward motion"
            )),
            Err(_) => Err(format!(
                "'{s}' is not a speed: give km/h, `measured` or `varying`"
            )),
        },
    }
}

/// The manoeuvre, case, speed and the record's zeroing.
fn header(r: &ManoeuvreStudy) -> String {
    let mut t = String::new();
    // The mean is named once: in the speed when the model runs at it, else beside it.
    let mean_used = matches!(
        (r.speed_choice, r.manoeuvre),
        (SpeedChoice::Measured, _) | (SpeedChoice::Default, Manoeuvre::LaneChange)
    );
    let record = if mean_used {
        format!(
            "record {:.2}-{:.2} km/h",
            r.speed_min * 3.6,
            r.speed_max * 3.6
        )
    } else {
        format!(
            "record mean {:.2} km/h, {:.2}-{:.2} km/h",
            r.speed_mean * 3.6,
            r.speed_min * 3.6,
            r.speed_max * 3.6
        )
    };
    let _ = writeln!(
        t,
        "{} {}: speed {} ({record})",
        match r.manoeuvre {
            Manoeuvre::Jturn => "2j  J-turn",
            Manoeuvre::LaneChange => "2k  double lane change",
        },
        r.case,
        r.speed,
    );
    let _ = writeln!(
        t,
        "    record {}",
        crate::study::wording::zeroing(r.zeros.as_ref())
    );
    t
}

/// The steady-state error's column head: the J-turn only, which ends in a steady turn.
fn steady_head(m: Manoeuvre) -> &'static str {
    match m {
        Manoeuvre::Jturn => "  steady error",
        Manoeuvre::LaneChange => "",
    }
}

/// The fit file and the parameters taken from it.
fn params_text(p: &ParamsUsed, nonlinear: bool) -> String {
    format!(
        "    parameters from {}: Izz {:.0} kg m² (no relaxation, [yaw_inertia]) and {:.0} kg m² (relaxation, [relaxation]); C1 {:.0} N/rad, C2 {:.0} N/rad ({}); k {:.0} N/m, σ1 {:.3} m, σ2 {:.3} m ([relaxation]){}\n",
        p.fit_file,
        p.izz_no_relaxation_kg_m2,
        p.izz_relaxation_kg_m2,
        p.c1_n_per_rad,
        p.c2_n_per_rad,
        p.c_source.short(),
        p.k_n_per_m,
        p.sigma_m[0],
        p.sigma_m[1],
        if nonlinear { "; the nonlinear model's axle characteristics from [axle]" } else { "" }
    )
}

/// The roll model's parameters (from `fit`'s [roll]) and its fit to the record.
fn roll_text(fit: &Path, r: &RollRun) -> String {
    let p = &r.params;
    let q = &p.roll;
    let k = p.k.map_or(String::new(), |k| format!(", k {k:.0} N/m"));
    format!(
        concat!(
            "    roll model ({}) from {} [roll]: Izz {:.0} kg m², C1 {:.0} N/rad, C2 {:.0} N/rad{k}, ",
            "K_φ {:.0} N m/rad, D_φ {:.0} N m s/rad, e1 {:.0} N/rad, e2 {:.0} N/rad; ",
            "m_s {:.0} kg, h {:.3} m, I_xx {:.0} kg m² (given)\n",
            "    roll model: fit % a_y / r {:.1} / {:.1}, RMS error a_y {:.4} m/s², r {:.4} rad/s; ",
            "peak |φ| {:.4} rad ({:.2} deg, not compared with a measured roll angle)\n"
        ),
        r.model.label(),
        fit.display(),
        p.p.izz,
        p.p.c1,
        p.p.c2,
        q.k_phi,
        q.d_phi,
        q.e1,
        q.e2,
        q.ms,
        q.h,
        q.ixx,
        r.metrics.ay.fit_percent,
        r.metrics.r.fit_percent,
        r.metrics.ay.rms_error,
        r.metrics.r.rms_error,
        r.peak_roll_rad,
        r.peak_roll_rad.to_degrees(),
        k = k,
    )
}

/// The linear models' table, their ISO 7401 response times and the record's range.
fn linear_text(r: &ManoeuvreStudy) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "    {:<24} {:>10} {:>8} {:>11}{}",
        "model / output",
        "RMS error",
        "fit %",
        "peak error",
        steady_head(r.manoeuvre)
    );
    for (name, m) in [
        ("no relaxation, a_y [m/s²]", &r.rigid.ay),
        ("no relaxation, r [rad/s]", &r.rigid.r),
        ("relaxation, a_y [m/s²]", &r.relaxed.ay),
        ("relaxation, r [rad/s]", &r.relaxed.r),
    ] {
        let _ = write!(
            t,
            "    {name:<24} {:>10.4} {:>8.1} {:>11.4}",
            m.rms_error, m.fit_percent, m.peak_error
        );
        // The lane change ends swerving back, never in a steady state.
        if r.manoeuvre == Manoeuvre::Jturn {
            let _ = write!(t, " {:>13.4}", m.steady_state_error);
        }
        t.push('\n');
    }
    for row in &r.response_times {
        // With its 95% interval (see `ResponseInterval`).
        let f = |x: Option<f64>, ci: Option<[f64; 2]>| match (x, ci) {
            (Some(v), Some(ci)) => {
                format!("{} s", crate::study::derived::with_interval(v, ci, 3))
            }
            (Some(v), None) => format!("{v:.3} s"),
            (None, _) => "-".to_string(),
        };
        let _ = writeln!(
            t,
            "    ISO 7401 {:<14} a_y: response {} peak {};  r: response {} peak {}",
            row.source,
            f(row.ay.response_time, row.response_time_ci95[0]),
            crate::study::wording::peak(
                row.ay.peak,
                row.peak_ci95[0],
                row.overshooting_draws.map(|n| n[0])
            ),
            f(row.r.response_time, row.response_time_ci95[1]),
            crate::study::wording::peak(
                row.r.peak,
                row.peak_ci95[1],
                row.overshooting_draws.map(|n| n[1])
            )
        );
    }
    let _ = writeln!(t, "    peak |a_y| {:.2} m/s² (linear range fitted up to {:.1}); 90% of the steering power below {:.2} Hz", r.peak_ay, r.linear_range, r.steer_f90_hz);
    t
}

/// The J-turn against lane-change comparison of one case.
pub fn comparison_text(c: &Comparison) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "    J-turn against lane change ({}): fit % a_y / r",
        c.case
    );
    let _ = writeln!(t, "      {:<16} {:>16} {:>16}", "", "J-turn", "lane change");
    for (name, j, l) in [
        ("no relaxation", c.jturn_rigid, c.lane_rigid),
        ("relaxation", c.jturn_relaxed, c.lane_relaxed),
    ] {
        let _ = writeln!(
            t,
            "      {name:<16} {:>7.1} / {:>6.1} {:>8.1} / {:>6.1}",
            j[0], j[1], l[0], l[1]
        );
    }
    let _ = writeln!(t, "      peak |a_y| {:.2} vs {:.2} m/s² (linear range {:.1}); speed varies {:.1}% vs {:.1}%; 90% of steering power below {:.2} vs {:.2} Hz",
        c.peak_ay[0], c.peak_ay[1], c.linear_range, c.speed_variation_percent[0], c.speed_variation_percent[1], c.steer_f90_hz[0], c.steer_f90_hz[1]);
    t
}

/// The record and the simulations of the models chosen: the linear ones (`ay_model`,
/// `ay_model_relaxation`, ...) and the nonlinear one at the measured speed
/// (`ay_model_nonlinear`, `r_model_nonlinear`).
fn export(
    path: &Path,
    r: &ManoeuvreStudy,
    linear: bool,
    nonlinear: Option<&[Vec<f64>; 2]>,
    roll: Option<&[Vec<f64>; 3]>,
) -> Result<()> {
    let d = &r.data;
    let s = &r.sims;
    let mut a = vec![
        MatArray::column("t", d.t.clone()),
        MatArray::column("delta_s", d.delta_s.clone()),
        MatArray::column("vx", d.vx.clone()),
        MatArray::column("ay", d.ay.clone()),
        MatArray::column("r", d.r.clone()),
    ];
    if linear {
        a.extend([
            MatArray::column("ay_model", s[0].clone()),
            MatArray::column("r_model", s[1].clone()),
            MatArray::column("ay_model_relaxation", s[2].clone()),
            MatArray::column("r_model_relaxation", s[3].clone()),
        ]);
    }
    if let Some(n) = nonlinear {
        a.extend([
            MatArray::column("ay_model_nonlinear", n[0].clone()),
            MatArray::column("r_model_nonlinear", n[1].clone()),
        ]);
    }
    if let Some(n) = roll {
        a.extend([
            MatArray::column("ay_model_roll", n[0].clone()),
            MatArray::column("r_model_roll", n[1].clone()),
            MatArray::column("roll_model_roll", n[2].clone()),
        ]);
    }
    crate::io::atomic::write_export(path, &mat::encode(&a, "vdyn sim export"))
}

/// The JSON of `vdyn sim`: `result`, `jturn` and `comparison` hold the linear models and are
/// left out with `--model nonlinear`; `nonlinear` is there with `--model nonlinear|all`.
#[derive(Serialize)]
struct SimOutput<'a> {
    case: &'a str,
    manoeuvre: Manoeuvre,
    speed: &'a crate::study::manoeuvres::RunSpeed,
    params: &'a ParamsUsed,
    #[serde(skip_serializing_if = "Option::is_none")]
    result: Option<&'a ManoeuvreStudy>,
    #[serde(skip_serializing_if = "Option::is_none")]
    jturn: Option<&'a ManoeuvreStudy>,
    #[serde(skip_serializing_if = "Option::is_none")]
    comparison: Option<Comparison>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nonlinear: Option<crate::study::axle::NonlinearRun>,
    #[serde(skip_serializing_if = "Option::is_none")]
    roll: Option<&'a RollRun>,
}

/// Runs `vdyn sim`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let folder = g.folder();
    let (which, args) = match a.what {
        What::Jturn(s) => (Manoeuvre::Jturn, s),
        What::LaneChange(s) => (Manoeuvre::LaneChange, s),
    };
    let (vf, _) = folder.cases(std::slice::from_ref(&args.case), false)?;
    let fit = args
        .params
        .clone()
        .unwrap_or_else(|| folder.fit_path(&args.case));
    let models = CaseModels::from_fit_allowing(&fit, &args.case, args.unconverged)?;
    let speed = args.speed.unwrap_or(SpeedChoice::Default);
    let res = manoeuvres::run(&folder, &vf, &models, which, speed)?;
    let linear = matches!(args.model, ModelChoice::Linear | ModelChoice::All);
    let with_nonlinear = matches!(args.model, ModelChoice::Nonlinear | ModelChoice::All);
    let roll = match args.model {
        ModelChoice::Roll => Some(roll_sim::run(&fit, &models, &res)?),
        ModelChoice::All if models.roll.is_some() => Some(roll_sim::run(&fit, &models, &res)?),
        _ => None,
    };
    let params = ParamsUsed::of(&fit, &models);
    let mut t = header(&res);
    if linear || with_nonlinear {
        t.push_str(&params_text(&params, with_nonlinear));
    }
    for w in &res.warnings {
        let _ = writeln!(t, "  warning: {w}");
    }
    if linear {
        t.push_str(&linear_text(&res));
    }
    // The lane change is compared with the J-turn of the same case when that file exists.
    let jt = if linear && which == Manoeuvre::LaneChange {
        manoeuvres::run(
            &folder,
            &vf,
            &models,
            Manoeuvre::Jturn,
            SpeedChoice::Default,
        )
        .ok()
    } else {
        None
    };
    let comparison = jt.as_ref().map(|j| manoeuvres::compare(j, &res));
    if let Some(c) = &comparison {
        t.push_str(&comparison_text(c));
    }
    let nonlinear = if with_nonlinear {
        let nl = crate::study::axle::model_from_fit(&fit, &args.case, &folder.brush()?)?;
        let run = crate::study::axle::nonlinear_run(&nl, &res);
        let _ = writeln!(
            t,
            "    nonlinear model: axle characteristics of [axle]; Izz {:.0} kg m², k {:.0} N/m ([relaxation]){}",
            nl.p.izz,
            params.k_n_per_m,
            nl.sigma.map_or(String::new(), |s| format!(
                ", σ1 = C1/k {:.3} m, σ2 = C2/k {:.3} m with the C1, C2 that fit held",
                s[0], s[1]
            ))
        );
        let _ = write!(
            t,
            "    nonlinear model (axle characteristics, relaxation): fit % a_y / r {:.1} / {:.1} at constant speed, {:.1} / {:.1} at the measured speed",
            run.ay_fit[1], run.r_fit[1], run.ay_fit[2], run.r_fit[2]
        );
        if linear {
            let _ = write!(
                t,
                " (linear with relaxation {:.1} / {:.1})",
                run.ay_fit[0], run.r_fit[0]
            );
        }
        t.push('\n');
        Some(run)
    } else {
        None
    };
    if let Some(rr) = &roll {
        t.push_str(&roll_text(&fit, rr));
    } else if args.model == ModelChoice::All {
        let _ = writeln!(t, "    roll model: not run ({} has no [roll]; `vdyn fit frf --model roll+relaxation` writes it)", fit.display());
    }
    // The figure shows the linear models.
    if linear && !args.no_figures {
        plot::sim::manoeuvre(&res).save(&g.results_dir.join("sim"), g.png)?;
    }
    if let Some(p) = &args.export {
        if p.is_dir() {
            return Err(Error::file(p, "is a folder", "give a .mat file name"));
        }
        export(
            p,
            &res,
            linear,
            nonlinear.as_ref().map(|n| &n.sims),
            roll.as_ref().map(|r| &r.sims),
        )?;
        let _ = writeln!(t, "    exported {}", p.display());
    }
    let json = to_json(&SimOutput {
        case: &res.case,
        manoeuvre: res.manoeuvre,
        speed: &res.speed,
        params: &params,
        result: linear.then_some(&res),
        jturn: jt.as_ref(),
        comparison,
        nonlinear,
        roll: roll.as_ref(),
    })?;
    Ok(Output { text: t, json })
}
