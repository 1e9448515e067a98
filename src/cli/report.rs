//! `vdyn report`: runs every item of the study and writes results/index.html, report.md and
//! summary.json. It assembles the commands' own functions; nothing is computed twice.

use super::{fit, frf, halfcar, sim, tyre, Globals, Output};
use crate::error::Result;
use crate::ident::cornering::{self, CorneringResult, Formulation, Options};
use crate::ident::frf::Band;
use crate::io::atomic;
use crate::io::config::{BrushParams, HalfCarParams};
use crate::model::brush;
use crate::model::halfcar::{HalfCar, SIGNAL_FLOW};
use crate::plot::Figure;
use crate::report::{Document, Section};
use serde_json::{json, Value};
use std::path::Path;
use std::time::Instant;

/// The brush model's source, for the listing of item 3b (taken at build time).
const BRUSH_SOURCE: &str = include_str!("../model/brush.rs");

/// Arguments of `vdyn report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Load cases (default: every case of vehicle.toml).
    #[arg(long)]
    pub case: Vec<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the time of every stage.
    #[arg(long)]
    pub timings: bool,
}

/// The listing of `brush::forces` from the source.
pub fn brush_listing() -> String {
    let start = BRUSH_SOURCE.find("pub fn forces(").unwrap_or(0);
    let doc_start = BRUSH_SOURCE[..start]
        .rfind("/// Fx, Fy, Mz")
        .unwrap_or(start);
    let rest = &BRUSH_SOURCE[start..];
    let end = rest
        .find("\n}\n")
        .map(|e| start + e + 2)
        .unwrap_or(BRUSH_SOURCE.len());
    BRUSH_SOURCE[doc_start..end].to_string()
}

fn f(x: f64, p: usize) -> String {
    format!("{x:.p$}")
}

fn ci(v: [f64; 2], p: usize) -> String {
    format!("[{:.p$}, {:.p$}]", v[0], v[1])
}

struct Stages {
    bar: indicatif::ProgressBar,
    t0: Instant,
    last: Instant,
    times: Vec<(String, f64)>,
}

impl Stages {
    fn new(n: u64, quiet: bool) -> Self {
        let bar = if quiet {
            indicatif::ProgressBar::hidden()
        } else {
            let b = indicatif::ProgressBar::with_draw_target(
                Some(n),
                indicatif::ProgressDrawTarget::stderr(),
            );
            if let Ok(s) = indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}") {
                b.set_style(s);
            }
            b
        };
        Stages {
            bar,
            t0: Instant::now(),
            last: Instant::now(),
            times: Vec::new(),
        }
    }
    fn done(&mut self, name: &str) {
        let now = Instant::now();
        self.times
            .push((name.into(), (now - self.last).as_secs_f64()));
        self.last = now;
        self.bar.set_message(name.to_string());
        self.bar.inc(1);
    }
}

fn save(figs: &[Figure], dir: &Path, group: &str, sec: &mut Section) -> Result<()> {
    for fg in figs {
        fg.save(&dir.join(group))?;
        sec.fig(&format!("{group}/{}.svg", fg.stem), &fg.caption());
    }
    Ok(())
}

fn gof_rows(
    rs: &[&CorneringResult],
    pick: fn(&CorneringResult) -> &Formulation,
) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let row = |name: &str, g: &dyn Fn(&Formulation, &CorneringResult) -> String| {
        let mut v = vec![name.to_string()];
        for r in rs {
            v.push(g(pick(r), r));
        }
        v
    };
    rows.push(row("C1 [N/rad], 95%", &|x, _| {
        format!("{} {}", f(x.c1.value, 0), ci(x.c1.ci95, 0))
    }));
    rows.push(row("C2 [N/rad], 95%", &|x, _| {
        format!("{} {}", f(x.c2.value, 0), ci(x.c2.ci95, 0))
    }));
    rows.push(row("correlation C1-C2", &|x, _| f(x.correlation_c1_c2, 3)));
    rows.push(row("η [deg/g], 95%", &|x, _| {
        format!(
            "{} {}",
            f(x.understeer_gradient_deg_per_g.value, 3),
            ci(x.understeer_gradient_deg_per_g.ci95, 3)
        )
    }));
    rows.push(row("R² steering / side slip", &|x, _| {
        format!("{} / {}", f(x.r2_steer, 4), f(x.r2_beta, 4))
    }));
    rows.push(row("RMS residual δ_s / β [deg]", &|x, _| {
        format!(
            "{} / {}",
            f(x.rms_steer.to_degrees(), 3),
            f(x.rms_beta.to_degrees(), 4)
        )
    }));
    rows.push(row(
        "offsets δ_s / β [deg]",
        &|x, _| match (x.steer_offset, x.beta_offset) {
            (Some(a), Some(b)) => format!(
                "{} / {}",
                f(a.value.to_degrees(), 3),
                f(b.value.to_degrees(), 4)
            ),
            _ => "fixed at 0".into(),
        },
    ));
    rows.push(row("points, dof, s²", &|x, _| {
        format!("{}, {}, {}", x.fit.n, x.fit.dof, f(x.fit.s2, 2))
    }));
    rows.push(row("data range used", &|_, r| {
        format!(
            "|a_y| {}-{} m/s², runs {:?}",
            r.options.ay_min, r.options.ay_max, r.runs_used
        )
    }));
    rows.push(row("QP vs argmin", &|x, _| {
        format!("{:.1e}", x.qp_argmin_difference)
    }));
    rows
}

