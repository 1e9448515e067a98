//! `vdyn fit frf` and `vdyn eigen`: exercise 2f-2i.

use super::{Globals, Output};
use crate::error::{Error, Result};
use crate::ident::frf::{self, Band, FrfData, FrfProblem, FrfResult};
use crate::io::config::{VehicleCase, VehicleFile};
use crate::io::fitfile;
use crate::io::handling::{self, FileKind};
use crate::lti::Mode;
use crate::model::single_track::Params;
use crate::plot;
use crate::signal::{self, Welch};
use serde_json::json;
use std::fmt::Write;
use std::path::Path;

/// Arguments of `vdyn fit frf`.
#[derive(clap::Args, Debug)]
pub struct FrfArgs {
    /// Load case(s).
    #[arg(long)]
    pub case: Vec<String>,
    /// Every case of vehicle.toml.
    #[arg(long)]
    pub all: bool,
    /// Also fit the tyre lateral stiffness k (relaxation σ_i = C_i/k) and write [relaxation].
    #[arg(long)]
    pub relaxation: bool,
    /// Print the A, B, C, D matrices of the relaxation model at the test speed.
    #[arg(long)]
    pub show_matrices: bool,
    /// Welch window length [samples] (Hann).
    #[arg(long, default_value_t = 1024)]
    pub window: usize,
    /// Window overlap (fraction).
    #[arg(long, default_value_t = 0.5)]
    pub overlap: f64,
    /// Lowest frequency of the fit band [Hz].
    #[arg(long, default_value_t = 0.1)]
    pub f_min: f64,
    /// Highest frequency of the fit band [Hz].
    #[arg(long, default_value_t = 3.0)]
    pub f_max: f64,
    /// Coherence threshold of the fit band.
    #[arg(long, default_value_t = 0.8)]
    pub coherence: f64,
    /// Do not write figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Single-track parameters from the [vehicle] and [cornering] sections of a fit file.
pub fn params_from_fit(path: &Path, case: &str) -> Result<(toml::Table, Params)> {
    if !path.exists() {
        return Err(Error::file(
            path,
            "fit file not found",
            format!("run `vdyn fit cornering --case {case}` first"),
        ));
    }
    let t = fitfile::read(path)?;
    let cmd = format!("vdyn fit cornering --case {case}");
    let v = fitfile::section(&t, path, "vehicle", &cmd)?;
    let c = fitfile::section(&t, path, "cornering", &cmd)?;
    let n = |s: &toml::Table, sec: &str, k: &str| fitfile::number(s, path, sec, k);
    let p = Params {
        m: n(v, "vehicle", "mass")?,
        a: n(v, "vehicle", "a")?,
        b: n(v, "vehicle", "b")?,
        c1: n(c, "cornering", "c1")?,
        c2: n(c, "cornering", "c2")?,
        izz: 1.0,
        is: n(v, "vehicle", "steering_ratio")?,
    };
    for (k, x) in [
        ("mass", p.m),
        ("a", p.a),
        ("b", p.b),
        ("c1", p.c1),
        ("c2", p.c2),
        ("steering_ratio", p.is),
    ] {
        if x.is_nan() || x <= 0.0 {
            return Err(Error::file(
                path,
                format!("{k} = {x} must be positive"),
                format!("re-run `{cmd}`"),
            ));
        }
    }
    Ok((t, p))
}

/// Everything the FRF fit of one case produced.
pub struct FrfRun {
    /// Case.
    pub case: String,
    /// The fits.
    pub result: FrfResult,
    /// Data.
    pub data: FrfData,
    /// Model parameters with C1, C2.
    pub base: Params,
    /// Speed spread (std, min, max) [m/s].
    pub speed_spread: (f64, f64, f64),
}

/// Options of the FRF estimate and fit.
#[derive(Clone, Copy, Debug)]
pub struct FrfOptions {
    /// Window length.
    pub window: usize,
    /// Overlap fraction.
    pub overlap: f64,
    /// Band.
    pub band: Band,
}

/// Runs the FRF fit of one case; writes the fit file (and figures when asked).
pub fn frf_case(
    g: &Globals,
    vf: &VehicleFile,
    veh: &VehicleCase,
    o: FrfOptions,
    relaxation: bool,
    figures: bool,
) -> Result<FrfRun> {
    let fit_path = fitfile::path(&g.fits_dir, &veh.case);
    let (_, base) = params_from_fit(&fit_path, &veh.case)?;
    let file = g.data_dir.join(format!("pseudo_random_{}.mat", veh.case));
    let d = handling::load(&file, FileKind::Dynamic, &vf.channels)?;
    if !(0.0..0.95).contains(&o.overlap) {
        return Err(Error::input(
            "--overlap",
            format!("{} must be in [0, 0.95)", o.overlap),
            "e.g. --overlap 0.5",
        ));
    }
    let welch = Welch {
        fs: d.fs,
        nperseg: o.window,
        noverlap: (o.window as f64 * o.overlap).round() as usize,
    };
    let what = file.display().to_string();
    let eay = welch.h1(&d.delta_s, &d.ay, &what)?;
    let er = welch.h1(&d.delta_s, &d.r, &what)?;
    let data = FrfData::from_estimates(&eay, &er);
    let u = signal::mean(&d.vx);
    let sd = signal::std_dev(&d.vx);
    let (vmin, vmax) =
        d.vx.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
    if u.is_nan() || u <= 1.0 {
        return Err(Error::file(
            &file,
            format!("mean speed {u:.3} m/s: the single-track model needs forward motion"),
            "check the vx channel",
        ));
    }
    let mut result = frf::fit(&data, base, u, o.band, &what)?;
    if (vmax - vmin) / u > 0.05 {
        result.warnings.push(format!(
            "the speed varies by {:.1}% ({:.1} to {:.1} km/h): the FRFs mix speeds",
            100.0 * (vmax - vmin) / u,
            vmin * 3.6,
            vmax * 3.6
        ));
    }
    let izz = result.yaw.estimates[0].clone();
    let yaw = json!({
        "izz": izz.value, "izz_ci95": izz.ci95, "izz_rule_of_thumb": result.izz_rule_of_thumb,
        "dynamic_index": izz.value / result.izz_rule_of_thumb,
        "speed_ms": u, "speed_std_ms": sd, "band_hz": [o.band.f_min, o.band.f_max], "coherence_min": o.band.coherence,
        "band_points": result.band_f.len(), "window": o.window, "overlap": o.overlap, "segments": data.segments,
        "metrics": result.yaw_metrics, "rule_of_thumb_metrics": result.rule_metrics,
        "s2": result.yaw.s2, "dof": result.yaw.dof, "warnings": result.yaw.warnings,
    });
    let rv = result.relax.values();
    let relax = json!({
        "k": rv[1], "k_ci95": result.relax.estimates[1].ci95, "izz": rv[0], "izz_ci95": result.relax.estimates[0].ci95,
        "sigma1": result.sigma[0], "sigma2": result.sigma[1],
        "sigma1_ci95": [base.c1 / result.relax.estimates[1].ci95[1], base.c1 / result.relax.estimates[1].ci95[0].max(1.0)],
        "sigma2_ci95": [base.c2 / result.relax.estimates[1].ci95[1], base.c2 / result.relax.estimates[1].ci95[0].max(1.0)],
        "correlation_izz_k": result.relax.correlation[0][1],
        "metrics": result.relax_metrics, "f_statistic": result.f_statistic, "f_test_p": result.f_test_p,
        "supported": result.relaxation_supported, "speed_ms": u, "s2": result.relax.s2, "dof": result.relax.dof,
        "warnings": result.warnings,
    });
    let mut sections = vec![("yaw_inertia".to_string(), fitfile::to_table(&yaw)?)];
    if relaxation {
        sections.push(("relaxation".to_string(), fitfile::to_table(&relax)?));
    }
    let fname = file
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    fitfile::update(
        &fit_path,
        &veh.case,
        &[(fname, fitfile::sha256(&file)?)],
        sections,
    )?;
    if figures {
        for f in bode_figures(&veh.case, &data, &result, base, u, relaxation) {
            f.save(&g.results_dir.join("frf"))?;
        }
    }
    Ok(FrfRun {
        case: veh.case.clone(),
        result,
        data,
        base,
        speed_spread: (sd, vmin, vmax),
    })
}

/// The Bode figures 2f (and 2h with relaxation).
pub fn bode_figures(
    case: &str,
    data: &FrfData,
    r: &FrfResult,
    base: Params,
    u: f64,
    relaxation: bool,
) -> Vec<plot::Figure> {
    let idx: Vec<usize> = {
        let fb = &r.band_f;
        (0..data.f.len())
            .filter(|&i| fb.contains(&data.f[i]))
            .collect()
    };
    let mk = |relax: bool| FrfProblem {
        data,
        idx: idx.clone(),
        base,
        u,
        relaxation: relax,
    };
    let (rule_ay, rule_r) = mk(false).curves(&[r.izz_rule_of_thumb]);
    let (fit_ay, fit_r) = mk(false).curves(&r.yaw.values());
    let (rel_ay, rel_r) = mk(true).curves(&r.relax.values());
    let meas = plot::frf::BodeCurve {
        label: "measured (H1, band)".into(),
        ay: &data.h_ay,
        r: &data.h_r,
    };
    let coh = (&data.coh_ay[..], &data.coh_r[..]);
    let mut figs = vec![plot::frf::bode(
        &format!("fig_2f_bode_{case}"),
        &format!("Figure 2f.1 ({case})"),
        &format!(
            "FRFs from random steering, 2-state model ({case}, {:.1} km/h)",
            u * 3.6
        ),
        &data.f,
        &idx,
        &meas,
        coh,
        &[
            plot::frf::BodeCurve {
                label: format!("Izz = m a b = {:.0} kg m²", r.izz_rule_of_thumb),
                ay: &rule_ay,
                r: &rule_r,
            },
            plot::frf::BodeCurve {
                label: format!("fitted Izz = {:.0} kg m²", r.yaw.values()[0]),
                ay: &fit_ay,
                r: &fit_r,
            },
        ],
    )];
    if relaxation {
        figs.push(plot::frf::bode(
            &format!("fig_2h_bode_{case}"),
            &format!("Figure 2h.1 ({case})"),
            &format!("FRFs without and with tyre relaxation ({case})"),
            &data.f,
            &idx,
            &meas,
            coh,
            &[
                plot::frf::BodeCurve {
                    label: format!("no relaxation, Izz {:.0}", r.yaw.values()[0]),
                    ay: &fit_ay,
                    r: &fit_r,
                },
                plot::frf::BodeCurve {
                    label: format!(
                        "relaxation σ1 {:.2} m, σ2 {:.2} m, Izz {:.0}",
                        r.sigma[0],
                        r.sigma[1],
                        r.relax.values()[0]
                    ),
                    ay: &rel_ay,
                    r: &rel_r,
                },
            ],
        ));
    }
    figs
}

fn matrix_text(name: &str, m: &nalgebra::DMatrix<f64>) -> String {
    let mut t = format!("    {name} =\n");
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols())
            .map(|j| format!("{:>13.5e}", m[(i, j)]))
            .collect();
        let _ = writeln!(t, "      [{}]", row.join(" "));
    }
    t
}

