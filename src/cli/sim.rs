//! `vdyn sim jturn` and `vdyn sim lane-change`: the fitted models against the manoeuvres
//! (exercise 2j-2k).

use super::{Globals, Output};
use crate::error::{Error, Result};
use crate::io::config::VehicleFile;
use crate::io::handling::{self, FileKind, HandlingData};
use crate::io::{fitfile, mat};
use crate::plot::{Figure, Panel, Series, Style};
use crate::signal;
use crate::sim::{self, Metrics, Model, ResponseTimes, Speed};
use serde::Serialize;
use serde_json::json;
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
    #[arg(long)]
    pub speed: Option<String>,
    /// Write time, inputs, measured and simulated outputs to this MAT file.
    #[arg(long)]
    pub export: Option<PathBuf>,
    /// Do not write figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Results of one manoeuvre.
#[derive(Clone, Debug, Serialize)]
pub struct ManoeuvreResult {
    /// Case.
    pub case: String,
    /// "jturn" or "lane_change".
    pub manoeuvre: String,
    /// Speed used (description).
    pub speed: String,
    /// Mean measured speed [m/s] and its range.
    pub speed_mean: f64,
    /// Smallest measured speed [m/s].
    pub speed_min: f64,
    /// Largest measured speed [m/s].
    pub speed_max: f64,
    /// Metrics per (model, output): rigid/relaxed × ay/r.
    pub rigid_ay: Metrics,
    /// Rigid, r.
    pub rigid_r: Metrics,
    /// Relaxed, ay.
    pub relaxed_ay: Metrics,
    /// Relaxed, r.
    pub relaxed_r: Metrics,
    /// ISO 7401 response times of measurement and models (a_y then r), J-turn only.
    pub response_times: Vec<(String, ResponseTimes, ResponseTimes)>,
    /// Peak |a_y| measured [m/s²].
    pub peak_ay: f64,
    /// Upper end of the fitted linear range [m/s²].
    pub linear_range: f64,
    /// Frequency below which 90% of the steering power lies [Hz].
    pub steer_f90_hz: f64,
}

/// Both models from a fit file, with an error naming the fit command for a missing section.
pub fn models(path: &Path, case: &str) -> Result<(Model, Model, f64)> {
    if !path.exists() {
        return Err(Error::file(path, "fit file not found", format!("run `vdyn fit cornering --case {case}` and `vdyn fit frf --case {case} --relaxation` first, or give --params FILE")));
    }
    let (p2, p4, k, t) = super::frf::models_from_path(path, case)?;
    // [cornering] exists: params_from_fit required it.
    let range = t
        .get("cornering")
        .and_then(|c| c.get("ay_range"))
        .and_then(|v| v.as_array())
        .and_then(|a| a.get(1))
        .and_then(|v| v.as_float())
        .unwrap_or(4.0);
    Ok((Model::Rigid(p2), Model::Relaxed(p4, k), range))
}

fn parse_speed(
    opt: Option<&str>,
    default_measured: bool,
    d: &HandlingData,
) -> Result<(Speed, String)> {
    let mean = signal::mean(&d.vx);
    match opt {
        None if default_measured => Ok((
            Speed::Constant(mean),
            format!("measured mean {:.2} km/h", mean * 3.6),
        )),
        None => Ok((Speed::Constant(100.0 / 3.6), "100 km/h".into())),
        Some("measured") => Ok((
            Speed::Constant(mean),
            format!("measured mean {:.2} km/h", mean * 3.6),
        )),
        Some("varying") => {
            if d.vx.iter().any(|v| *v <= 0.5) {
                return Err(Error::file(
                    &d.path,
                    "vx falls to zero: the model cannot be scheduled on it",
                    "use a constant --speed",
                ));
            }
            Ok((
                Speed::Varying(d.vx.clone()),
                "measured vx, sample by sample".into(),
            ))
        }
        Some(s) => {
            let v: f64 = s.parse().map_err(|_| {
                Error::input(
                    "--speed",
                    format!("'{s}' is not a speed"),
                    "give km/h, `measured` or `varying`",
                )
            })?;
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(
                    "--speed",
                    format!("{v} km/h: the single-track model needs forward motion"),
                    "give a positive speed",
                ));
            }
            Ok((Speed::Constant(v / 3.6), format!("{v} km/h")))
        }
    }
}

