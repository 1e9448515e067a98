//! `vdyn fit frf` and `vdyn eigen`: exercise 2f-2i.

use super::{to_json, Globals, Output};
use crate::error::Result;
use crate::ident::frf::{Band, FrfMetrics};
use crate::ident::frf_roll::{FrfModel, ParamRow, ParamStatus};
use crate::io::fitfile;
use crate::model::single_track_roll::GivenSource;
use crate::plot;
use crate::report::text;
use crate::study::dynamics::{self, CaseModels, EigenStudy, FrfOptions, FrfStudy};
use crate::study::relaxation::{Cause, Relaxation};
use crate::study::wording::p_is;
use crate::units::ms_to_kmh;
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// Arguments of `vdyn fit frf`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("cases").required(true).args(["case", "all"])))]
pub struct FrfArgs {
    /// Load case(s).
    #[arg(long)]
    pub case: Vec<String>,
    /// Every case of vehicle.toml.
    #[arg(long)]
    pub all: bool,
    /// Also fit the tyre lateral stiffness k (relaxation σ_i = C_i/k) and write [relaxation]:
    /// the same as --model relaxation.
    #[arg(long, conflicts_with = "model")]
    pub relaxation: bool,
    /// The model whose sections are written: rigid ([yaw_inertia]), relaxation (and
    /// [relaxation]), roll or roll+relaxation (and [roll]; with relaxation also
    /// [relaxation]). All four are fitted and compared either way; the table says which the
    /// data support. m_s, h and I_xx of the roll models come from [roll] of vehicle.toml, else
    /// from stated defaults; a `roll` channel in the record is fitted too.
    #[arg(long, value_enum)]
    pub model: Option<FrfModel>,
    /// Print the A, B, C, D matrices of the relaxation model at the test speed.
    #[arg(long)]
    pub show_matrices: bool,
    /// Welch window length [samples] (Hann), at least 8.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(8..))]
    pub window: u32,
    /// Window overlap, a fraction in [0, 0.95).
    #[arg(long, default_value_t = 0.5, value_parser = super::fraction(0.95))]
    pub overlap: f64,
    /// Lowest frequency of the fit band [Hz].
    #[arg(long, default_value_t = 0.1)]
    pub f_min: f64,
    /// Highest frequency of the fit band [Hz].
    #[arg(long, default_value_t = 3.0)]
    pub f_max: f64,
    /// Coherence threshold of the fit band, in [0, 1).
    #[arg(long, default_value_t = 0.8, value_parser = super::fraction(1.0))]
    pub coherence: f64,
    /// Do not write figures.
    #[arg(long)]
    pub no_figures: bool,
}

fn matrix_text(name: &str, m: &[Vec<f64>]) -> String {
    let rows: String = crate::report::text::matrix(m)
        .lines()
        .map(|l| format!("    {l}\n"))
        .collect();
    format!("    {name} =\n{rows}")
}

/// The relaxation verdict, as printed.
pub fn relaxation_verdict(s: &FrfStudy) -> &'static str {
    match s.relaxation {
        Relaxation::Supported if s.result.remainder => {
            "tyre relaxation improves the fit significantly, with a structured remainder"
        }
        Relaxation::Supported => "tyre relaxation improves the fit significantly",
        Relaxation::NotRelaxation(Cause::Roll) => {
            "the fit improves, but the lag is roll: the roll model explains it without tyre relaxation"
        }
        Relaxation::NotRelaxation(Cause::NotConverged) => {
            "not tyre relaxation: the relaxation fit did not converge"
        }
        Relaxation::NotRelaxation(Cause::LagShape) => {
            "not tyre relaxation: the lag has another shape, which neither relaxation nor the roll model explains"
        }
        Relaxation::NotRelaxation(Cause::Delay) => {
            "not tyre relaxation: a constant delay between δ_s and a_y, r explains the lag"
        }
        Relaxation::NotRelaxation(Cause::ImplausibleLengths) => {
            "not tyre relaxation: the relaxation lengths are not a tyre's"
        }
        Relaxation::NoImprovement => "relaxation does not improve the fit significantly",
    }
}

