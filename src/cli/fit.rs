//! `vdyn fit ...`: identification commands that write `fits/<case>.toml`.

use super::{Globals, Output};
use crate::error::Result;
use crate::ident::cornering::{Formulation, Interval, Options, RadiusMode};
use crate::io::fitfile;
use crate::plot;
use crate::study::cornering::{self, CorneringStudy};
use crate::study::wording::with_interval;
use serde::Serialize;
use std::fmt::Write;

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
    /// Nonlinear axle characteristics Fy(α) (Magic Formula and brush axle, chosen by AIC)
    /// and the small-signal C1, C2 from every steady-state run; writes [axle] of
    /// fits/<case>.toml and the handling diagram to results/axle/.
    Axle(AxleArgs),
    /// Izz and k (with --stiffness also C1, C2) fitted to the measured a_y and r time
    /// histories of one test by output error; needs [cornering] and [relaxation] of
    /// fits/<case>.toml for the start and the other parameters.
    Timedomain(TimeDomainArgs),
}

/// The tests a time-domain fit can use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TdTest {
    /// Jturn_<case>.mat at 100 km/h.
    Jturn,
    /// lane_change_<case>.mat at its mean speed.
    LaneChange,
    /// pseudo_random_<case>.mat at its mean speed (the first 16 s).
    PseudoRandom,
}

/// Arguments of `vdyn fit timedomain`.
#[derive(clap::Args, Debug)]
pub struct TimeDomainArgs {
    /// Load case.
    #[arg(long)]
    pub case: String,
    /// The test whose time histories are fitted.
    #[arg(long, value_enum)]
    pub test: TdTest,
    /// Also fit C1 and C2.
    #[arg(long)]
    pub stiffness: bool,
}

/// Arguments of `vdyn fit axle`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("cases").required(true).args(["case", "all"])))]
pub struct AxleArgs {
    /// Load case(s) of vehicle.toml.
    #[arg(long)]
    pub case: Vec<String>,
    /// Every case of vehicle.toml.
    #[arg(long)]
    pub all: bool,
    /// Do not write figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Arguments of `vdyn fit cornering`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("cases").required(true).args(["case", "all"])))]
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
        What::Axle(a) => axle_cmd(g, a),
        What::Timedomain(a) => timedomain_cmd(g, a),
    }
}

/// Text of one axle study.
pub fn axle_text(s: &crate::study::axle::AxleStudy) -> String {
    let mut t = format!("Axle characteristics, case {}\n", s.case);
    for a in &s.axles {
        let _ = writeln!(
            t,
            "  {:<5}  Magic Formula AIC {:.1} (R² {:.5}), brush axle AIC {:.1} (R² {:.5}) → {}; tangent {} N/rad{}; secant at the largest α {:.0} N/rad; saturation {}",
            a.axle,
            a.aic(crate::ident::axle::CurveKind::MagicFormula),
            a.magic_formula.as_ref().map_or(f64::NAN, |c| c.r2),
            a.aic(crate::ident::axle::CurveKind::Brush),
            a.brush.as_ref().map_or(f64::NAN, |c| c.r2),
            a.chosen.label(),
            fmt_iv(&a.best().tangent.default, 1.0, 0),
            crate::study::wording::undetermined_note(a.best().tangent.determination),
            a.secant_at_max,
            if a.saturation_visible { "visible" } else { "not visible" }
        );
    }
    for (i, (name, e)) in [("C1", &s.detail.front), ("C2", &s.detail.rear)]
        .into_iter()
        .enumerate()
    {
        let w = &e.chosen;
        let _ = writeln!(
            t,
            "  small-signal {name} {} N/rad{} (α = α0 + F/C + p3·F³ on the lowest {} runs, |a_y| ≤ {:.2} m/s², χ² {}{}; ±{:.0} nominal, ±{:.0} model form = {:.0}% of the variance); the {} tangent {:+.1}%; against the secant {:.0} of 2c {:+.1}%",
            fmt_iv(&e.stiffness, 1.0, 0),
            crate::study::wording::undetermined_note(Some(e.determination)),
            w.runs,
            w.max_abs_ay,
            crate::study::wording::p_is(w.p_value),
            if e.rule_held { "" } else { ", the smallest window fails the test" },
            crate::ident::small_signal::Z_975 * e.nominal_std,
            crate::ident::small_signal::Z_975 * e.model_form_std,
            100.0 * e.model_form_share,
            s.axles[i].chosen.label(),
            s.characteristic_vs_small_signal_percent[i],
            s.secant[i].value,
            s.tangent_vs_secant_percent[i],
        );
    }
    let _ = writeln!(t, "  kinematics: {}", s.detail.kinematics.text());
    for w in &s.warnings {
        let _ = writeln!(t, "  warning: {w}");
    }
    t
}