/// Runs one manoeuvre; returns the result, the simulated signals and the figure.
#[allow(clippy::type_complexity)]
pub fn run_manoeuvre(
    g: &Globals,
    vf: &VehicleFile,
    case: &str,
    jturn: bool,
    params: Option<&Path>,
    speed: Option<&str>,
) -> Result<(ManoeuvreResult, HandlingData, [Vec<f64>; 4], Figure)> {
    let fit = params
        .map(Path::to_path_buf)
        .unwrap_or_else(|| fitfile::path(&g.fits_dir, case));
    let (rigid, relaxed, range) = models(&fit, case)?;
    let name = if jturn {
        format!("Jturn_{case}.mat")
    } else {
        format!("lane_change_{case}.mat")
    };
    let d = handling::load(&g.data_dir.join(&name), FileKind::Dynamic, &vf.channels)?;
    let (sp, desc) = parse_speed(speed, !jturn, &d)?;
    let dt = d.dt();
    let (ay1, r1) = sim::simulate(&rigid, &d.delta_s, dt, &sp);
    let (ay2, r2) = sim::simulate(&relaxed, &d.delta_s, dt, &sp);
    let mut rt = Vec::new();
    if jturn {
        rt.push((
            "measured".to_string(),
            sim::response_times(&d.t, &d.delta_s, &d.ay),
            sim::response_times(&d.t, &d.delta_s, &d.r),
        ));
        rt.push((
            "no relaxation".to_string(),
            sim::response_times(&d.t, &d.delta_s, &ay1),
            sim::response_times(&d.t, &d.delta_s, &r1),
        ));
        rt.push((
            "relaxation".to_string(),
            sim::response_times(&d.t, &d.delta_s, &ay2),
            sim::response_times(&d.t, &d.delta_s, &r2),
        ));
    }
    let (vmin, vmax) =
        d.vx.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
    let res = ManoeuvreResult {
        case: case.into(),
        manoeuvre: if jturn {
            "jturn".into()
        } else {
            "lane_change".into()
        },
        speed: desc,
        speed_mean: signal::mean(&d.vx),
        speed_min: vmin,
        speed_max: vmax,
        rigid_ay: sim::metrics(&d.ay, &ay1, dt),
        rigid_r: sim::metrics(&d.r, &r1, dt),
        relaxed_ay: sim::metrics(&d.ay, &ay2, dt),
        relaxed_r: sim::metrics(&d.r, &r2, dt),
        response_times: rt,
        peak_ay: d.ay.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        linear_range: range,
        steer_f90_hz: sim::power_frequency(&d.delta_s, d.fs, 0.9),
    };
    let fig = figure(&res, &d, [&ay1, &r1, &ay2, &r2]);
    Ok((res, d, [ay1, r1, ay2, r2], fig))
}

fn figure(res: &ManoeuvreResult, d: &HandlingData, s: [&Vec<f64>; 4]) -> Figure {
    let mut pa = Panel::new("time t [s]", "lateral acceleration a_y [m/s²]");
    let mut pr = Panel::new("time t [s]", "yaw velocity r [deg/s]");
    pa.add(Series::new(
        "measured",
        d.t.clone(),
        d.ay.clone(),
        Style::Solid,
        0,
    ));
    pa.add(Series::new(
        "model, no relaxation",
        d.t.clone(),
        s[0].clone(),
        Style::Dashed,
        1,
    ));
    pa.add(Series::new(
        "model, relaxation",
        d.t.clone(),
        s[2].clone(),
        Style::Dotted,
        2,
    ));
    let deg = |x: &[f64]| x.iter().map(|v| v.to_degrees()).collect::<Vec<_>>();
    pr.add(Series::new(
        "measured",
        d.t.clone(),
        deg(&d.r),
        Style::Solid,
        0,
    ));
    pr.add(Series::new(
        "model, no relaxation",
        d.t.clone(),
        deg(s[1]),
        Style::Dashed,
        1,
    ));
    pr.add(Series::new(
        "model, relaxation",
        d.t.clone(),
        deg(s[3]),
        Style::Dotted,
        2,
    ));
    let (stem, num, what) = if res.manoeuvre == "jturn" {
        (
            format!("fig_2j_jturn_{}", res.case),
            format!("Figure 2j.1 ({})", res.case),
            "J-turn",
        )
    } else {
        (
            format!("fig_2k_lane_change_{}", res.case),
            format!("Figure 2k.1 ({})", res.case),
            "double lane change",
        )
    };
    pa.legend_left = res.manoeuvre != "jturn";
    Figure::new(
        &stem,
        &num,
        &format!(
            "{what}: measurement and fitted models ({}, {})",
            res.case, res.speed
        ),
        vec![pa, pr],
    )
}