/// A parameter's value, with its noise-only 95% interval when it has one, as printed: "2144
/// [2058, 2234]" (the report's rounding); a held or given value to the unit from 1000 up
/// (as the held C1, C2 print above the table), else four significant digits: "123457", "0.125".
fn value_text(p: &ParamRow) -> String {
    match (p.status, p.ci95) {
        (ParamStatus::Estimated, Some(c)) => text::ivr(
            &crate::stats::Interval {
                value: p.value,
                ci95: c,
            },
            1.0,
        ),
        _ if p.value == 0.0 => "0".into(),
        _ => text::without_trailing_zeros(text::plain(
            p.value,
            text::sig_decimals(p.value, 4).max(0),
        )),
    }
}

/// Name of a parameter's status, as printed (an estimate's interval is in [`value_text`]).
fn status_text(p: &ParamRow) -> String {
    match (p.status, p.ci95) {
        (ParamStatus::Estimated, Some(_)) => "estimated".into(),
        (ParamStatus::Estimated, None) => "no interval (singular fit)".into(),
        (ParamStatus::AtBound, _) => "at its bound: not measurable".into(),
        (ParamStatus::Given, _) => "given".into(),
        (ParamStatus::SteadyState, _) => "fixed at the steady-state estimate".into(),
        (ParamStatus::NotIdentifiable, _) => "fixed / not identifiable".into(),
        (ParamStatus::NotMeasurable, _) => "not measurable from these data (no interval)".into(),
    }
}

/// The model comparison table.
pub fn comparison_text(run: &FrfStudy) -> String {
    let c = &run.comparison;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "  2h  model comparison on δ_s → a_y, δ_s → r ({} residuals{}):",
        c.n_residuals,
        if c.roll_channel {
            "; the roll models also fitted δ_s → φ"
        } else {
            ""
        }
    );
    let _ = writeln!(
        t,
        "      {:<17} {:>3} {:>11} {:>9} {:>10} {:>9}",
        "model", "n_p", "S", "χ²_red", "AIC", "misfit %"
    );
    for r in &c.rows {
        let _ = writeln!(
            t,
            "      {:<17} {:>3} {:>11.1} {:>9.2} {:>10.1} {:>9.2}{}",
            r.model.label(),
            r.n_params,
            r.weighted_ssr,
            r.reduced_chi2,
            r.aic,
            100.0 * r.misfit_rms,
            if r.model == run.chosen {
                "   ← supported by the data"
            } else {
                ""
            }
        );
    }
    for x in &c.tests {
        let _ = writeln!(
            t,
            "      F-test {} → {}: F = {:.2} ({}, {}), {}{}",
            x.from.label(),
            x.to.label(),
            x.f,
            x.dof.0,
            x.dof.1,
            p_is(x.p),
            if (x.from, x.to) == (FrfModel::Rigid, FrfModel::Relaxation) {
                format!(" → {}", relaxation_verdict(run))
            } else {
                String::new()
            }
        );
    }
    for m in [FrfModel::Roll, FrfModel::RollRelaxation] {
        let r = c.row(m);
        let _ = writeln!(t, "      {} parameters (noise-only 95%):", m.label());
        for p in &r.params {
            let _ = writeln!(
                t,
                "        {:<6} = {:<28} {:<12} {}",
                p.name,
                value_text(p),
                p.unit,
                status_text(p)
            );
        }
    }
    let _ = writeln!(
        t,
        "      e1, e2: the front and rear axle side force per radian of roll angle (roll steer and roll camber lumped; positive to the left, e1 < 0 or e2 > 0 is roll understeer)"
    );
    let g = &run.roll_given;
    let _ = writeln!(
        t,
        "      m_s, h, I_xx = {:.0} kg, {:.3} m, {:.0} kg m² from {}; Izz of the {} model moves by at most {:.1}% when h or I_xx change by ±25%",
        g.ms,
        g.h,
        g.ixx,
        match g.source {
            GivenSource::VehicleFile => "[roll] of vehicle.toml",
            GivenSource::Defaults => "the defaults (no [roll] in vehicle.toml)",
        },
        run.izz_sensitivity.model.label(),
        run.izz_sensitivity.max_change_percent
    );
    let _ = writeln!(
        t,
        "      relaxation: {}; the data support the {} model",
        relaxation_verdict(run),
        run.chosen.label()
    );
    t
}