fn axle_cmd(g: &Globals, a: AxleArgs) -> Result<Output> {
    let folder = g.folder();
    let (vf, cases) = folder.cases(&a.case, a.all)?;
    let tyre = folder.brush()?;
    let mut text = String::new();
    let mut all = Vec::new();
    for c in &cases {
        let (_, s) = crate::study::axle::fit(&folder, &vf, c, &tyre)?;
        if !a.no_figures {
            plot::cornering::handling_diagram(&s).save(&g.results_dir.join("axle"), g.png)?;
            plot::cornering::axle_curves(&s).save(&g.results_dir.join("axle"), g.png)?;
        }
        text.push_str(&axle_text(&s));
        let _ = writeln!(
            text,
            "  wrote {} ([axle])",
            folder.fit_path(&c.case).display()
        );
        all.push(s);
    }
    let json = if all.len() == 1 {
        super::to_json(&all[0])?
    } else {
        super::to_json(&all)?
    };
    Ok(Output { text, json })
}

fn fmt_iv(v: &Interval, scale: f64, prec: usize) -> String {
    format!(
        "{:.p$} [{:.p$}, {:.p$}]",
        v.value * scale,
        v.ci95[0] * scale,
        v.ci95[1] * scale,
        p = prec
    )
}

fn formulation_lines(t: &mut String, f: &Formulation) {
    let note = crate::study::wording::undetermined_note;
    let _ = writeln!(
        t,
        "  {:<17} C1 {}{} N/rad   C2 {}{} N/rad   corr {:+.3}   (default 95%: {})",
        f.name,
        fmt_iv(&f.c1, 1.0, 0),
        note(Some(f.determination_c1_c2[0])),
        fmt_iv(&f.c2, 1.0, 0),
        note(Some(f.determination_c1_c2[1])),
        f.correlation_c1_c2,
        f.uncertainty[0].default_kind
    );
    let _ = writeln!(
        t,
        "  {:<17} noise-only 95%: C1 [{:.0}, {:.0}], C2 [{:.0}, {:.0}]; reduced χ² {:.2}",
        "",
        f.uncertainty[0].noise.ci95[0],
        f.uncertainty[0].noise.ci95[1],
        f.uncertainty[1].noise.ci95[0],
        f.uncertainty[1].noise.ci95[1],
        f.fit.s2
    );
    let _ = writeln!(
        t,
        "  {:<17} eta {} deg/g (front wheel); R² steer {:.4}, beta {:.4}; RMS residual steer {} rad, beta {} rad",
        "",
        fmt_iv(&f.understeer_gradient_deg_per_g, 1.0, 3),
        f.r2_steer,
        f.r2_beta,
        crate::report::text::sig(f.rms_steer, 3),
        crate::report::text::sig(f.rms_beta, 3)
    );
    if let (Some(o), Some(b)) = (f.steer_offset, f.beta_offset) {
        let _ = writeln!(
            t,
            "  {:<17} estimated offsets: steering wheel {} deg, side slip {} deg",
            "",
            fmt_iv(&o, crate::units::DEG_PER_RAD, 4),
            fmt_iv(&b, crate::units::DEG_PER_RAD, 4)
        );
    }
    let _ = writeln!(
        t,
        "  {:<17} N {} residuals, dof {}, s² {:.3}, cond(JᵀJ) {}, {} iterations ({}); QP vs argmin {} (largest relative difference of C1, C2)",
        "",
        f.fit.n,
        f.fit.dof,
        f.fit.s2,
        // Plain below 1000, else in powers of ten ("6.8", "2.4 × 10⁵").
        if f.fit.condition < 1e3 {
            format!("{:.1}", f.fit.condition)
        } else {
            crate::study::wording::sci(f.fit.condition, 2)
        },
        f.fit.iterations,
        f.fit.termination,
        crate::study::wording::sci(f.qp_argmin_difference, 2)
    );
}