/// Text of one FRF fit.
pub fn frf_text(run: &FrfRun, relaxation: bool, show_matrices: bool, fits: &Path) -> String {
    let r = &run.result;
    let mut t = String::new();
    let (sd, vmin, vmax) = run.speed_spread;
    let _ = writeln!(t, "FRFs from random steering, case {}: speed {:.2} km/h (std {:.2}, {:.1}-{:.1} km/h), {} segments, band {} points {:.2}-{:.2} Hz",
        run.case, r.u * 3.6, sd * 3.6, vmin * 3.6, vmax * 3.6, run.data.segments, r.band_f.len(), r.band_f.first().unwrap_or(&0.0), r.band_f.last().unwrap_or(&0.0));
    let m = |x: &frf::FrfMetrics| {
        format!(
            "S {:.1}; |error| a_y {:.2} dB {:.1}°, r {:.2} dB {:.1}°",
            x.weighted_ssr, x.mag_err_db_ay, x.phase_err_deg_ay, x.mag_err_db_r, x.phase_err_deg_r
        )
    };
    let _ = writeln!(
        t,
        "  2f  rule of thumb Izz = m a b = {:.0} kg m²: {}",
        r.izz_rule_of_thumb,
        m(&r.rule_metrics)
    );
    let e = &r.yaw.estimates[0];
    let _ = writeln!(
        t,
        "      fitted Izz = {:.0} kg m², 95% [{:.0}, {:.0}] (dynamic index {:.3}): {}",
        e.value,
        e.ci95[0],
        e.ci95[1],
        e.value / r.izz_rule_of_thumb,
        m(&r.yaw_metrics)
    );
    if relaxation {
        let rv = &r.relax.estimates;
        let _ = writeln!(t, "  2h  with relaxation: k = {:.4e} N/m, 95% [{:.4e}, {:.4e}]; Izz = {:.0} kg m², 95% [{:.0}, {:.0}]; corr(Izz, k) {:+.3}",
            rv[1].value, rv[1].ci95[0], rv[1].ci95[1], rv[0].value, rv[0].ci95[0], rv[0].ci95[1], r.relax.correlation[0][1]);
        let _ = writeln!(
            t,
            "      σ1 = C1/k = {:.3} m, σ2 = C2/k = {:.3} m: {}",
            r.sigma[0],
            r.sigma[1],
            m(&r.relax_metrics)
        );
        let _ = writeln!(
            t,
            "      F-test relaxation vs none: F = {:.1}, p = {:.3e} → {}",
            r.f_statistic,
            r.f_test_p,
            if !r.relaxation_supported {
                "relaxation not supported by these data"
            } else if r.f_test_p < 0.05 {
                "relaxation improves the fit significantly"
            } else {
                "no significant improvement"
            }
        );
        if show_matrices {
            let mut p = run.base;
            p.izz = rv[0].value;
            let ss = p.state_space_relaxed(r.u, rv[1].value);
            let _ = writeln!(t, "  2g  relaxation model at {:.2} m/s, states (v, r, Fy1, Fy2), input δ_s, outputs (a_y, r):", r.u);
            t.push_str(&matrix_text("A", &ss.a));
            t.push_str(&matrix_text("B", &ss.b));
            t.push_str(&matrix_text("C", &ss.c));
            t.push_str(&matrix_text("D", &ss.d));
        }
    }
    for w in &r.warnings {
        let _ = writeln!(t, "  warning: {w}");
    }
    let _ = writeln!(
        t,
        "  wrote {} ([yaw_inertia]{})",
        fitfile::path(fits, &run.case).display(),
        if relaxation { ", [relaxation]" } else { "" }
    );
    t
}