/// Text of one FRF fit.
pub fn frf_text(run: &FrfStudy, model: FrfModel, show_matrices: bool, fits: &Path) -> String {
    let relaxation = model.relaxation();
    let roll = model.roll();
    let r = &run.result;
    let mut t = String::new();
    let _ = writeln!(t, "FRFs from random steering, case {}: speed {:.2} km/h (std {:.2}, {:.1}-{:.1} km/h), {} segments, band {} points {:.2}-{:.2} Hz",
        run.case, ms_to_kmh(r.u), ms_to_kmh(run.speed_std_ms), ms_to_kmh(run.speed_min_ms), ms_to_kmh(run.speed_max_ms), run.segments, r.band_f.len(), r.band_f.first().unwrap_or(&0.0), r.band_f.last().unwrap_or(&0.0));
    let h = &run.stiffness;
    let _ = writeln!(
        t,
        "  C1, C2 held: {:.0} / {:.0} N/rad, {} (covariance propagated into the intervals)",
        h.c1.value,
        h.c2.value,
        h.source.word()
    );
    let _ = writeln!(
        t,
        "  S: the weighted squared error Σ|H − Ĥ|²/σ_H² over the band (χ²-like); |error|: the largest gain and phase error of Ĥ"
    );
    let m = |x: &FrfMetrics| {
        format!(
            "S {:.0}; |error| a_y {:.2} dB {:.1}°, r {:.2} dB {:.1}°",
            x.weighted_ssr, x.mag_err_db_ay, x.phase_err_deg_ay, x.mag_err_db_r, x.phase_err_deg_r
        )
    };
    let _ = writeln!(
        t,
        "  2f  rule of thumb Izz = m a b = {:.0} kg m²: {}",
        r.izz_rule_of_thumb,
        m(&r.rule_metrics)
    );
    let e = run.izz();
    let note = crate::study::wording::undetermined_note;
    let _ = writeln!(
        t,
        "      fitted Izz = {:.0} kg m², default 95% [{:.0}, {:.0}]{} ({}; noise-only [{:.0}, {:.0}]) (dynamic index {:.3}): {}",
        e.value,
        e.ci95[0],
        e.ci95[1],
        note(run.izz_u.determination),
        run.izz_u.default_kind,
        run.izz_u.noise.ci95[0],
        run.izz_u.noise.ci95[1],
        e.value / r.izz_rule_of_thumb,
        m(&r.yaw_metrics)
    );
    let _ = writeln!(
        t,
        "      reduced χ² {:.2}, runs test p {} (no relaxation); {:.2}, {} (relaxation); {} effectively independent points",
        r.reduced_chi2[0], text::p_value(r.runs_test_p[0]), r.reduced_chi2[1], text::p_value(r.runs_test_p[1]), r.n_eff.floor()
    );
    if relaxation {
        let (k, iz) = (run.k(), run.izz_relaxed());
        let kd = text::interval_decimals(k.value, k.ci95);
        let kp = |x: f64| text::plain(x, kd);
        let _ = writeln!(t, "  2h  with relaxation: k = {} N/m, default 95% [{}, {}]{} (noise-only [{}, {}]); Izz = {:.0} kg m², default 95% [{:.0}, {:.0}]{} (noise-only [{:.0}, {:.0}]); defaults from {}; corr(Izz, k) {:+.3}",
            kp(k.value), kp(k.ci95[0]), kp(k.ci95[1]), note(run.k_u.determination), kp(run.k_u.noise.ci95[0]), kp(run.k_u.noise.ci95[1]),
            iz.value, iz.ci95[0], iz.ci95[1], note(run.izz_relaxed_u.determination), run.izz_relaxed_u.noise.ci95[0],
            run.izz_relaxed_u.noise.ci95[1], run.k_u.default_kind, r.relax.correlation[0][1]);
        let _ = writeln!(
            t,
            "      σ1 = C1/k = {:.3} m, σ2 = C2/k = {:.3} m: {}",
            run.sigma1.value,
            run.sigma2.value,
            m(&r.relax_metrics)
        );
        let _ = writeln!(t, "      amplitude model form: {}", run.amplitude);
    }
    if show_matrices {
        let mx = &run.matrices;
        let _ = writeln!(t, "  2g  relaxation model at {:.2} m/s, states (v, r, Fy1, Fy2), input δ_s, outputs (a_y, r):", mx.speed_ms);
        t.push_str(&matrix_text("A", &mx.a));
        t.push_str(&matrix_text("B", &mx.b));
        t.push_str(&matrix_text("C", &mx.c));
        t.push_str(&matrix_text("D", &mx.d));
    }
    t.push_str(&comparison_text(run));
    for w in &run.warnings {
        let _ = writeln!(t, "  warning: {w}");
    }
    let _ = writeln!(
        t,
        "  wrote {} ([yaw_inertia]{}{})",
        fitfile::path(fits, &run.case).display(),
        if relaxation { ", [relaxation]" } else { "" },
        if roll { ", [roll]" } else { "" }
    );
    t
}