/// Text of one manoeuvre.
pub fn text(r: &ManoeuvreResult) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{} {}: speed {} (measured {:.2} km/h mean, {:.2}-{:.2} km/h)",
        if r.manoeuvre == "jturn" {
            "2j  J-turn"
        } else {
            "2k  double lane change"
        },
        r.case,
        r.speed,
        r.speed_mean * 3.6,
        r.speed_min * 3.6,
        r.speed_max * 3.6
    );
    let _ = writeln!(
        t,
        "    {:<24} {:>10} {:>8} {:>11} {:>13}",
        "model / output", "RMS error", "fit %", "peak error", "steady error"
    );
    for (name, m) in [
        ("no relaxation, a_y [m/s²]", &r.rigid_ay),
        ("no relaxation, r [rad/s]", &r.rigid_r),
        ("relaxation, a_y [m/s²]", &r.relaxed_ay),
        ("relaxation, r [rad/s]", &r.relaxed_r),
    ] {
        let _ = writeln!(
            t,
            "    {name:<24} {:>10.4} {:>8.1} {:>11.4} {:>13.4}",
            m.rms_error, m.fit_percent, m.peak_error, m.steady_state_error
        );
    }
    for (name, a, b) in &r.response_times {
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3} s"));
        let _ = writeln!(
            t,
            "    ISO 7401 {name:<14} a_y: response {} peak {};  r: response {} peak {}",
            f(a.response_time),
            f(a.peak_response_time),
            f(b.response_time),
            f(b.peak_response_time)
        );
    }
    let _ = writeln!(t, "    peak |a_y| {:.2} m/s² (linear range fitted up to {:.1}); 90% of the steering power below {:.2} Hz", r.peak_ay, r.linear_range, r.steer_f90_hz);
    t
}

fn export(path: &Path, d: &HandlingData, s: &[Vec<f64>; 4]) -> Result<()> {
    use mat::MatArray;
    mat::write(
        path,
        &[
            MatArray::column("t", d.t.clone()),
            MatArray::column("delta_s", d.delta_s.clone()),
            MatArray::column("vx", d.vx.clone()),
            MatArray::column("ay", d.ay.clone()),
            MatArray::column("r", d.r.clone()),
            MatArray::column("ay_model", s[0].clone()),
            MatArray::column("r_model", s[1].clone()),
            MatArray::column("ay_model_relaxation", s[2].clone()),
            MatArray::column("r_model_relaxation", s[3].clone()),
        ],
        "vdyn sim export",
    )
}

/// The J-turn against lane-change comparison of one case.
pub fn comparison(j: &ManoeuvreResult, l: &ManoeuvreResult) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "    J-turn against lane change ({}): fit % a_y / r",
        j.case
    );
    let _ = writeln!(t, "      {:<16} {:>16} {:>16}", "", "J-turn", "lane change");
    let _ = writeln!(
        t,
        "      {:<16} {:>7.1} / {:>6.1} {:>8.1} / {:>6.1}",
        "no relaxation",
        j.rigid_ay.fit_percent,
        j.rigid_r.fit_percent,
        l.rigid_ay.fit_percent,
        l.rigid_r.fit_percent
    );
    let _ = writeln!(
        t,
        "      {:<16} {:>7.1} / {:>6.1} {:>8.1} / {:>6.1}",
        "relaxation",
        j.relaxed_ay.fit_percent,
        j.relaxed_r.fit_percent,
        l.relaxed_ay.fit_percent,
        l.relaxed_r.fit_percent
    );
    let _ = writeln!(t, "      peak |a_y| {:.2} vs {:.2} m/s² (linear range {:.1}); speed varies {:.1}% vs {:.1}%; 90% of steering power below {:.2} vs {:.2} Hz",
        j.peak_ay, l.peak_ay, l.linear_range, 100.0 * (j.speed_max - j.speed_min) / j.speed_mean, 100.0 * (l.speed_max - l.speed_min) / l.speed_mean, j.steer_f90_hz, l.steer_f90_hz);
    t
}

/// Runs `vdyn sim`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let vpath = g.data_dir.join("vehicle.toml");
    let vf = VehicleFile::load(&vpath)?;
    let (jt, args) = match a.what {
        What::Jturn(s) => (true, s),
        What::LaneChange(s) => (false, s),
    };
    vf.case(&vpath, &args.case)?;
    let (res, d, sims, fig) = run_manoeuvre(
        g,
        &vf,
        &args.case,
        jt,
        args.params.as_deref(),
        args.speed.as_deref(),
    )?;
    let mut t = text(&res);
    let mut j = json!({"result": res});
    if !jt {
        if let Ok((jr, _, _, _)) =
            run_manoeuvre(g, &vf, &args.case, true, args.params.as_deref(), None)
        {
            t.push_str(&comparison(&jr, &res));
            j["jturn"] = serde_json::to_value(&jr).unwrap_or_default();
        }
    }
    if !args.no_figures {
        fig.save(&g.results_dir.join("sim"))?;
    }
    if let Some(p) = &args.export {
        export(p, &d, &sims)?;
        let _ = writeln!(t, "    exported {}", p.display());
    }
    Ok(Output { text: t, json: j })
}