/// JSON of one FRF fit.
pub fn frf_json(run: &FrfRun, show_matrices: bool) -> serde_json::Value {
    let r = &run.result;
    let rv = r.relax.values();
    let mut j = json!({
        "case": run.case, "speed_ms": r.u, "speed_std_ms": run.speed_spread.0,
        "izz": r.yaw.values()[0], "izz_ci95": r.yaw.estimates[0].ci95, "izz_rule_of_thumb": r.izz_rule_of_thumb,
        "k": rv[1], "k_ci95": r.relax.estimates[1].ci95, "izz_relaxation": rv[0], "izz_relaxation_ci95": r.relax.estimates[0].ci95,
        "sigma1": r.sigma[0], "sigma2": r.sigma[1], "correlation_izz_k": r.relax.correlation[0][1],
        "f_statistic": r.f_statistic, "f_test_p": r.f_test_p, "relaxation_supported": r.relaxation_supported,
        "metrics_rule_of_thumb": r.rule_metrics, "metrics_no_relaxation": r.yaw_metrics, "metrics_relaxation": r.relax_metrics,
        "band_hz": r.band_f, "segments": run.data.segments, "warnings": r.warnings,
    });
    if show_matrices {
        let mut p = run.base;
        p.izz = rv[0];
        let ss = p.state_space_relaxed(r.u, rv[1]);
        let rows = |m: &nalgebra::DMatrix<f64>| {
            (0..m.nrows())
                .map(|i| (0..m.ncols()).map(|k| m[(i, k)]).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        };
        j["matrices"] =
            json!({"a": rows(&ss.a), "b": rows(&ss.b), "c": rows(&ss.c), "d": rows(&ss.d)});
    }
    j
}

/// Runs `vdyn fit frf`.
pub fn frf_exec(g: &Globals, a: FrfArgs) -> Result<Output> {
    let (_, vf, cases) = super::fit::cases(g, &a.case, a.all)?;
    let o = FrfOptions {
        window: a.window,
        overlap: a.overlap,
        band: Band {
            f_min: a.f_min,
            f_max: a.f_max,
            coherence: a.coherence,
        },
    };
    let mut text = String::new();
    let mut js = Vec::new();
    for c in &cases {
        let run = frf_case(g, &vf, c, o, a.relaxation, !a.no_figures)?;
        text.push_str(&frf_text(&run, a.relaxation, a.show_matrices, &g.fits_dir));
        js.push(frf_json(&run, a.show_matrices));
    }
    let json = if js.len() == 1 {
        js.remove(0)
    } else {
        json!({"cases": js})
    };
    Ok(Output { text, json })
}

/// Arguments of `vdyn eigen`.
#[derive(clap::Args, Debug)]
pub struct EigenArgs {
    /// Load case(s) (default: every case of vehicle.toml).
    #[arg(long)]
    pub case: Vec<String>,
    /// Speeds of the table [km/h].
    #[arg(long, value_delimiter = ',', default_values_t = vec![50.0, 100.0, 150.0])]
    pub speeds: Vec<f64>,
    /// Do not write the figure.
    #[arg(long)]
    pub no_figures: bool,
}

/// One row of the eigenvalue table.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EigenRow {
    /// Case.
    pub case: String,
    /// With relaxation.
    pub relaxation: bool,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Modes.
    pub modes: Vec<Mode>,
}