#[derive(Serialize)]
struct FrfOutput<'a> {
    cases: Vec<&'a FrfStudy>,
}

/// Runs `vdyn fit frf`.
pub fn frf_exec(g: &Globals, a: FrfArgs) -> Result<Output> {
    let folder = g.folder();
    let o = FrfOptions {
        window: a.window as usize,
        overlap: a.overlap,
        band: Band {
            f_min: a.f_min,
            f_max: a.f_max,
            coherence: a.coherence,
        },
    };
    o.check()?;
    let (vf, cases) = folder.cases(&a.case, a.all)?;
    let model = match (a.model, a.relaxation) {
        (Some(m), _) => m,
        (None, true) => FrfModel::Relaxation,
        (None, false) => FrfModel::Rigid,
    };
    let mut text = String::new();
    let mut runs = Vec::new();
    for c in &cases {
        let s = crate::study::frf::fit(&folder, &vf, c, o, model)?;
        if !a.no_figures {
            for f in plot::frf::frf_figures(&s, model.relaxation()) {
                f.save(&g.results_dir.join("frf"), g.png)?;
            }
        }
        text.push_str(&frf_text(&s, model, a.show_matrices, &g.fits_dir));
        runs.push(s);
    }
    let json = if runs.len() == 1 {
        to_json(&runs[0])?
    } else {
        to_json(&FrfOutput {
            cases: runs.iter().collect(),
        })?
    };
    Ok(Output { text, json })
}

/// Arguments of `vdyn eigen`.
#[derive(clap::Args, Debug)]
pub struct EigenArgs {
    /// Load case(s) (default: every case of vehicle.toml).
    #[arg(long)]
    pub case: Vec<String>,
    /// Speeds of the table [km/h], separated by commas or spaces: `--speeds 50,100`,
    /// `--speeds 50 100` or `--speeds "50 100"`.
    #[arg(long, num_args = 1.., default_value = "50,100,150", value_parser = speeds_kmh)]
    pub speeds: Vec<Speeds>,
    /// Do not write the figure.
    #[arg(long)]
    pub no_figures: bool,
    /// Use a `[relaxation]` whose fit did not converge (`converged = false`) as it stands.
    #[arg(long)]
    pub unconverged: bool,
}

/// The speeds of one `--speeds` value [km/h].
#[derive(Clone, Debug)]
pub struct Speeds(pub Vec<f64>);

/// A clap value parser for the speeds of the eigenvalue table, separated by commas or
/// spaces, each in its plausible range.
fn speeds_kmh(s: &str) -> std::result::Result<Speeds, String> {
    let mut v = Vec::new();
    for w in s.split([',', ' ', '\t']).filter(|w| !w.is_empty()) {
        let x: f64 = w
            .parse()
            .map_err(|_| format!("'{w}' is not a speed in km/h"))?;
        if let Some(f) = crate::plausible::SPEED_KMH.value_fault(x) {
            return Err(f);
        }
        v.push(x);
    }
    if v.is_empty() {
        return Err(format!("'{s}' holds no speed: give km/h, e.g. 50,100,150"));
    }
    Ok(Speeds(v))
}

/// The "f_n [Hz] or τ [s]" and ζ cells of mode `m`, with its 95% interval `band` when there
/// is one: a complex pair's natural frequency |λ|/2π and damping ratio; a real root's time
/// constant τ = −1/λ [s] (negative for a growing root) and a dash for ζ. Its interval is that
/// of f_n mapped through τ = ∓1/(2π f_n), which is monotonic.
fn fn_zeta(
    m: &crate::lti::Mode,
    band: Option<&crate::study::dynamics::ModeInterval>,
) -> (String, String) {
    let iv = crate::study::derived::with_interval;
    if !m.oscillatory {
        let tau = -1.0 / m.re;
        let of_f = |f: f64| -m.re.signum() / (2.0 * std::f64::consts::PI * f);
        let cell = match band {
            Some(b) => {
                let [lo, hi] = b.natural_frequency_hz.map(of_f);
                iv(tau, [lo.min(hi), lo.max(hi)], 4)
            }
            None => crate::report::text::sig(tau, 3),
        };
        return (format!("τ {cell} s"), "-".to_string());
    }
    match band {
        Some(b) => (
            iv(m.natural_frequency_hz, b.natural_frequency_hz, 3),
            iv(m.damping_ratio, b.damping_ratio, 3),
        ),
        None => (
            format!("{:.3}", m.natural_frequency_hz),
            format!("{:.3}", m.damping_ratio),
        ),
    }
}