/// Runs `vdyn report`.
pub fn exec(g: &Globals, a: Args) -> Result<Output> {
    let (_, vf, cases) = fit::cases(g, &a.case, a.case.is_empty())?;
    let res_dir = &g.results_dir;
    let mut st = Stages::new(10, a.quiet);
    let mut summary = serde_json::Map::new();
    let mut doc = Document {
        title: "vdyn study report: half-car ride, single-track handling, brush tyre".into(),
        intro: vec![
            format!("Generated by `vdyn report` (vdyn {}) from the files of the data folder. The measurement files of the bundled data are synthetic: they come from vdyn's virtual proving ground (data/README.md), not from a real car, so every identified value can be checked against data/truth.toml.", env!("CARGO_PKG_VERSION")),
            "Sections follow the exercise (1a ... 3d). Equations and figures are numbered; each identification lists its estimates with 95% intervals, correlation, goodness of fit and the data range used.".into(),
        ],
        sections: Vec::new(),
    };

    // ---------------- Part 1: half car ----------------
    let hp = HalfCarParams::load(&g.data_dir.join("halfcar.toml"))?;
    let car = HalfCar::new(hp.clone(), true);
    let s = car.statics();
    let mut s1a = Section::new("1a", "Sprung mass and centre of gravity");
    s1a.eq("m_s = (m_FL − m_a1) + (m_RL − m_a2),   a = L·(m_RL − m_a2)/m_s,   b = L − a");
    s1a.table(
        "Table 1a.1: half-car statics",
        &["quantity", "value"],
        vec![
            vec!["sprung mass m_s [kg]".into(), f(s.m_s, 1)],
            vec!["a (CG to front axle) [m]".into(), f(s.a, 4)],
            vec!["b (CG to rear axle) [m]".into(), f(s.b, 4)],
            vec![
                "spring preload front / rear [N]".into(),
                format!(
                    "{} / {}",
                    f(s.spring_preload_front, 1),
                    f(s.spring_preload_rear, 1)
                ),
            ],
            vec![
                "tyre preload front / rear [N]".into(),
                format!(
                    "{} / {}",
                    f(s.tyre_preload_front, 1),
                    f(s.tyre_preload_rear, 1)
                ),
            ],
        ],
    );
    summary.insert("1a".into(), serde_json::to_value(s).unwrap_or_default());
    doc.sections.push(s1a);
    let mut s1b = Section::new("1b", "Equations of motion with gravity");
    s1b.p("States: body CG heave z_s (up), pitch θ (nose down), unsprung displacements z_u1, z_u2 (up), all from the geometry at t = 0. Deflections are positive in compression: d_si = z_ui − z_i with z_1 = z_s − aθ, z_2 = z_s + bθ; d_ti = z_ri − z_ui. Forces F_si = P_si + k_si d_si + d_si ḋ_si and F_ti = P_ti + k_t d_ti (P: preloads, zero without preload).");
    s1b.eq("m_s z̈_s = F_s1 + F_s2 − m_s g");
    s1b.eq("I_y θ̈ = −a F_s1 + b F_s2");
    s1b.eq("m_a1 z̈_u1 = F_t1 − F_s1 − m_a1 g");
    s1b.eq("m_a2 z̈_u2 = F_t2 − F_s2 − m_a2 g");
    s1b.p("In state-space form ẋ = A x + B (z_r1, z_r2, 1): the third input carries gravity and the preloads, so one exact discretisation covers every test (src/model/halfcar.rs).");
    doc.sections.push(s1b);
    let mut s1c = Section::new("1c", "Block diagram");
    s1c.p("Signal flow of the model, laid out like the car: front on the left, rear on the right, body on top, road at the bottom.");
    s1c.pre(SIGNAL_FLOW);
    doc.sections.push(s1c);
    let mut s1d = Section::new("1d", "Flat road");
    let (_, jn, fig_n) = halfcar::flat_run(&HalfCar::new(hp.clone(), false), 10.0);
    let (_, jp, fig_p) = halfcar::flat_run(&car, 10.0);
    let set = |k: &str| jn["settled"][k].as_f64().unwrap_or(f64::NAN);
    s1d.p(format!(
        "Without preload the springs start at their free length: the body falls under gravity, oscillates at its bounce and pitch frequencies and settles, damped, to the static deflections. The settled values equal the hand calculation deflection = weight carried / stiffness: front spring {} mm (3139.2 N / 24000 N/m), rear spring {} mm, front tyre {} mm, rear tyre {} mm; the CG sinks {} mm. With the preloads P_s = m_s g b/L, m_s g a/L and P_t = P_s + m_a g the model starts in equilibrium: the largest acceleration is {:.1e} m/s² (rounding).",
        f(1e3 * set("spring_deflection_front"), 2), f(1e3 * set("spring_deflection_rear"), 2), f(1e3 * set("tyre_deflection_front"), 2), f(1e3 * set("tyre_deflection_rear"), 2), f(-1e3 * set("z_cg"), 2), jp["max_acceleration"].as_f64().unwrap_or(0.0)
    ));
    save(&[fig_n, fig_p], res_dir, "halfcar", &mut s1d)?;
    summary.insert("1d".into(), json!({"no_preload": jn, "preload": jp}));
    doc.sections.push(s1d);
    let mut s1e = Section::new("1e", "Road step");
    let (te, je, fig_e) = halfcar::step_run(&car, 0.1, 20.0, 10.0, false);
    s1e.p("A 0.1 m step after 20 m at 10 m/s; tyre contact is unilateral (a tyre cannot pull the road).");
    s1e.pre(te.trim_end());
    save(&[fig_e], res_dir, "halfcar", &mut s1e)?;
    summary.insert("1e".into(), je);
    doc.sections.push(s1e);
    st.done("half car: statics, flat road, step");
    let road_path = g.data_dir.join("mroad.mat");
    let (tf, jf, fig_f) = halfcar::road_psd_run(&road_path)?;
    let mut s1f = Section::new("1f", "Road spectrum and ISO 8608 class");
    s1f.eq("Gd(n) = Gd(n0)·(n/n0)^(−w),   n0 = 0.1 cycles/m,   w = 2");
    s1f.pre(tf.trim_end());
    let cls = jf["tracks"][0]["class"].as_str().unwrap_or("?").to_string();
    s1f.p(format!("On log-log axes the spectrum falls with a slope of {:.2} (left) and {:.2} (right) over {}-{} cycles/m: the −2 slope of the ISO 8608 description {}. Gd(n0) = {:.0}·10⁻⁶ m³ puts both tracks in class {cls} (class limits drawn in the figure).",
        jf["tracks"][0]["slope"]["slope"].as_f64().unwrap_or(0.0), jf["tracks"][1]["slope"]["slope"].as_f64().unwrap_or(0.0), crate::road::BAND.0, crate::road::BAND.1,
        if jf["minus_two_slope"].as_bool().unwrap_or(false) { "shows" } else { "does not show" }, jf["tracks"][0]["gd_n0"].as_f64().unwrap_or(0.0) * 1e6));
    save(&[fig_f], res_dir, "halfcar", &mut s1f)?;
    summary.insert("1f".into(), jf);
    doc.sections.push(s1f);
    let r = crate::road::load(&road_path)?;
    let (_, jg, figs_g) = halfcar::road_run(
        &car,
        &r,
        80.0 / 3.6,
        500.0,
        &road_path.display().to_string(),
    )?;
    let mut s1g = Section::new("1g", "Ride over the measured road at 80 km/h");
    let rows: Vec<Vec<String>> = jg["table"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|x| {
            vec![
                format!(
                    "{} [{}]",
                    x["signal"].as_str().unwrap_or(""),
                    x["unit"].as_str().unwrap_or("")
                ),
                format!("{:.4}", x["peak"].as_f64().unwrap_or(0.0)),
                format!("{:.4}", x["rms"].as_f64().unwrap_or(0.0)),
                format!("{:.2}", x["crest"].as_f64().unwrap_or(0.0)),
            ]
        })
        .collect();
    s1g.table(
        "Table 1g.1: peak, RMS and peak/RMS (dynamic parts), 500 m, 1 ms output",
        &["signal", "peak", "RMS", "peak/RMS"],
        rows,
    );
    let crest: Vec<f64> = jg["table"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .filter_map(|x| x["crest"].as_f64())
        .collect();
    s1g.p(format!("The peak/RMS ratio lies between {:.1} and {:.1} for every signal: close to the 3-4 of a Gaussian random response. ISO 2631-1 Wk-weighted RMS of the body acceleration: a_w = {:.3} m/s².",
        crest.iter().cloned().fold(f64::INFINITY, f64::min), crest.iter().cloned().fold(0.0, f64::max), jg["wk_rms"].as_f64().unwrap_or(0.0)));
    save(&figs_g[..1], res_dir, "halfcar", &mut s1g)?;
    doc.sections.push(s1g);
    let mut s1h = Section::new("1h", "Acceleration spectra");
    let modes = jg["modes"].as_array().cloned().unwrap_or_default();
    let mname = |i: usize| {
        format!(
            "{} {:.2} Hz",
            modes.get(i).and_then(|m| m["name"].as_str()).unwrap_or(""),
            modes
                .get(i)
                .and_then(|m| m["damped_hz"].as_f64())
                .unwrap_or(0.0)
        )
    };
    let hn: Vec<String> = jg["heave_notches_hz"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .filter_map(|v| v.as_f64())
        .map(|v| format!("{v:.2}"))
        .collect();
    let pn: Vec<String> = jg["pitch_notches_hz"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .filter_map(|v| v.as_f64())
        .map(|v| format!("{v:.2}"))
        .collect();
    s1h.p(format!("The body spectra peak near the body modes ({}, {}); the unsprung spectra at wheel hop ({}, {}). The front and rear wheels see the same road L/V = {:.3} s apart, so the heave input cancels at (2k+1)·V/(2L) = {} Hz and the pitch input at k·V/L = {} Hz: the notches of the CG and pitch spectra lie there (marked). Above wheel hop the tyres filter the body from the road.",
        mname(0), mname(1), mname(2), mname(3), hp.wheelbase / (80.0 / 3.6), hn.join(", "), pn.join(", ")));
    save(&figs_g[1..], res_dir, "halfcar", &mut s1h)?;
    let (tm, jm) = halfcar::modes_text(&car);
    s1h.p("Modes of the half car (vdyn halfcar modes):");
    s1h.pre(tm.trim_end());
    summary.insert("1g".into(), jg);
    summary.insert("modes".into(), jm);
    doc.sections.push(s1h);
    st.done("half car: road, ride, spectra");
    let opt = crate::ride::optimise_dampers(&car, &r.x, &r.left, 80.0 / 3.6, 500.0, 2e-3, 0.3)?;
    let mut s1o = Section::new("1+", "Beyond the exercise: damper optimisation");
    s1o.p(format!("Front/rear damping that minimises a_w on this road with dynamic tyre-load RMS ≤ 30% of static load (argmin Nelder-Mead, 2 ms steps): {:.0} / {:.0} N s/m give a_w = {:.3} m/s² against {:.3} m/s² for the 1800 / 1500 N s/m of the exercise, with tyre-load RMS {:.1}% / {:.1}% of static. Softer damping is more comfortable until the wheels' hop is no longer controlled.",
        opt.best.damper_front, opt.best.damper_rear, opt.best.comfort_aw, opt.baseline.comfort_aw, 100.0 * opt.best.tyre_load_front, 100.0 * opt.best.tyre_load_rear));
    save(
        &[crate::plot::halfcar::tradeoff(&opt)],
        res_dir,
        "halfcar",
        &mut s1o,
    )?;
    summary.insert(
        "damper_optimum".into(),
        serde_json::to_value(&opt).unwrap_or_default(),
    );
    doc.sections.push(s1o);
    st.done("half car: damper optimisation");

    // ---------------- Part 2: single track ----------------
    let mut corner = Vec::new();
    for c in &cases {
        corner.push(fit::cornering_case(g, &vf, c, Options::default(), false)?);
    }
    let names: Vec<String> = cases.iter().map(|c| c.case.clone()).collect();
    let mut head = vec!["quantity"];
    head.extend(names.iter().map(|s| s.as_str()));
    let mut s2a = Section::new("2a", "Centre of gravity from the axle loads");
    s2a.eq("a = l·m_rear/m,   b = l·m_front/m,   l = 2.51 m");
    s2a.table(
        "Table 2a.1: CG location (unloaded and loaded side by side)",
        &head,
        vec![
            std::iter::once("mass [kg]".to_string())
                .chain(corner.iter().map(|c| f(c.result.mass, 1)))
                .collect(),
            std::iter::once("a [m]".to_string())
                .chain(corner.iter().map(|c| f(c.result.a, 4)))
                .collect(),
            std::iter::once("b [m]".to_string())
                .chain(corner.iter().map(|c| f(c.result.b, 4)))
                .collect(),
        ],
    );
    let mut s2b = Section::new("2b", "Corner radius");
    s2b.p("Per run, R = V/r, R = V²/a_y and R = a_y/r² from the run means; the fit uses one average radius (the median of all estimates), because a constant-radius test drives one circle and the per-run estimates carry the sensors' offsets (V²/a_y at the slowest run most of all).");
    s2b.table(
        "Table 2b.1: average radius",
        &head,
        vec![
            std::iter::once("average R [m]".to_string())
                .chain(corner.iter().map(|c| f(c.result.radius.average, 2)))
                .collect(),
            std::iter::once("per-run spread (std) [m]".to_string())
                .chain(corner.iter().map(|c| f(c.result.radius.spread, 2)))
                .collect(),
            std::iter::once("range [m]".to_string())
                .chain(
                    corner
                        .iter()
                        .map(|c| format!("{:.2}-{:.2}", c.result.radius.min, c.result.radius.max)),
                )
                .collect(),
        ],
    );
    let mut s2c = Section::new(
        "2c",
        "Cornering stiffness from the steady-state circular test",
    );
    s2c.eq("δ_s/i_s = l/R + c_δ + (m/l)(b/C1 − a/C2)·a_y");
    s2c.eq("β = b/R + c_β − (m·a/(l·C2))·a_y");
    s2c.p("Fitted over the runs with |a_y| ≤ 4 m/s² (run means, weighted by each channel's noise level estimated from the data), as a bounded QP in 1/C1, 1/C2 (clarabel) and by argmin in C1, C2; their agreement is listed. Free intercepts c_δ, c_β (default, ISO 4138 gradient method) absorb sensor offsets; the exercise's fixed intercepts (c = 0) are listed beside them.");
    let refs: Vec<&CorneringResult> = corner.iter().map(|c| &c.result).collect();
    s2c.table(
        "Table 2c.1: goodness of fit, free intercepts (default)",
        &head,
        gof_rows(&refs, |r| &r.free),
    );
    s2c.table(
        "Table 2c.2: goodness of fit, fixed intercepts (exercise)",
        &head,
        gof_rows(&refs, |r| &r.fixed),
    );
    let mut s2d = Section::new("2d", "Understeer gradient");
    s2d.eq("η = (m/l)·(b/C1 − a/C2)   [rad per m/s², front wheel];   characteristic speed v_ch = √(l/η)");
    let mut s2e = Section::new("2e", "Yaw-velocity gain");
    s2e.eq("r/δ_s = u / (i_s·(l + η·u²))");
    for (c, run) in cases.iter().zip(&corner) {
        let is = c.steering_ratio;
        let cs = &c.case;
        let res = &run.result;
        save(
            &[crate::plot::cornering::radius(
                res,
                &format!("Figure 2b.1 ({cs})"),
            )],
            res_dir,
            "cornering",
            &mut s2b,
        )?;
        save(
            &[
                crate::plot::cornering::steady_state(
                    res,
                    &run.data,
                    is,
                    false,
                    &format!("Figure 2c.1 ({cs})"),
                ),
                crate::plot::cornering::steady_state(
                    res,
                    &run.data,
                    is,
                    true,
                    &format!("Figure 2c.2 ({cs})"),
                ),
                crate::plot::cornering::residuals(res, is, &format!("Figure 2c.3 ({cs})")),
            ],
            res_dir,
            "cornering",
            &mut s2c,
        )?;
        for w in &res.warnings {
            s2c.p(format!("Warning ({cs}): {w}"));
        }
        summary.insert(format!("2c_{cs}"), fit::cornering_json(res));
    }
    s2c.p(format!("The model follows the run means in the linear range and departs above about 4 m/s², where the steering demand grows faster: the tyres' load sensitivity and saturation (the departure is plotted over the whole measured range). {}",
        corner.iter().map(|c| format!("{}: C1 {:.1} kN/rad, C2 {:.1} kN/rad.", c.result.case, c.result.free.c1.value / 1e3, c.result.free.c2.value / 1e3)).collect::<Vec<_>>().join(" ")));
    let mut rows2d = Vec::new();
    rows2d.push(
        std::iter::once("η [deg/g], 95%".to_string())
            .chain(corner.iter().map(|c| {
                format!(
                    "{} {}",
                    f(c.result.free.understeer_gradient_deg_per_g.value, 3),
                    ci(c.result.free.understeer_gradient_deg_per_g.ci95, 3)
                )
            }))
            .collect(),
    );
    rows2d.push(
        std::iter::once("η [rad/(m/s²)]".to_string())
            .chain(
                corner
                    .iter()
                    .map(|c| format!("{:.3e}", c.result.free.understeer_gradient.value)),
            )
            .collect(),
    );
    rows2d.push(
        std::iter::once("verdict".to_string())
            .chain(corner.iter().map(|c| {
                cornering::verdict(c.result.free.understeer_gradient_deg_per_g.value).to_string()
            }))
            .collect(),
    );
    rows2d.push(
        std::iter::once("characteristic speed [km/h]".to_string())
            .chain(corner.iter().map(|c| {
                let e = c.result.free.understeer_gradient.value;
                if e > 0.0 {
                    f((2.51 / e).sqrt() * 3.6, 0)
                } else {
                    "-".into()
                }
            }))
            .collect(),
    );
    s2d.table(
        "Table 2d.1: understeer gradient (neutral within ±0.1 deg/g)",
        &head,
        rows2d,
    );
    if corner.len() >= 2 {
        let (u, l) = (&corner[0].result, &corner[corner.len() - 1].result);
        s2d.p(format!("Both cases understeer where η > 0. From {} to {} the CG moves {:.3} m rearwards and the rear axle carries {:.0}% more load: C2 grows by {:.0}% (load-dependent cornering stiffness), C1 by {:.0}%, and the understeer gradient changes by {:+.3} deg/g — the loaded car is closer to neutral.",
            u.case, l.case, l.a - u.a, 100.0 * (l.mass * l.a / u.mass / u.a - 1.0), 100.0 * (l.free.c2.value / u.free.c2.value - 1.0), 100.0 * (l.free.c1.value / u.free.c1.value - 1.0),
            l.free.understeer_gradient_deg_per_g.value - u.free.understeer_gradient_deg_per_g.value));
    }
    save(
        &[crate::plot::cornering::yaw_gain(
            &refs,
            cases[0].steering_ratio,
            "fig_2e_yaw_gain_cases",
            "Figure 2e.1",
        )],
        res_dir,
        "cornering",
        &mut s2e,
    )?;
    s2e.p("Measured points: r/δ_s of each run's means against its speed; the model curve uses the fitted C1, C2. An understeering car's gain rises less than linearly with speed and peaks at the characteristic speed.");
    doc.sections.extend([s2a, s2b, s2c, s2d, s2e]);
    st.done("steady-state cornering");

    let o = frf::FrfOptions {
        window: 1024,
        overlap: 0.5,
        band: Band::default(),
    };
    let mut fr = Vec::new();
    for c in &cases {
        fr.push(frf::frf_case(g, &vf, c, o, true, false)?);
    }
    let mut s2f = Section::new("2f", "Transfer functions and yaw inertia");
    s2f.p("H1 estimates of δ_s → a_y and δ_s → r from the random-steer test (Hann window 1024 samples, 50% overlap), fitted over the band where both coherences are at least 0.8 within 0.1-3 Hz, each complex residual weighted by the H1 random error |H|·√((1−γ²)/(2 n_d γ²)). The rule of thumb Izz = m·a·b starts the fit.");
    let mut s2g = Section::new("2g", "State space with tyre relaxation");
    s2g.eq("(σ_i/u)·dFy_i/dt + Fy_i = C_i·α_i,   σ_i = C_i/k,   α1 = δ − (v + a r)/u,   α2 = −(v − b r)/u");
    s2g.eq("A = [0, −u, 1/m, 1/m; 0, 0, a/Izz, −b/Izz; −k, −k·a, −u·k/C1, 0; −k, k·b, 0, −u·k/C2]");
    s2g.eq("B = [0; 0; u·k/i_s; 0],   C = [0, 0, 1/m, 1/m; 0, 1, 0, 0],   D = [0; 0]   (states v, r, Fy1, Fy2; outputs a_y, r)");
    let mut s2h = Section::new("2h", "Tyre relaxation fitted");
    let mut rows_f = vec![
        std::iter::once("speed [km/h]".to_string())
            .chain(fr.iter().map(|x| f(x.result.u * 3.6, 2)))
            .collect::<Vec<_>>(),
        std::iter::once("Izz rule of thumb m·a·b [kg m²]".to_string())
            .chain(fr.iter().map(|x| f(x.result.izz_rule_of_thumb, 0)))
            .collect(),
        std::iter::once("Izz fitted, 95% [kg m²]".to_string())
            .chain(fr.iter().map(|x| {
                format!(
                    "{} {}",
                    f(x.result.yaw.values()[0], 0),
                    ci(x.result.yaw.estimates[0].ci95, 0)
                )
            }))
            .collect(),
        std::iter::once("band: points, Hz".to_string())
            .chain(fr.iter().map(|x| {
                format!(
                    "{}, {:.2}-{:.2}",
                    x.result.band_f.len(),
                    x.result.band_f.first().unwrap_or(&0.0),
                    x.result.band_f.last().unwrap_or(&0.0)
                )
            }))
            .collect(),
    ];
    for (lab, m) in [("rule of thumb", 0), ("fitted Izz", 1)] {
        rows_f.push(
            std::iter::once(format!("|error| a_y / r, {lab} [dB, deg]"))
                .chain(fr.iter().map(|x| {
                    let mm = if m == 0 {
                        &x.result.rule_metrics
                    } else {
                        &x.result.yaw_metrics
                    };
                    format!(
                        "{:.2} dB {:.1}° / {:.2} dB {:.1}°",
                        mm.mag_err_db_ay, mm.phase_err_deg_ay, mm.mag_err_db_r, mm.phase_err_deg_r
                    )
                }))
                .collect(),
        );
    }
    s2f.table("Table 2f.1: yaw inertia", &head, rows_f);
    let rows_h = vec![
        std::iter::once("k, 95% [N/m]".to_string())
            .chain(fr.iter().map(|x| {
                format!(
                    "{:.3e} [{:.3e}, {:.3e}]",
                    x.result.relax.values()[1],
                    x.result.relax.estimates[1].ci95[0],
                    x.result.relax.estimates[1].ci95[1]
                )
            }))
            .collect::<Vec<_>>(),
        std::iter::once("Izz with relaxation, 95% [kg m²]".to_string())
            .chain(fr.iter().map(|x| {
                format!(
                    "{} {}",
                    f(x.result.relax.values()[0], 0),
                    ci(x.result.relax.estimates[0].ci95, 0)
                )
            }))
            .collect(),
        std::iter::once("σ1 / σ2 [m]".to_string())
            .chain(
                fr.iter()
                    .map(|x| format!("{:.3} / {:.3}", x.result.sigma[0], x.result.sigma[1])),
            )
            .collect(),
        std::iter::once("correlation Izz-k".to_string())
            .chain(fr.iter().map(|x| f(x.result.relax.correlation[0][1], 3)))
            .collect(),
        std::iter::once("weighted residual S: none / relaxation".to_string())
            .chain(fr.iter().map(|x| {
                format!(
                    "{:.1} / {:.1}",
                    x.result.yaw_metrics.weighted_ssr, x.result.relax_metrics.weighted_ssr
                )
            }))
            .collect(),
        std::iter::once("|error| a_y / r with relaxation".to_string())
            .chain(fr.iter().map(|x| {
                let mm = &x.result.relax_metrics;
                format!(
                    "{:.2} dB {:.1}° / {:.2} dB {:.1}°",
                    mm.mag_err_db_ay, mm.phase_err_deg_ay, mm.mag_err_db_r, mm.phase_err_deg_r
                )
            }))
            .collect(),
        std::iter::once("F-test: F, p".to_string())
            .chain(
                fr.iter()
                    .map(|x| format!("{:.1}, {:.2e}", x.result.f_statistic, x.result.f_test_p)),
            )
            .collect(),
    ];
    s2h.table("Table 2h.1: relaxation fit", &head, rows_h);
    for (c, x) in cases.iter().zip(&fr) {
        let figs = frf::bode_figures(&c.case, &x.data, &x.result, x.base, x.result.u, true);
        save(&figs[..1], res_dir, "frf", &mut s2f)?;
        save(&figs[1..], res_dir, "frf", &mut s2h)?;
        let mut p = x.base;
        p.izz = x.result.relax.values()[0];
        let ss = p.state_space_relaxed(x.result.u, x.result.relax.values()[1]);
        let mut t = format!("{} at {:.2} m/s:\n", c.case, x.result.u);
        for (n, m) in [("A", &ss.a), ("B", &ss.b), ("C", &ss.c), ("D", &ss.d)] {
            t.push_str(&format!("{n} =\n"));
            for i in 0..m.nrows() {
                t.push_str(&format!(
                    "  [{}]\n",
                    (0..m.ncols())
                        .map(|j| format!("{:>12.4e}", m[(i, j)]))
                        .collect::<Vec<_>>()
                        .join(" ")
                ));
            }
        }
        s2g.pre(t.trim_end());
        for w in &x.result.warnings {
            s2h.p(format!("Warning ({}): {w}", c.case));
        }
        summary.insert(format!("2f_{}", c.case), frf::frf_json(x, true));
    }
    let better = fr.iter().all(|x| {
        x.result.relaxation_supported
            && x.result.relax_metrics.weighted_ssr < x.result.yaw_metrics.weighted_ssr
    });
    s2h.p(format!("{} {}",
        if better { "Yes: relaxation makes the model more accurate. The 2-state model's phase lags the measurement increasingly with frequency; the tyre lag σ/u supplies it." } else { "Relaxation does not improve the fit on these data." },
        fr.iter().map(|x| format!("{}: the weighted residual falls from {:.0} to {:.0}, the a_y phase error from {:.1}° to {:.1}°, F-test p = {:.1e}.", x.case, x.result.yaw_metrics.weighted_ssr, x.result.relax_metrics.weighted_ssr, x.result.yaw_metrics.phase_err_deg_ay, x.result.relax_metrics.phase_err_deg_ay, x.result.f_test_p)).collect::<Vec<_>>().join(" ")));
    doc.sections.extend([s2f, s2g, s2h]);
    st.done("FRFs, yaw inertia, relaxation");
    let (rows, te, fig_i, crit) = frf::eigen_run(&g.fits_dir, &names, &[50.0, 100.0, 150.0])?;
    let mut s2i = Section::new("2i", "Eigenvalues against speed");
    s2i.pre(te.trim_end());
    save(&[fig_i], res_dir, "eigen", &mut s2i)?;
    s2i.p(format!("The yaw/side-slip mode's natural frequency falls and its damping ratio drops with speed (the slip-angle forces act like dampers whose coefficients scale with 1/u). {} The tyre-lag modes of the relaxation model are fast and well damped; relaxation lowers the damping of the yaw mode slightly, most at high speed.",
        if crit.is_empty() { "Both cases are understeered: no critical speed up to 200 km/h.".to_string() } else { format!("Critical speeds: {crit:?}.") }));
    summary.insert("2i".into(), json!({"rows": rows, "critical": crit}));
    doc.sections.push(s2i);
    st.done("eigenvalues");
    let mut s2j = Section::new("2j", "J-turn");
    let mut s2k = Section::new("2k", "Double lane change");
    let mut cmp_rows = Vec::new();
    for c in &names {
        let (jr, _, _, fj) = sim::run_manoeuvre(g, &vf, c, true, None, None)?;
        let (lr, _, _, fl) = sim::run_manoeuvre(g, &vf, c, false, None, None)?;
        s2j.pre(sim::text(&jr).trim_end());
        save(&[fj], res_dir, "sim", &mut s2j)?;
        s2k.pre(sim::text(&lr).trim_end());
        save(&[fl], res_dir, "sim", &mut s2k)?;
        cmp_rows.push(vec![
            c.clone(),
            format!(
                "{:.1} / {:.1}",
                jr.rigid_ay.fit_percent, jr.rigid_r.fit_percent
            ),
            format!(
                "{:.1} / {:.1}",
                jr.relaxed_ay.fit_percent, jr.relaxed_r.fit_percent
            ),
            format!(
                "{:.1} / {:.1}",
                lr.rigid_ay.fit_percent, lr.rigid_r.fit_percent
            ),
            format!(
                "{:.1} / {:.1}",
                lr.relaxed_ay.fit_percent, lr.relaxed_r.fit_percent
            ),
            format!("{:.2} / {:.2}", jr.peak_ay, lr.peak_ay),
            format!(
                "{:.1} / {:.1}",
                100.0 * (jr.speed_max - jr.speed_min) / jr.speed_mean,
                100.0 * (lr.speed_max - lr.speed_min) / lr.speed_mean
            ),
            format!("{:.2} / {:.2}", jr.steer_f90_hz, lr.steer_f90_hz),
        ]);
        summary.insert(
            format!("2j_{c}"),
            serde_json::to_value(&jr).unwrap_or_default(),
        );
        summary.insert(
            format!("2k_{c}"),
            serde_json::to_value(&lr).unwrap_or_default(),
        );
    }
    s2j.p("The measured steering drives both models at a constant 100 km/h. Relaxation improves the transient (the response times come closer to the measured ones); the steady level is set by C1, C2, so both models share the steady-state error, which grows as the J-turn level approaches the end of the linear range.");
    s2k.table(
        "Table 2k.1: J-turn against lane change, fit % a_y / r, and why they differ",
        &[
            "case",
            "J-turn no relax.",
            "J-turn relax.",
            "lane change no relax.",
            "lane change relax.",
            "peak |a_y| J / LC [m/s²]",
            "speed variation J / LC [%]",
            "90% steering power below J / LC [Hz]",
        ],
        cmp_rows,
    );
    s2k.p("The lane change is predicted less well than the J-turn: its peak lateral acceleration lies well beyond the 4 m/s² linear range where C1 and C2 were fitted (the tyres saturate and the load transfer lowers the axle stiffness), its speed falls by about a fifth while the model runs at the average speed, and its steering is a fast, large input whose power reaches the frequencies where the single-track model's phase errors matter (and relaxation helps most). The J-turn's steering power lies below 0.2 Hz: an almost steady-state test.");
    doc.sections.extend([s2j, s2k]);
    st.done("J-turn and lane change");

    // ---------------- Part 3: brush tyre ----------------
    let bp = BrushParams::load(&g.data_dir.join("brush.toml"))?;
    let figs = tyre::all_figures(&bp);
    let fz = 4000.0;
    let a4 = brush::contact_half_length(fz, &bp);
    let c4 = brush::slip_stiffness(fz, &bp);
    let th = brush::theta(fz, &bp);
    let asl = (1.0 / th).atan().to_degrees();
    let mut s3a = Section::new("3a", "Contact length");
    s3a.eq("ρ = Fz/c_z,   a = 0.35·r_f·(ρ/r_f + 2.25·√(ρ/r_f))   (VD sheets p. 181)");
    s3a.p(format!("At 4000 N: ρ = {:.1} mm, a = {:.2} mm. The half-length grows steeply at small loads (the √ term) and almost linearly beyond.", 1e3 * fz / bp.c_z, 1e3 * a4));
    save(&figs[..1], res_dir, "tyre", &mut s3a)?;
    let mut s3b = Section::new("3b", "The brush model function");
    s3b.eq("σx = κ/(1+κ),   σy = tan α/(1+κ),   σ = √(σx² + σy²),   θ = 2·c_p·a²/(3·μ·Fz)");
    s3b.eq("θσ < 1: F = μFz·(1 − λ³), λ = 1 − θσ;   θσ ≥ 1: F = μFz;   Fx = F·σx/σ, Fy = F·σy/σ,   Mz = −a·λ³(1−λ)/(1−λ³)·Fy");
    s3b.p(
        "Listing of the function (src/model/brush.rs, taken from the source when vdyn is built):",
    );
    s3b.pre(brush_listing());
    let lock = brush::forces(-1.0, 5f64.to_radians(), fz, &bp)
        .map_err(|e| crate::error::Error::Internal(e.to_string()))?;
    s3b.p(format!("Complete wheel lock (κ = −1 exactly): 1 + κ = 0 makes the theoretical slips infinite, so the function takes the limit: full sliding, the force along the sliding velocity, whose direction is (κ·cos α, sin α) = (−cos α, sin α), and Mz = 0 (no adhesion region, no trail). At α = 5° and 4000 N that is Fx = {:.0} N, Fy = {:.0} N; the values for κ → −1 tend to these (tested).", lock.fx, lock.fy));
    let mut s3c = Section::new("3c", "Pure slip characteristics");
    s3c.p(format!("At 4000 N: slip stiffness 2·c_p·a² = {:.1} kN (per rad and per unit slip alike), θ = {:.3}, full sliding from α = {:.2}° (tan α = 1/θ) and from κ = {:.3} in braking; the initial pneumatic trail is a/3 = {:.1} mm and Mz vanishes at full sliding. Curves at 2000 and 6000 N for comparison: the peak force scales with μ·Fz, the slip stiffness with a².", c4 / 1e3, th, asl, -1.0 / (1.0 + th), 1e3 * a4 / 3.0));
    save(&figs[1..4], res_dir, "tyre", &mut s3c)?;
    let mut s3d = Section::new("3d", "Combined slip characteristics");
    save(&figs[4..], res_dir, "tyre", &mut s3d)?;
    s3d.p("Fy falls as |κ| grows (the force circle |F| ≤ μFz is shared), and Fx falls as α grows. At α = 90° the model gives Fx = 0 and Fy = μFz for every κ, with Mz = 0. Is that realistic? No: at 90° the forward velocity V cos α is zero, so κ has lost its meaning; a real wheel that spins or is braked while sliding sideways has a circumferential sliding speed that does produce a longitudinal force, the friction coefficient drops at such sliding speeds, and the tread and carcass deformations are far from the brush's straight bristles. The 90° curves only show the limit 'everything slides sideways'.");
    summary.insert("3".into(), json!({"fz": fz, "a_m": a4, "slip_stiffness": c4, "theta": th, "alpha_full_sliding_deg": asl, "lock_alpha5": lock}));
    doc.sections.extend([s3a, s3b, s3c, s3d]);
    st.done("brush tyre");

    // Write.
    let html = doc.to_html();
    atomic::write_str(&res_dir.join("index.html"), &html)?;
    atomic::write_str(&res_dir.join("report.md"), &doc.to_markdown())?;
    let sj = serde_json::to_string_pretty(&Value::Object(summary)).unwrap_or_default();
    atomic::write_str(&res_dir.join("summary.json"), &format!("{sj}\n"))?;
    st.done("report written");
    st.bar.finish_and_clear();
    let total = st.t0.elapsed().as_secs_f64();
    let mut text = format!(
        "wrote {}, {}, {}\n",
        res_dir.join("index.html").display(),
        res_dir.join("report.md").display(),
        res_dir.join("summary.json").display()
    );
    if a.timings {
        for (n, t) in &st.times {
            text.push_str(&format!("  {:>8.1} ms  {n}\n", 1e3 * t));
        }
        text.push_str(&format!("  {:>8.1} ms  total\n", 1e3 * total));
    }
    Ok(Output {
        text,
        json: json!({"index": res_dir.join("index.html").display().to_string(), "sections": doc.sections.iter().map(|s| s.id.clone()).collect::<Vec<_>>(), "seconds": total}),
    })
}