/// Parameters of both models of a case from its fit file: (2-state, (4-state, k)).
pub fn models_from_fit(fits: &Path, case: &str) -> Result<(Params, Params, f64)> {
    let (p2, p4, k, _) = models_from_path(&fitfile::path(fits, case), case)?;
    Ok((p2, p4, k))
}

/// Both models from the fit file at `path`, and the file's table: (2-state, 4-state, k,
/// table). A missing section names the `vdyn fit` command that writes it.
pub fn models_from_path(path: &Path, case: &str) -> Result<(Params, Params, f64, toml::Table)> {
    let (t, base) = params_from_fit(path, case)?;
    let y = fitfile::section(
        &t,
        path,
        "yaw_inertia",
        &format!("vdyn fit frf --case {case}"),
    )?;
    let r = fitfile::section(
        &t,
        path,
        "relaxation",
        &format!("vdyn fit frf --case {case} --relaxation"),
    )?;
    let mut p2 = base;
    p2.izz = fitfile::number(y, path, "yaw_inertia", "izz")?;
    let mut p4 = base;
    p4.izz = fitfile::number(r, path, "relaxation", "izz")?;
    let k = fitfile::number(r, path, "relaxation", "k")?;
    if !(p2.izz > 0.0 && p4.izz > 0.0 && k > 0.0) {
        return Err(Error::file(
            path,
            "Izz and k must be positive",
            format!("re-run `vdyn fit frf --case {case} --relaxation`"),
        ));
    }
    Ok((p2, p4, k, t))
}