/// Text of the eigenvalue table.
pub fn eigen_text(e: &EigenStudy) -> String {
    let mut t = String::from("2i  case       model          speed [km/h]   eigenvalue [1/s]               f_n [Hz] or τ [s]   ζ [-]\n");
    let _ = writeln!(
        t,
        "    (f_n and ζ of a complex pair, τ = −1/λ of a real root, with 95% intervals from {} joint draws of C1, C2 and the fitted parameters{})",
        e.draws,
        if e.drawn_independently.is_empty() {
            String::new()
        } else {
            format!(
                "; for {} Izz, k independent of C1, C2: the fit file keeps no joint distribution",
                e.drawn_independently.join(", ")
            )
        }
    );
    for r in &e.rows {
        for (j, m) in r.modes.iter().enumerate() {
            let (fname, zeta) = fn_zeta(m, r.intervals.get(j));
            let ev = if m.oscillatory {
                format!("{:.3} ± {:.3}i", m.re, m.im)
            } else {
                format!("{:.3}", m.re)
            };
            let first = j == 0;
            let _ = writeln!(
                t,
                "    {:<10} {:<14} {:>12}   {:<28} {:>9} {:>7}",
                if first { r.case.as_str() } else { "" },
                match (first, r.relaxation) {
                    (false, _) => "",
                    (true, true) => "relaxation",
                    (true, false) => "no relaxation",
                },
                if first {
                    format!("{:.0}", r.speed_kmh)
                } else {
                    String::new()
                },
                ev,
                fname,
                zeta
            );
        }
    }
    for r in &e.roll_rows {
        let name = if r.relaxation {
            "roll+relaxation"
        } else {
            "roll"
        };
        for (j, m) in r.modes.iter().enumerate() {
            let ev = if m.oscillatory {
                format!("{:.3} ± {:.3}i", m.re, m.im)
            } else {
                format!("{:.3}", m.re)
            };
            let is_roll = r.roll_mode.as_ref() == Some(m);
            let (fname, zeta) = fn_zeta(m, r.intervals.get(j));
            let _ = writeln!(
                t,
                "    {:<10} {:<14} {:>12}   {:<28} {:>9} {:>7}{}",
                if j == 0 { r.case.as_str() } else { "" },
                if j == 0 { name } else { "" },
                if j == 0 {
                    format!("{:.0}", r.speed_kmh)
                } else {
                    String::new()
                },
                ev,
                fname,
                zeta,
                if is_roll { "   roll mode" } else { "" }
            );
        }
    }
    let (s0, s1, _) = e.sweep_kmh;
    let crit: Vec<_> = e
        .curves
        .iter()
        .filter(|c| c.critical_kmh.is_some())
        .collect();
    if crit.is_empty() {
        let _ = writeln!(
            t,
            "    stable at every speed from {s0:.0} to {s1:.0} km/h (no critical speed)"
        );
    }
    for c in crit {
        let _ = writeln!(
            t,
            "    {}, {}: unstable from about {:.0} km/h (critical speed)",
            c.case,
            c.model.label(),
            c.critical_kmh.unwrap_or(f64::NAN)
        );
    }
    t
}

/// Runs `vdyn eigen`.
pub fn eigen_exec(g: &Globals, a: EigenArgs) -> Result<Output> {
    let folder = g.folder();
    let (_, cases) = folder.cases(&a.case, a.case.is_empty())?;
    let models = cases
        .iter()
        .map(|c| CaseModels::from_fit_allowing(&folder.fit_path(&c.case), &c.case, a.unconverged))
        .collect::<Result<Vec<_>>>()?;
    let speeds: Vec<f64> = a.speeds.iter().flat_map(|s| s.0.iter().copied()).collect();
    let e = dynamics::eigen(&models, &speeds)?;
    if !a.no_figures {
        plot::frf::eigen_figure(&e).save(&g.results_dir.join("eigen"), g.png)?;
    }
    Ok(Output {
        text: eigen_text(&e),
        json: to_json(&e)?,
    })
}