/// The cornering figures of one case.
pub fn cornering_figures(s: &CorneringStudy) -> Vec<plot::Figure> {
    let c = &s.case;
    vec![
        plot::cornering::radius(s, &format!("Figure 2b.1 ({c})")),
        plot::cornering::steady_state(s, false, &format!("Figure 2c.1 ({c})")),
        plot::cornering::steady_state(s, true, &format!("Figure 2c.2 ({c})")),
        plot::cornering::residuals(s, &format!("Figure 2c.3 ({c})")),
        plot::cornering::yaw_gain(
            &[s],
            &format!("fig_2e_yaw_gain_{c}"),
            &format!("Figure 2e.1 ({c})"),
        ),
    ]
}

/// Text report of one cornering fit.
pub fn cornering_text(s: &CorneringStudy, fits: &std::path::Path) -> String {
    let r = &s.result;
    let veh = &s.vehicle;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Cornering stiffness, case {} ({})",
        r.case,
        s.data.path.display()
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
    let _ = writeln!(
        t,
        "  2d  understeer gradient {} deg/g = {} rad/(m/s²) at the front wheel ({}): {} (neutral within ±{} deg/g); {}",
        fmt_iv(&f.understeer_gradient_deg_per_g, 1.0, 3),
        fmt_iv(&f.understeer_gradient, 1.0, 6),
        f.name,
        s.verdict.word(),
        s.neutral_tolerance_deg_per_g,
        s.special_speed
    );
    let _ = writeln!(
        t,
        "  2e  yaw-velocity gain r/δ_s (95%): {} 1/s at 50 km/h, {} 1/s at 100 km/h",
        with_interval(s.yaw_gain_50_100[0], s.yaw_gain_ci95_50_100[0], 4),
        with_interval(s.yaw_gain_50_100[1], s.yaw_gain_ci95_50_100[1], 4)
    );
    for w in &s.warnings {
        let _ = writeln!(t, "  warning: {w}");
    }
    let _ = writeln!(
        t,
        "  wrote {} ([vehicle], [cornering])",
        fitfile::path(fits, &r.case).display(),
    );
    t
}

/// The JSON of `vdyn fit cornering`: one study, or every case's and their comparison.
#[derive(Serialize)]
struct CorneringOutput<'a> {
    cases: Vec<&'a CorneringStudy>,
    changes: Vec<cornering::CaseChange>,
}

fn cornering_cmd(g: &Globals, a: CorneringArgs) -> Result<Output> {
    let folder = g.folder();
    let opts = Options {
        ay_min: a.ay_min,
        ay_max: a.ay_max,
        radius: a.radius,
        samples: a.samples,
    };
    let (vf, cases) = folder.cases(&a.case, a.all)?;
    let mut text = String::new();
    let mut runs = Vec::new();
    for c in &cases {
        let s = cornering::fit(&folder, &vf, c, opts)?;
        if !a.no_figures {
            for fig in cornering_figures(&s) {
                fig.save(&g.results_dir.join("cornering"), g.png)?;
            }
        }
        text.push_str(&cornering_text(&s, &g.fits_dir));
        runs.push(s);
    }
    let changes = cornering::changes(&runs);
    if runs.len() > 1 {
        text.push_str(&side_by_side(&runs, &changes));
        if !a.no_figures {
            let refs: Vec<_> = runs.iter().collect();
            plot::cornering::yaw_gain(&refs, "fig_2e_yaw_gain_cases", "Figure 2e.2")
                .save(&g.results_dir.join("cornering"), g.png)?;
        }
    }
    let json = if runs.len() == 1 {
        serde_json::to_value(&runs[0])
    } else {
        serde_json::to_value(CorneringOutput {
            cases: runs.iter().collect(),
            changes,
        })
    }
    .map_err(|e| crate::error::Error::Internal(e.to_string()))?;
    Ok(Output { text, json })
}