/// Rows, text, figure and critical speeds of `vdyn eigen`.
pub type EigenOutcome = (Vec<EigenRow>, String, plot::Figure, Vec<(String, f64)>);

/// Eigenvalue table and the figure.
pub fn eigen_run(fits: &Path, cases: &[String], speeds: &[f64]) -> Result<EigenOutcome> {
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    let mut critical = Vec::new();
    let sweep: Vec<f64> = (4..=40).map(|i| i as f64 * 5.0).collect();
    for c in cases {
        let (p2, p4, k) = models_from_fit(fits, c)?;
        for relax in [false, true] {
            let modes_at = |kmh: f64| {
                let u = kmh / 3.6;
                if relax {
                    p4.state_space_relaxed(u, k).modes()
                } else {
                    p2.state_space(u).modes()
                }
            };
            for &s in speeds {
                rows.push(EigenRow {
                    case: c.clone(),
                    relaxation: relax,
                    speed_kmh: s,
                    modes: modes_at(s),
                });
            }
            let ms: Vec<Vec<Mode>> = sweep.iter().map(|s| modes_at(*s)).collect();
            let label = format!(
                "{c}, {}",
                if relax { "relaxation" } else { "no relaxation" }
            );
            if let Some(i) = ms.iter().position(|m| m.iter().any(|x| x.re > 0.0)) {
                critical.push((label.clone(), sweep[i]));
            }
            curves.push((label, sweep.clone(), ms));
        }
    }
    let mut t = String::from("2i  case       model          speed [km/h]   eigenvalue [1/s]               f_n [Hz]   ζ [-]\n");
    for r in &rows {
        for (j, m) in r.modes.iter().enumerate() {
            let ev = if m.oscillatory {
                format!("{:.3} ± {:.3}i", m.re, m.im)
            } else {
                format!("{:.3}", m.re)
            };
            let _ = writeln!(
                t,
                "    {:<10} {:<14} {:>12}   {:<28} {:>9.3} {:>7.3}",
                if j == 0 { r.case.as_str() } else { "" },
                if j == 0 {
                    if r.relaxation {
                        "relaxation"
                    } else {
                        "2-state"
                    }
                } else {
                    ""
                },
                if j == 0 {
                    format!("{:.0}", r.speed_kmh)
                } else {
                    String::new()
                },
                ev,
                m.natural_frequency_hz,
                m.damping_ratio
            );
        }
    }
    if critical.is_empty() {
        let _ = writeln!(
            t,
            "    stable at every speed from 20 to 200 km/h (no critical speed)"
        );
    }
    for (l, v) in &critical {
        let _ = writeln!(
            t,
            "    {l}: unstable from about {v:.0} km/h (critical speed)"
        );
    }
    let fig = plot::frf::eigen_vs_speed(&curves, &critical);
    Ok((rows, t, fig, critical))
}

/// Runs `vdyn eigen`.
pub fn eigen_exec(g: &Globals, a: EigenArgs) -> Result<Output> {
    let (_, _, cases) = super::fit::cases(g, &a.case, a.case.is_empty())?;
    if a.speeds.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(Error::input(
            "--speeds",
            "speeds must be positive",
            "e.g. --speeds 50,100,150",
        ));
    }
    let names: Vec<String> = cases.iter().map(|c| c.case.clone()).collect();
    let (rows, text, fig, critical) = eigen_run(&g.fits_dir, &names, &a.speeds)?;
    if !a.no_figures {
        fig.save(&g.results_dir.join("eigen"))?;
    }
    Ok(Output {
        text,
        json: json!({"rows": rows, "critical_speeds_kmh": critical}),
    })
}