fn side_by_side(runs: &[CorneringStudy], changes: &[cornering::CaseChange]) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "\nSide by side ({}):", runs[0].chosen().name);
    let _ = write!(text, "  {:<26}", "");
    for r in runs {
        let _ = write!(text, "{:>22}", r.case);
    }
    let _ = writeln!(text);
    type Row = Box<dyn Fn(&CorneringStudy) -> String>;
    let rows: [(&str, Row); 7] = [
        ("mass [kg]", Box::new(|r| format!("{:.1}", r.result.mass))),
        (
            "a / b [m]",
            Box::new(|r| format!("{:.3} / {:.3}", r.result.a, r.result.b)),
        ),
        (
            "C1 [N/rad]",
            Box::new(|r| format!("{:.0}", r.chosen().c1.value)),
        ),
        (
            "C2 [N/rad]",
            Box::new(|r| format!("{:.0}", r.chosen().c2.value)),
        ),
        (
            "eta [deg/g]",
            Box::new(|r| format!("{:.3}", r.chosen().understeer_gradient_deg_per_g.value)),
        ),
        ("verdict", Box::new(|r| r.verdict.word().to_string())),
        (
            "radius [m]",
            Box::new(|r| format!("{:.2}", r.result.radius.average)),
        ),
    ];
    for (name, f) in rows.iter() {
        let _ = write!(text, "  {name:<26}");
        for r in runs {
            let _ = write!(text, "{:>22}", f(r));
        }
        let _ = writeln!(text);
    }
    for c in changes {
        let _ = writeln!(
            text,
            "  from {} to {}: C1 {:+.1}%, C2 {:+.1}%, understeer gradient {:+.3} deg/g; the CG moves {:.3} m {}",
            c.from,
            c.to,
            c.c1_change_percent,
            c.c2_change_percent,
            c.eta_change_deg_per_g,
            c.cg_shift.distance_m(),
            c.cg_shift.word()
        );
    }
    text
}

fn timedomain_cmd(g: &Globals, a: TimeDomainArgs) -> Result<Output> {
    use crate::study::dynamics::CaseModels;
    use crate::study::manoeuvres::{self, Manoeuvre, SpeedChoice};
    use crate::study::timedomain::{self, Record};
    use crate::study::Test;
    let folder = g.folder();
    let (vf, _) = folder.cases(std::slice::from_ref(&a.case), false)?;
    let models = CaseModels::from_fit(&folder.fit_path(&a.case), &a.case)?;
    let rec = match a.test {
        TdTest::Jturn => Record::of(&manoeuvres::run(
            &folder,
            &vf,
            &models,
            Manoeuvre::Jturn,
            SpeedChoice::Default,
        )?),
        TdTest::LaneChange => Record::of(&manoeuvres::run(
            &folder,
            &vf,
            &models,
            Manoeuvre::LaneChange,
            SpeedChoice::Default,
        )?),
        TdTest::PseudoRandom => {
            Record::pseudo_random(&folder.load(&vf, Test::PseudoRandom, &a.case)?)
        }
    };
    let f = timedomain::fit(&models, &rec, a.stiffness)?;
    let mut text = format!(
        "Time-domain (output-error) fit, case {}, {} ({} samples)\n",
        a.case, f.test, f.samples
    );
    let units = ["kg m²", "N/m", "N/rad", "N/rad"];
    for ((p, e), unit) in f.parameters().into_iter().zip(&f.estimates).zip(units) {
        let u = &p.uncertain;
        let _ = writeln!(
            text,
            "  {:<4} {:>9.0} {unit:<5}  95% [{:.0}, {:.0}] (log scale, {}){}{}",
            u.name,
            u.value,
            u.default.ci95[0],
            u.default.ci95[1],
            u.default_kind,
            if e.at_bound { "  (at bound)" } else { "" },
            if p.determination.determined() {
                String::new()
            } else {
                format!("  ({})", p.determination)
            }
        );
    }
    let _ = writeln!(
        text,
        "  fit to estimation data (relaxation model): a_y {:.1}%, r {:.1}%; residual variance {:.2}% of the signals'",
        f.fit_percent[0],
        f.fit_percent[1],
        100.0 * f.residual_variance_ratio
    );
    let _ = writeln!(
        text,
        "  sensor offsets {}; sandwich bandwidth {} samples",
        match (f.zeroed_on_lead_in, f.offsets) {
            (Some(t), _) => format!("zeroed on the {t:.2} s straight lead-in"),
            (None, Some(o)) => format!("fitted: a_y {:.4} m/s², r {:.5} rad/s", o.ay, o.r),
            (None, None) => "not corrected".into(),
        },
        f.sandwich_lag
    );
    for w in &f.warnings {
        let _ = writeln!(text, "  warning: {w}");
    }
    Ok(Output {
        text,
        json: super::to_json(&f)?,
    })
}
