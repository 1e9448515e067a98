//! Renders the typed results of the whole study ([`Study`]) into the report's [`Document`].
//!
//! Every sentence that depends on the data is chosen here from the numbers it describes:
//! verdicts per case (with the neutral band stated), which case is closer to neutral and the
//! direction the CG moved, whether relaxation improves each output of each case and by how
//! much, whether the −2 slope holds within its interval, the road class, whether a critical
//! speed exists in the swept range, the steering-power frequencies, and the provenance line
//! (the synthetic-data banner only for a folder that declares itself synthetic). Every
//! number in a sentence is a field of the result it describes (or that field in a display
//! unit: mm, km/h, %, deg, kN).

use super::{Document, FigureBlock, Section};
use crate::error::Result;
use crate::ident::cornering::Formulation;
use crate::ident::Interval;
use crate::model::halfcar::SIGNAL_FLOW;
use crate::plot::{self, Figure};
use crate::study::all::{CaseStudy, Study};
use crate::study::cornering::{SpecialSpeed, Steer};
use crate::study::dynamics::row_yaw_mode;
use crate::study::manoeuvres::ManoeuvreStudy;

/// The brush model's source, for the listing of item 3b (taken at build time).
const BRUSH_SOURCE: &str = include_str!("../model/brush.rs");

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

fn iv(v: &Interval, p: usize) -> String {
    format!("{:.p$} {}", v.value, ci(v.ci95, p))
}

fn list(v: &[f64], p: usize) -> String {
    v.iter().map(|x| f(*x, p)).collect::<Vec<_>>().join(", ")
}

/// "a, b and c".
fn and_list(items: &[String]) -> String {
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        n => format!("{} and {}", items[..n - 1].join(", "), items[n - 1]),
    }
}

/// Adds a figure; its SVG is rendered by [`document`] once every section is built.
fn fig(sec: &mut Section, figure: Figure) -> Result<()> {
    sec.fig(FigureBlock {
        stem: figure.stem.clone(),
        caption: figure.caption(),
        svg: String::new(),
        figure,
    });
    Ok(())
}

/// Renders the SVG of every figure of `doc` on `jobs` threads, each taking the next figure
/// in order. Each SVG is a pure function of its figure, so the page does not depend on
/// the number of threads.
fn render_figures(doc: &mut Document, jobs: usize) -> Result<()> {
    let mut figs: Vec<&mut FigureBlock> = doc
        .sections
        .iter_mut()
        .flat_map(|s| s.blocks.iter_mut())
        .filter_map(|b| match b {
            crate::report::Block::Figure(f) => Some(f),
            _ => None,
        })
        .collect();
    let svgs = {
        let shared: Vec<&FigureBlock> = figs.iter().map(|f| &**f).collect();
        crate::parallel::map_in_order(&shared, jobs, |f| f.figure.to_svg())
    };
    for (f, svg) in figs.iter_mut().zip(svgs) {
        f.svg = svg.unwrap_or_else(|| {
            Err(crate::error::Error::Internal(format!(
                "{}: rendering panicked",
                f.stem
            )))
        })?;
    }
    Ok(())
}

/// What part 2 is rendered from: every case of the study (the single page), or one case
/// (its page in a campaign), with the study-wide items part 2 refers to.
pub struct Part2<'a> {
    /// The cases, in order.
    pub cases: &'a [CaseStudy],
    /// 2d: every case against the first (empty on a case page).
    pub case_changes: &'a [crate::study::cornering::CaseChange],
    /// 2i of these cases.
    pub eigen: &'a crate::study::dynamics::EigenStudy,
    /// The study's options.
    pub options: &'a crate::study::all::StudyOptions,
    /// The data folder's declaration (truth and coverage of synthetic data).
    pub provenance: &'a crate::study::Provenance,
}

impl Part2<'_> {
    /// Case names in order.
    pub fn case_names(&self) -> Vec<String> {
        self.cases
            .iter()
            .map(|c| c.cornering.case.clone())
            .collect()
    }
}

impl Study {
    /// The part-2 view of the whole study.
    pub fn part2(&self) -> Part2<'_> {
        Part2 {
            cases: &self.cases,
            case_changes: &self.case_changes,
            eigen: &self.eigen,
            options: &self.options,
            provenance: &self.provenance,
        }
    }
}

/// A row of a table: a label and one cell per case.
fn row(label: &str, cases: &[CaseStudy], cell: impl Fn(&CaseStudy) -> String) -> Vec<String> {
    std::iter::once(label.to_string())
        .chain(cases.iter().map(cell))
        .collect()
}

/// The whole report.
pub fn document(s: &Study) -> Result<Document> {
    let mut doc = Document {
        title: "vdyn study report: half-car ride, single-track handling, brush tyre".into(),
        intro: intro(s),
        sections: Vec::new(),
    };
    part1(s, &mut doc)?;
    if s.case_pages {
        let links: Vec<Option<String>> = s
            .rows
            .iter()
            .map(|r| Some(format!("cases/{}.html", r.case)))
            .collect();
        doc.sections.push(case_table(&s.rows, &links));
    } else {
        part2(&s.part2(), &mut doc)?;
        doc.sections
            .push(case_table(&s.rows, &vec![None; s.rows.len()]));
    }
    part3(s, &mut doc)?;
    render_figures(&mut doc, s.options.jobs)?;
    Ok(doc)
}

/// The page of one case of a campaign: part 2 of that case (2a-2k and the items beyond
/// the exercise), with its own eigenvalue table and truth.
pub fn case_document(
    c: &CaseStudy,
    eigen: &crate::study::dynamics::EigenStudy,
    options: &crate::study::all::StudyOptions,
    provenance: &crate::study::Provenance,
) -> Result<Document> {
    let case = &c.cornering.case;
    let mut intro = vec![format!(
        "Part 2 of case {case}, one of the cases of the study whose report is ../index.html (part 1, every case side by side in Table 2all.1, and part 3). Generated by `vdyn report` (vdyn {}) from the data folder {}.",
        env!("CARGO_PKG_VERSION"),
        provenance.data_dir
    )];
    if provenance.synthetic {
        intro.push(format!(
            "Its measurement files are synthetic: the folder declares them generated by {} (truth.toml), not measured on a real car, so the identified values are checked against the truth it records (Table 2+.1).",
            provenance.generator.as_deref().unwrap_or("vdyn synth")
        ));
    }
    let mut doc = Document {
        title: format!("vdyn case report: {case}"),
        intro,
        sections: Vec::new(),
    };
    let view = Part2 {
        cases: std::slice::from_ref(c),
        case_changes: &[],
        eigen,
        options,
        provenance,
    };
    part2(&view, &mut doc)?;
    render_figures(&mut doc, 1)?;
    Ok(doc)
}

/// Every case side by side: Table 2all.1, sortable in the page.
fn case_table(rows: &[crate::study::summary::CaseRow], links: &[Option<String>]) -> Section {
    let mut sec = Section::new("2all", "Every case side by side");
    let count = |v: &str| rows.iter().filter(|r| r.verdict == v).count();
    sec.p(format!(
        "{} cases in the order of vehicle.toml: {} understeer, {} neutral, {} oversteer (2d's verdict). Click a column header to sort the table by it; click again to reverse.{}",
        rows.len(),
        count("understeer"),
        count("neutral"),
        count("oversteer"),
        if links.iter().any(|l| l.is_some()) {
            " Each case name links to the page with the case's part 2 (2a-2k and the items beyond the exercise)."
        } else {
            ""
        }
    ));
    let body = rows
        .iter()
        .map(|r| {
            vec![
                r.case.clone(),
                format!("{} / {}", f(r.axle_masses[0], 1), f(r.axle_masses[1], 1)),
                f(r.a, 3),
                iv(&r.c1, 0),
                iv(&r.c2, 0),
                iv(&r.understeer_gradient_deg_per_g, 3),
                r.verdict.clone(),
                r.special_speed_kmh.map_or("–".into(), |v| f(v, 0)),
                iv(&r.izz, 0),
                format!(
                    "{:.3e} [{:.3e}, {:.3e}]",
                    r.k.value, r.k.ci95[0], r.k.ci95[1]
                ),
                f(r.jturn_ay_fit_percent, 1),
                format!(
                    "{} / {}",
                    f(r.lane_ay_fit_percent[0], 1),
                    f(r.lane_ay_fit_percent[1], 1)
                ),
                f(r.lane_peak_ay, 2),
            ]
        })
        .collect();
    sec.sortable(super::SortTable {
        caption: "Table 2all.1: every case side by side (95% intervals)".into(),
        head: [
            "case",
            "front / rear axle mass [kg]",
            "a [m]",
            "C1 [N/rad]",
            "C2 [N/rad]",
            "η [deg/g]",
            "verdict",
            "characteristic / critical speed [km/h]",
            "Izz [kg m²]",
            "k [N/m]",
            "J-turn a_y fit [%]",
            "lane change a_y fit, linear / nonlinear [%]",
            "lane change peak a_y [m/s²]",
        ]
        .map(String::from)
        .to_vec(),
        rows: body,
        links: links.to_vec(),
    });
    sec
}

fn intro(s: &Study) -> Vec<String> {
    let p = &s.provenance;
    let first = if p.synthetic {
        format!(
            "Generated by `vdyn report` (vdyn {}) from the data folder {}. Its measurement files are synthetic: the folder declares them generated by {}{} (truth.toml), a virtual proving ground, not measured on a real car, so the identified values can be checked against the truth it records (Table 2+.1).",
            s.vdyn_version,
            p.data_dir,
            p.generator.as_deref().unwrap_or("vdyn synth"),
            p.seed.map(|x| format!(" with seed {x}")).unwrap_or_default()
        )
    } else {
        format!(
            "Generated by `vdyn report` (vdyn {}) from the measurement files of the data folder {}; the SHA-256 of every input file is recorded in the fit files.",
            s.vdyn_version, p.data_dir
        )
    };
    let mut v = vec![
        first,
        format!(
            "Cases in the order of vehicle.toml: {}. Sections follow the exercise (1a ... 3d). Equations and figures are numbered; each identification lists its estimates with 95% intervals, correlation, goodness of fit and the data range used.",
            and_list(&s.case_names())
        ),
    ];
    if s.case_pages {
        v.push(format!(
            "With {} cases, each case's part 2 (2a-2k and the items beyond the exercise) is on a page of its own, cases/<case>.html, linked from Table 2all.1; this page holds part 1, every case side by side and part 3.",
            s.rows.len()
        ));
    }
    v
}

fn part1(s: &Study, doc: &mut Document) -> Result<()> {
    let p1 = &s.part1;
    let hp = &p1.statics.params;
    let st = &p1.statics.statics;
    let mut s1a = Section::new("1a", "Sprung mass and centre of gravity");
    s1a.eq(
        "m_s = (m_FL − m_a1) + (m_RL − m_a2),   a = L·(m_RL − m_a2)/m_s,   b = L − a",
        r"m_s = (m_{FL} - m_{a1}) + (m_{RL} - m_{a2}), \quad a = \frac{L\,(m_{RL} - m_{a2})}{m_s}, \quad b = L - a",
    );
    s1a.table(
        "Table 1a.1: half-car statics",
        &["quantity", "value"],
        vec![
            vec!["wheelbase L [m]".into(), f(hp.wheelbase, 3)],
            vec!["sprung mass m_s [kg]".into(), f(st.m_s, 1)],
            vec!["a (CG to front axle) [m]".into(), f(st.a, 4)],
            vec!["b (CG to rear axle) [m]".into(), f(st.b, 4)],
            vec![
                "spring preload front / rear [N]".into(),
                format!(
                    "{} / {}",
                    f(st.spring_preload_front, 1),
                    f(st.spring_preload_rear, 1)
                ),
            ],
            vec![
                "tyre preload front / rear [N]".into(),
                format!(
                    "{} / {}",
                    f(st.tyre_preload_front, 1),
                    f(st.tyre_preload_rear, 1)
                ),
            ],
        ],
    );
    doc.sections.push(s1a);
    let mut s1b = Section::new("1b", "Equations of motion with gravity");
    s1b.p("States: body CG heave z_s (up), pitch θ (nose down), unsprung displacements z_u1, z_u2 (up), all from the geometry at t = 0. Deflections are positive in compression: d_si = z_ui − z_i with z_1 = z_s − aθ, z_2 = z_s + bθ; d_ti = z_ri − z_ui. Forces F_si = P_si + k_si d_si + d_si ḋ_si and F_ti = P_ti + k_t d_ti (P: preloads, zero without preload).");
    s1b.eq(
        "m_s z̈_s = F_s1 + F_s2 − m_s g",
        r"m_s \ddot{z}_s = F_{s1} + F_{s2} - m_s g",
    );
    s1b.eq(
        "I_y θ̈ = −a F_s1 + b F_s2",
        r"I_y \ddot{\theta} = -a F_{s1} + b F_{s2}",
    );
    s1b.eq(
        "m_a1 z̈_u1 = F_t1 − F_s1 − m_a1 g",
        r"m_{a1} \ddot{z}_{u1} = F_{t1} - F_{s1} - m_{a1} g",
    );
    s1b.eq(
        "m_a2 z̈_u2 = F_t2 − F_s2 − m_a2 g",
        r"m_{a2} \ddot{z}_{u2} = F_{t2} - F_{s2} - m_{a2} g",
    );
    s1b.p("In state-space form ẋ = A x + B (z_r1, z_r2, 1): the third input carries gravity and the preloads, so one exact discretisation covers every test (src/model/halfcar).");
    doc.sections.push(s1b);
    let mut s1c = Section::new("1c", "Block diagram");
    s1c.p("Signal flow of the model, laid out like the car: front on the left, rear on the right, body on top, road at the bottom.");
    s1c.pre(SIGNAL_FLOW);
    doc.sections.push(s1c);

    let mut s1d = Section::new("1d", "Flat road");
    let fl = &p1.flat_free;
    let se = &fl.settled;
    s1d.p(format!(
        "Without preload the springs start at their free length: the body falls under gravity, oscillates at its bounce and pitch frequencies and settles, damped, to the static deflections. The settled values equal the hand calculation deflection = load carried / stiffness within {} mm: front spring {} mm ({} N / {} N/m), rear spring {} mm ({} N / {} N/m), front tyre {} mm, rear tyre {} mm; the CG {} {} mm. With the preloads P_s = m_s g b/L, m_s g a/L and P_t = P_s + m_a g the model starts in equilibrium: the largest acceleration is {:.1e} m/s².",
        f(1e3 * fl.hand_difference, 3),
        f(1e3 * se.spring_deflection_front, 2),
        f(st.spring_preload_front, 1),
        f(hp.spring_front, 0),
        f(1e3 * se.spring_deflection_rear, 2),
        f(st.spring_preload_rear, 1),
        f(hp.spring_rear, 0),
        f(1e3 * se.tyre_deflection_front, 2),
        f(1e3 * se.tyre_deflection_rear, 2),
        if se.z_cg <= 0.0 { "sinks" } else { "rises" },
        f(1e3 * se.z_cg.abs(), 2),
        p1.flat_preload.max_acceleration
    ));
    fig(&mut s1d, plot::halfcar::flat(&fl.trace, false))?;
    fig(&mut s1d, plot::halfcar::flat(&p1.flat_preload.trace, true))?;
    doc.sections.push(s1d);

    let mut s1e = Section::new("1e", "Road step");
    let sp = &p1.step;
    let so = &sp.options;
    let opt_t = |x: Option<f64>| x.map_or("never".to_string(), |v| format!("t = {} s", f(v, 3)));
    s1e.p(format!(
        "A {} m step after {} m at {} km/h; tyre contact is {}. The front tyre force jumps at {} and the rear one at {} (geometry: {} s and {} s): {}. Peak tyre forces {} N front and {} N rear.",
        so.height,
        so.at,
        so.speed_kmh,
        if so.unilateral { "unilateral (a tyre cannot pull the road)" } else { "linear (bilateral)" },
        opt_t(sp.front_first_change_s),
        opt_t(sp.rear_first_change_s),
        f(sp.arrival_expected_s[0], 3),
        f(sp.arrival_expected_s[1], 3),
        if sp.front_first { "the front tyre meets the step first" } else { "the front tyre does not react first" },
        f(sp.peak_tyre_force_front, 0),
        f(sp.peak_tyre_force_rear, 0)
    ));
    if sp.lift_off.is_empty() {
        s1e.p("No tyre leaves the road.");
    } else {
        let l: Vec<String> = sp
            .lift_off
            .iter()
            .map(|l| {
                format!(
                    "the {} tyre from {} to {} s",
                    ["front", "rear"][l.wheel],
                    f(l.from, 3),
                    f(l.to, 3)
                )
            })
            .collect();
        s1e.p(format!("The tyres lose contact: {}.", and_list(&l)));
    }
    fig(
        &mut s1e,
        plot::halfcar::step(
            &sp.trace,
            sp.linear.as_ref(),
            sp.arrival_expected_s,
            so.height,
        ),
    )?;
    doc.sections.push(s1e);

    let rd = &p1.road;
    let mut s1f = Section::new("1f", "Road spectrum and ISO 8608 class");
    s1f.eq(
        "Gd(n) = Gd(n0)·(n/n0)^(−w),   n0 = 0.1 cycles/m,   w = 2",
        r"G_d(n) = G_d(n_0) \left(\frac{n}{n_0}\right)^{-w}, \quad n_0 = 0.1\ \text{cycles/m}, \quad w = 2",
    );
    let (b0, b1) = rd.band_cycles_per_m;
    s1f.table(
        "Table 1f.1: road tracks",
        &[
            "track",
            "slope, 95%",
            "−2 slope",
            "Gd(n0) [1e-6 m³]",
            "ISO 8608 class",
            "IRI [m/km]",
            "RMS [mm]",
        ],
        rd.tracks
            .iter()
            .zip(&rd.minus_two_slope)
            .map(|(t, sh)| {
                vec![
                    t.track.clone(),
                    format!("{} ± {}", f(t.slope.slope, 3), f(t.slope.slope_ci95, 3)),
                    if *sh { "shows" } else { "does not show" }.into(),
                    f(t.gd_n0 * 1e6, 1),
                    t.class.to_string(),
                    f(t.iri, 2),
                    f(t.rms * 1e3, 2),
                ]
            })
            .collect(),
    );
    let slopes: Vec<String> = rd
        .tracks
        .iter()
        .zip(&rd.minus_two_slope)
        .map(|(t, sh)| {
            format!(
                "the {} track falls with a slope of {} ± {}, which {} −2",
                t.track,
                f(t.slope.slope, 2),
                f(t.slope.slope_ci95, 2),
                if *sh {
                    "is consistent with"
                } else {
                    "departs from"
                }
            )
        })
        .collect();
    let class = if rd.same_class {
        format!(
            "Both tracks fall in ISO 8608 class {} (Gd(n0) = {} and {}·10⁻⁶ m³; class limits drawn in the figure).",
            rd.tracks[0].class,
            f(rd.tracks[0].gd_n0 * 1e6, 1),
            f(rd.tracks[1].gd_n0 * 1e6, 1)
        )
    } else {
        format!(
            "The tracks fall in different ISO 8608 classes: {}.",
            and_list(
                &rd.tracks
                    .iter()
                    .map(|t| format!(
                        "{} {} (Gd(n0) = {}·10⁻⁶ m³)",
                        t.track,
                        t.class,
                        f(t.gd_n0 * 1e6, 1)
                    ))
                    .collect::<Vec<_>>()
            )
        )
    };
    s1f.p(format!(
        "On log-log axes over {b0}-{b1} cycles/m (one-third-octave bands), {}. A slope shows the −2 of ISO 8608 when −2 lies within its 95% interval or within ±{} of it. {class}",
        and_list(&slopes),
        rd.slope_tolerance
    ));
    fig(&mut s1f, plot::halfcar::road_psd(&rd.tracks))?;
    doc.sections.push(s1f);

    let rr = &p1.ride;
    let mut s1g = Section::new(
        "1g",
        &format!(
            "Ride over the measured road at {} km/h",
            f(rr.options.speed_kmh, 0)
        ),
    );
    s1g.table(
        &format!(
            "Table 1g.1: peak, RMS and peak/RMS (dynamic parts), {} m, {} ms output",
            f(rr.options.length_m, 0),
            f(1e3 * rr.output_step_s, 0)
        ),
        &["signal", "peak", "RMS", "peak/RMS"],
        rr.table
            .iter()
            .map(|x| {
                vec![
                    format!("{} [{}]", x.signal, x.unit),
                    format!("{:.4}", x.peak),
                    format!("{:.4}", x.rms),
                    format!("{:.2}", x.crest),
                ]
            })
            .collect(),
    );
    let (g0, g1) = rr.gaussian_crest;
    let [c0, c1] = rr.crest_range;
    let crest = if c0 >= g0 && c1 <= g1 {
        format!("within the {g0}-{g1} of a Gaussian random response")
    } else if c1 > g1 {
        format!("above the {g0}-{g1} of a Gaussian random response for some signals: their peaks come from isolated events of the road")
    } else {
        format!("below the {g0}-{g1} of a Gaussian random response for some signals: the record holds no isolated peaks")
    };
    s1g.p(format!(
        "The peak/RMS ratio lies between {} and {}: {crest}. ISO 2631-1 Wk-weighted RMS of the body acceleration: a_w = {} m/s².",
        f(c0, 1),
        f(c1, 1),
        f(rr.wk_rms, 3)
    ));
    fig(
        &mut s1g,
        plot::halfcar::ride(&rr.trace, rr.static_tyre_load[0], rr.static_tyre_load[1]),
    )?;
    doc.sections.push(s1g);

    let mut s1h = Section::new("1h", "Acceleration spectra");
    let mname = |i: usize| {
        rr.modes
            .get(i)
            .map(|m| format!("{} {} Hz", m.name, f(m.damped_hz, 2)))
            .unwrap_or_default()
    };
    // Every statement on the spectra is chosen by what was measured on them.
    let sp = &rr.spectra;
    let at_modes = |i: usize, which: &str| {
        if sp.peak_near_mode[i] {
            format!("at the {which}")
        } else {
            format!("away from the {which}")
        }
    };
    let pitch_note = if !sp.peak_near_mode[1] && !rr.heave_notches_hz.is_empty() {
        format!(
            " (the wheelbase filter passes pitch input most strongly at V/(2L) = {} Hz, where the heave input cancels)",
            f(rr.heave_notches_hz[0], 2)
        )
    } else {
        String::new()
    };
    let notch = |depth: f64, spectrum: &str, what: &str| {
        if depth.is_nan() {
            format!("the {spectrum} spectrum does not reach the first {what} frequency")
        } else if depth < crate::study::ride::NOTCH_DEPTH_MAX {
            format!(
                "the {spectrum} spectrum falls to {}% of its level 15% to either side",
                f(100.0 * depth, 0)
            )
        } else {
            format!(
                "the {spectrum} spectrum shows no clear notch there ({}% of its level 15% to either side): heave and pitch are coupled in this car, so the other input reaches it",
                f(100.0 * depth, 0)
            )
        }
    };
    s1h.p(format!(
        "Below {} Hz (between the body modes and wheel hop) the CG spectrum peaks at {} Hz, {}, and the pitch spectrum at {} Hz, {}{pitch_note}; above it the front and rear unsprung spectra peak at {} and {} Hz, {} ({}, {}). The front and rear wheels see the same road L/V = {} s apart, so the heave input cancels at (2k+1)·V/(2L) = {} Hz and the pitch input at k·V/L = {} Hz (marked): at the first heave cancellation {}, and at the first pitch cancellation {}.",
        f(sp.band_split_hz, 2),
        f(sp.peak_hz[0], 2),
        at_modes(0, &format!("body modes ({}, {})", mname(0), mname(1))),
        f(sp.peak_hz[1], 2),
        at_modes(1, "body modes"),
        f(sp.peak_hz[2], 2),
        f(sp.peak_hz[3], 2),
        match (sp.peak_near_mode[2], sp.peak_near_mode[3]) {
            (true, true) => "both at wheel hop",
            (false, false) => "both away from wheel hop",
            (true, false) => "the front at wheel hop, the rear away from it",
            (false, true) => "the rear at wheel hop, the front away from it",
        },
        mname(2),
        mname(3),
        f(rr.wheelbase_delay_s, 3),
        list(&rr.heave_notches_hz, 2),
        list(&rr.pitch_notches_hz, 2),
        notch(sp.notch_depth[0], "CG", "heave-cancellation"),
        notch(sp.notch_depth[1], "pitch", "pitch-cancellation")
    ));
    fig(
        &mut s1h,
        plot::halfcar::spectra(
            &rr.psd_f,
            &rr.psd,
            &rr.modes,
            &rr.heave_notches_hz,
            &rr.pitch_notches_hz,
            crate::study::ride::SPECTRA_F_MAX,
        ),
    )?;
    s1h.table(
        "Table 1h.1: modes of the half car",
        &["mode", "undamped [Hz]", "damped [Hz]", "damping ratio"],
        p1.modes
            .iter()
            .map(|m| {
                vec![
                    m.name.clone(),
                    f(m.undamped_hz, 3),
                    f(m.damped_hz, 3),
                    f(m.damping_ratio, 3),
                ]
            })
            .collect(),
    );
    doc.sections.push(s1h);

    let d = &p1.dampers;
    let o = &d.optimum;
    let mut s1o = Section::new("1+", "Beyond the exercise: damper optimisation");
    s1o.p(format!(
        "Front/rear damping that minimises a_w on this road with dynamic tyre-load RMS ≤ {}% of static load (argmin Nelder-Mead, {} ms steps): {} / {} N s/m give a_w = {} m/s² against {} m/s² for the {} / {} N s/m of halfcar.toml ({:+.1}%), with tyre-load RMS {}% / {}% of static. {}",
        f(100.0 * d.options.limit, 0),
        f(1e3 * d.options.step_s, 0),
        f(o.best.damper_front, 0),
        f(o.best.damper_rear, 0),
        f(o.best.comfort_aw, 3),
        f(o.baseline.comfort_aw, 3),
        f(o.baseline.damper_front, 0),
        f(o.baseline.damper_rear, 0),
        d.comfort_change_percent,
        f(100.0 * o.best.tyre_load_front, 1),
        f(100.0 * o.best.tyre_load_rear, 1),
        if o.best.damper_front < o.baseline.damper_front && o.best.damper_rear < o.baseline.damper_rear {
            // Whether the tyre-load limit stops the softening, or comfort itself does.
            let worst = o.best.tyre_load_front.max(o.best.tyre_load_rear);
            if worst >= DAMPER_LIMIT_ACTIVE * d.options.limit {
                format!(
                    "Softer damping is more comfortable until the wheels' hop is no longer controlled: the {} tyre-load RMS reaches the limit.",
                    if o.best.tyre_load_front >= o.best.tyre_load_rear { "front" } else { "rear" }
                )
            } else {
                format!(
                    "The optimum lies inside the tyre-load limit (largest tyre-load RMS {}% against {}%): there a_w itself is smallest, and softer damping raises it again as the body's resonances are less damped.",
                    f(100.0 * worst, 1),
                    f(100.0 * d.options.limit, 0)
                )
            }
        } else if o.best.damper_front > o.baseline.damper_front && o.best.damper_rear > o.baseline.damper_rear {
            "Here firmer damping is both more comfortable and within the tyre-load limit.".into()
        } else {
            "The optimum softens one axle and firms the other.".into()
        }
    ));
    for w in &d.warnings {
        s1o.p(format!("Warning: {w}."));
    }
    fig(&mut s1o, plot::halfcar::tradeoff(o))?;
    doc.sections.push(s1o);
    Ok(())
}

/// Share of the tyre-load limit from which the damper optimum counts as stopped by it: the
/// quadratic penalty lets the optimum sit just below or above the limit when it binds.
const DAMPER_LIMIT_ACTIVE: f64 = 0.98;

fn gof_rows(cases: &[CaseStudy], pick: fn(&CaseStudy) -> &Formulation) -> Vec<Vec<String>> {
    vec![
        row("C1 [N/rad], default 95%", cases, |c| iv(&pick(c).c1, 0)),
        row("C2 [N/rad], default 95%", cases, |c| iv(&pick(c).c2, 0)),
        row("C1 / C2 noise-only 95%", cases, |c| {
            let u = &pick(c).uncertainty;
            format!("{} / {}", ci(u[0].noise.ci95, 0), ci(u[1].noise.ci95, 0))
        }),
        row("default interval from", cases, |c| {
            pick(c).uncertainty[0].default_kind.clone()
        }),
        row("correlation C1-C2", cases, |c| {
            f(pick(c).correlation_c1_c2, 3)
        }),
        row("η [deg/g], default 95%", cases, |c| {
            iv(&pick(c).understeer_gradient_deg_per_g, 3)
        }),
        row("reduced χ² (s²)", cases, |c| f(pick(c).fit.s2, 2)),
        row("R² steering / side slip", cases, |c| {
            format!("{} / {}", f(pick(c).r2_steer, 4), f(pick(c).r2_beta, 4))
        }),
        row("RMS residual δ_s / β [deg]", cases, |c| {
            format!(
                "{} / {}",
                f(pick(c).rms_steer.to_degrees(), 3),
                f(pick(c).rms_beta.to_degrees(), 4)
            )
        }),
        row("offsets δ_s / β [deg]", cases, |c| {
            match (pick(c).steer_offset, pick(c).beta_offset) {
                (Some(a), Some(b)) => format!(
                    "{} / {}",
                    f(a.value.to_degrees(), 3),
                    f(b.value.to_degrees(), 4)
                ),
                _ => "fixed at 0".into(),
            }
        }),
        row("points, dof, s²", cases, |c| {
            let x = &pick(c).fit;
            format!("{}, {}, {}", x.n, x.dof, f(x.s2, 2))
        }),
        row("data range used", cases, |c| {
            let r = &c.cornering.result;
            format!(
                "a_y {}-{} m/s², runs {:?}",
                r.options.ay_min, r.options.ay_max, r.runs_used
            )
        }),
        row("QP vs argmin", cases, |c| {
            format!("{:.1e}", pick(c).qp_argmin_difference)
        }),
    ]
}

fn part2(s: &Part2, doc: &mut Document) -> Result<()> {
    let cases = s.cases;
    let names = s.case_names();
    let mut head = vec!["quantity"];
    head.extend(names.iter().map(|n| n.as_str()));

    // 2a
    let mut s2a = Section::new("2a", "Centre of gravity from the axle loads");
    let wheelbases: Vec<f64> = cases
        .iter()
        .map(|c| c.cornering.vehicle.wheelbase)
        .collect();
    let same_l = wheelbases.windows(2).all(|w| w[0] == w[1]);
    let (text, tex) = if same_l {
        (
            format!(
                "a = l·m_rear/m,   b = l·m_front/m,   l = {} m",
                wheelbases[0]
            ),
            format!(
                r"a = \frac{{l\, m_{{rear}}}}{{m}}, \quad b = \frac{{l\, m_{{front}}}}{{m}}, \quad l = {}\ \text{{m}}",
                wheelbases[0]
            ),
        )
    } else {
        (
            "a = l·m_rear/m,   b = l·m_front/m".into(),
            r"a = \frac{l\, m_{rear}}{m}, \quad b = \frac{l\, m_{front}}{m}".to_string(),
        )
    };
    s2a.eq(text, tex);
    s2a.table(
        "Table 2a.1: CG location of every case",
        &head,
        vec![
            row("front / rear axle mass [kg]", cases, |c| {
                format!(
                    "{} / {}",
                    c.cornering.vehicle.front_axle_mass, c.cornering.vehicle.rear_axle_mass
                )
            }),
            row("mass [kg]", cases, |c| f(c.cornering.result.mass, 1)),
            row("a [m]", cases, |c| f(c.cornering.result.a, 4)),
            row("b [m]", cases, |c| f(c.cornering.result.b, 4)),
        ],
    );
    doc.sections.push(s2a);

    // 2b
    let mut s2b = Section::new("2b", "Corner radius");
    s2b.p("Per run, R = V/r, R = V²/a_y and R = a_y/r² from the run means; the fit uses one average radius (the median of all estimates), because a constant-radius test drives one circle and the per-run estimates carry the sensors' offsets.");
    s2b.table(
        "Table 2b.1: average radius",
        &head,
        vec![
            row("average R [m]", cases, |c| {
                f(c.cornering.result.radius.average, 2)
            }),
            row("per-run spread (std) [m]", cases, |c| {
                f(c.cornering.result.radius.spread, 2)
            }),
            row("range [m]", cases, |c| {
                let r = &c.cornering.result.radius;
                format!("{}-{}", f(r.min, 2), f(r.max, 2))
            }),
        ],
    );
    for c in cases {
        fig(
            &mut s2b,
            plot::cornering::radius(
                &c.cornering.result,
                &format!("Figure 2b.1 ({})", c.cornering.case),
            ),
        )?;
    }
    doc.sections.push(s2b);

    // 2c
    let mut s2c = Section::new(
        "2c",
        "Cornering stiffness from the steady-state circular test",
    );
    s2c.eq(
        "δ_s/i_s = l/R + c_δ + (m/l)(b/C1 − a/C2)·a_y",
        r"\frac{\delta_s}{i_s} = \frac{l}{R} + c_\delta + \frac{m}{l}\left(\frac{b}{C_1} - \frac{a}{C_2}\right) a_y",
    );
    s2c.eq(
        "β = b/R + c_β − (m·a/(l·C2))·a_y",
        r"\beta = \frac{b}{R} + c_\beta - \frac{m\,a}{l\,C_2}\, a_y",
    );
    let o = &s.options.cornering;
    s2c.p(format!("Fitted over the runs with {} ≤ |a_y| ≤ {} m/s² (run means, weighted by each channel's noise level estimated from the data), as a bounded QP in 1/C1, 1/C2 (clarabel) and by argmin in C1, C2; their agreement is listed. Free intercepts c_δ, c_β (default, ISO 4138 gradient method) absorb sensor offsets; the exercise's fixed intercepts (c = 0) are listed beside them.", o.ay_min, o.ay_max));
    s2c.table(
        "Table 2c.1: goodness of fit, free intercepts (default)",
        &head,
        gof_rows(cases, |c| &c.cornering.result.free),
    );
    s2c.table(
        "Table 2c.2: goodness of fit, fixed intercepts (exercise)",
        &head,
        gof_rows(cases, |c| &c.cornering.result.fixed),
    );
    for c in cases {
        let cs = &c.cornering;
        let is = cs.vehicle.steering_ratio;
        let n = &cs.case;
        fig(
            &mut s2c,
            plot::cornering::steady_state(
                &cs.result,
                &cs.data,
                is,
                false,
                &format!("Figure 2c.1 ({n})"),
            ),
        )?;
        fig(
            &mut s2c,
            plot::cornering::steady_state(
                &cs.result,
                &cs.data,
                is,
                true,
                &format!("Figure 2c.2 ({n})"),
            ),
        )?;
        fig(
            &mut s2c,
            plot::cornering::residuals(&cs.result, is, &format!("Figure 2c.3 ({n})")),
        )?;
        let fch = cs.chosen();
        let dep = match &cs.departure {
            Some(d) => format!(
                "Inside the fitted range the steering-wheel residuals stay within {} deg; beyond it the measured steering departs from the linear model by up to {} deg at |a_y| = {} m/s² ({} than the model: {}).",
                f(d.inside_max_deg, 2),
                f(d.residual_deg, 2),
                f(d.ay, 2),
                if d.residual_deg > 0.0 { "more steering" } else { "less steering" },
                if d.residual_deg > 0.0 { "the understeer grows towards the limit, as the tyres' load sensitivity and saturation let the front axle lose stiffness first" } else { "the car becomes less understeering towards the limit, the rear axle losing stiffness first" }
            ),
            None => format!(
                "No run lies beyond the fitted range (highest |a_y| {} m/s²): the data say nothing about the non-linear range.",
                f(cs.result.runs.iter().map(|m| m.ay.abs()).fold(0.0, f64::max), 2)
            ),
        };
        s2c.p(format!(
            "{n}: C1 = {} kN/rad, C2 = {} kN/rad. {dep}",
            f(fch.c1.value / 1e3, 1),
            f(fch.c2.value / 1e3, 1)
        ));
        for w in &cs.warnings {
            s2c.p(format!("Warning ({n}): {w}."));
        }
    }
    doc.sections.push(s2c);

    // 2d
    let mut s2d = Section::new("2d", "Understeer gradient");
    s2d.eq(
        "η = (m/l)·(b/C1 − a/C2)   [rad per m/s², front wheel];   v_ch = √(l/η) (understeer),   v_crit = √(−l/η) (oversteer)",
        r"\eta = \frac{m}{l}\left(\frac{b}{C_1} - \frac{a}{C_2}\right), \quad v_{ch} = \sqrt{l/\eta}\ (\eta > 0), \quad v_{crit} = \sqrt{-l/\eta}\ (\eta < 0)",
    );
    let tol = cases
        .first()
        .map(|c| c.cornering.neutral_tolerance_deg_per_g)
        .unwrap_or(0.0);
    s2d.table(
        &format!("Table 2d.1: understeer gradient (neutral within ±{tol} deg/g)"),
        &head,
        vec![
            row("η [deg/g], 95%", cases, |c| {
                iv(&c.cornering.chosen().understeer_gradient_deg_per_g, 3)
            }),
            row("η [rad/(m/s²)]", cases, |c| {
                format!("{:.3e}", c.cornering.chosen().understeer_gradient.value)
            }),
            row("verdict", cases, |c| c.cornering.verdict.word().to_string()),
            row(
                "characteristic / critical speed [km/h]",
                cases,
                |c| match c.cornering.special_speed {
                    SpecialSpeed::Characteristic { kmh } => format!("characteristic {}", f(kmh, 0)),
                    SpecialSpeed::Critical { kmh } => format!("critical {}", f(kmh, 0)),
                    SpecialSpeed::None => "-".into(),
                },
            ),
        ],
    );
    let verdicts: Vec<String> = cases
        .iter()
        .map(|c| {
            let e = c.cornering.chosen().understeer_gradient_deg_per_g;
            let why = match c.cornering.verdict {
                Steer::Understeer => format!("η = {} deg/g > +{tol}", f(e.value, 3)),
                Steer::Oversteer => format!("η = {} deg/g < −{tol}", f(e.value, 3)),
                Steer::Neutral => format!("|η| = {} deg/g ≤ {tol}", f(e.value.abs(), 3)),
            };
            let unsure = if e.ci95[0] < -tol && e.ci95[1] > tol {
                " (its interval spans both understeer and oversteer)"
            } else {
                ""
            };
            format!(
                "{} is {} ({why}){unsure}",
                c.cornering.case,
                match c.cornering.verdict {
                    Steer::Understeer => "understeered",
                    Steer::Oversteer => "oversteered",
                    Steer::Neutral => "neutral",
                }
            )
        })
        .collect();
    let all_same = cases
        .windows(2)
        .all(|w| w[0].cornering.verdict == w[1].cornering.verdict);
    let lead = if all_same && cases.len() > 1 {
        format!(
            "Every case is {}: ",
            match cases[0].cornering.verdict {
                Steer::Understeer => "understeered",
                Steer::Oversteer => "oversteered",
                Steer::Neutral => "neutral",
            }
        )
    } else {
        String::new()
    };
    s2d.p(format!("{lead}{}.", and_list(&verdicts)));
    for ch in s.case_changes {
        let dir = if ch.cg_shift_rearwards_m >= 0.0 {
            "rearwards"
        } else {
            "forwards"
        };
        let load = |x: f64| {
            if x >= 0.0 {
                format!("rises by {}%", f(x, 0))
            } else {
                format!("falls by {}%", f(-x, 0))
            }
        };
        let closer = match &ch.closer_to_neutral {
            Some(n) => format!(
                "{n} is closer to neutral (the change's 95% interval is ±{} deg/g)",
                f(ch.eta_change_half_width_deg_per_g, 3)
            ),
            None => format!(
                "the two are equally close to neutral within the change's 95% interval of ±{} deg/g",
                f(ch.eta_change_half_width_deg_per_g, 3)
            ),
        };
        s2d.p(format!(
            "From {} to {} the CG moves {} m {dir}, the rear axle load {} and the front axle load {}: C1 changes by {:+.0}%, C2 by {:+.0}% (load-dependent cornering stiffness), and the understeer gradient by {:+.3} deg/g — {closer}.",
            ch.from,
            ch.to,
            f(ch.cg_shift_rearwards_m.abs(), 3),
            load(ch.rear_axle_load_change_percent),
            load(ch.front_axle_load_change_percent),
            ch.c1_change_percent,
            ch.c2_change_percent,
            ch.eta_change_deg_per_g
        ));
    }
    doc.sections.push(s2d);

    // 2e
    let mut s2e = Section::new("2e", "Yaw-velocity gain");
    s2e.eq(
        "r/δ_s = u / (i_s·(l + η·u²))",
        r"\frac{r}{\delta_s} = \frac{u}{i_s\,(l + \eta u^2)}",
    );
    let refs: Vec<_> = cases.iter().map(|c| &c.cornering.result).collect();
    if let Some(c0) = cases.first() {
        fig(
            &mut s2e,
            plot::cornering::yaw_gain(
                &refs,
                c0.cornering.vehicle.steering_ratio,
                "fig_2e_yaw_gain_cases",
                "Figure 2e.1",
            ),
        )?;
    }
    let gains: Vec<String> = cases
        .iter()
        .map(|c| {
            let cs = &c.cornering;
            let tail = match cs.special_speed {
                SpecialSpeed::Characteristic { kmh } => format!(
                    "the gain rises less than linearly with speed and peaks at the characteristic speed {} km/h",
                    f(kmh, 0)
                ),
                SpecialSpeed::Critical { kmh } => format!(
                    "the gain rises faster than linearly and grows without bound towards the critical speed {} km/h",
                    f(kmh, 0)
                ),
                SpecialSpeed::None => "the gain rises linearly with speed".into(),
            };
            format!(
                "{}: r/δ_s = {} 1/s at 50 km/h and {} 1/s at 100 km/h; {tail}",
                cs.case,
                f(cs.yaw_gain_50_100[0], 4),
                f(cs.yaw_gain_50_100[1], 4)
            )
        })
        .collect();
    s2e.p(format!(
        "Measured points: r/δ_s of each run's means against its speed; the model curves use the fitted C1, C2. {}.",
        gains.join("; ")
    ));
    doc.sections.push(s2e);

    part2_dynamics(s, doc, &head)?;
    part2_manoeuvres(s, doc)?;
    part2_nonlinear(s, doc, &head)?;
    part2_timedomain(s, doc);
    if s.provenance.synthetic {
        truth_section(s, doc);
    }
    Ok(())
}

fn part2_dynamics(s: &Part2, doc: &mut Document, head: &[&str]) -> Result<()> {
    let cases = s.cases;
    let fo = &s.options.frf;
    let mut s2f = Section::new("2f", "Transfer functions and yaw inertia");
    s2f.p(format!("H1 estimates of δ_s → a_y and δ_s → r from the random-steer test (Hann window {} samples, {}% overlap), fitted over the band where both coherences are at least {} within {}-{} Hz, each complex residual weighted by the H1 random error |H|·√((1−γ²)/(2 n_d γ²)). The rule of thumb Izz = m·a·b starts the fit.",
        fo.window, f(100.0 * fo.overlap, 0), fo.band.coherence, fo.band.f_min, fo.band.f_max));
    let metric = |m: &crate::ident::frf::FrfMetrics| {
        format!(
            "{} dB {}° / {} dB {}°",
            f(m.mag_err_db_ay, 2),
            f(m.phase_err_deg_ay, 1),
            f(m.mag_err_db_r, 2),
            f(m.phase_err_deg_r, 1)
        )
    };
    if let Some(c) = cases.first() {
        s2f.p(format!(
            "Intervals: {}. The noise-only interval assumes the weights are right; the jackknife sees what they miss; C1 and C2 come from item 2c with their own uncertainty.",
            c.frf.interval_method
        ));
    }
    s2f.table(
        "Table 2f.1: yaw inertia",
        head,
        vec![
            row("speed [km/h]", cases, |c| f(c.frf.speed_ms * 3.6, 2)),
            row("Izz rule of thumb m·a·b [kg m²]", cases, |c| {
                f(c.frf.result.izz_rule_of_thumb, 0)
            }),
            row("Izz fitted, default 95% [kg m²]", cases, |c| {
                iv(&c.frf.izz(), 0)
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
            row("reduced χ², runs test p (2-state)", cases, |c| {
                format!(
                    "{}, {:.1e}",
                    f(c.frf.result.reduced_chi2[0], 2),
                    c.frf.result.runs_test_p[0]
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
    let mut s2h = Section::new("2h", "Tyre relaxation fitted");
    s2h.table(
        "Table 2h.1: relaxation fit",
        head,
        vec![
            row("k, default 95% [N/m]", cases, |c| {
                let k = c.frf.k();
                format!("{:.3e} [{:.3e}, {:.3e}]", k.value, k.ci95[0], k.ci95[1])
            }),
            row("k noise-only 95% [N/m]", cases, |c| {
                let k = c.frf.k_u.noise;
                format!("[{:.3e}, {:.3e}]", k.ci95[0], k.ci95[1])
            }),
            row("Izz with relaxation, default 95% [kg m²]", cases, |c| {
                iv(&c.frf.izz_relaxed(), 0)
            }),
            row("Izz with relaxation, noise-only 95%", cases, |c| {
                ci(c.frf.izz_relaxed_u.noise.ci95, 0)
            }),
            row("default intervals from", cases, |c| {
                c.frf.k_u.default_kind.clone()
            }),
            row("reduced χ², runs test p (relaxation)", cases, |c| {
                format!(
                    "{}, {:.1e}",
                    f(c.frf.result.reduced_chi2[1], 2),
                    c.frf.result.runs_test_p[1]
                )
            }),
            row("adequacy", cases, |c| {
                let r = &c.frf.result;
                if r.remainder {
                    "tyre relaxation, structured remainder".into()
                } else if r.relaxation_supported {
                    "tyre relaxation".into()
                } else if r.not_relaxation {
                    "not tyre relaxation".into()
                } else {
                    "no measurable lag".into()
                }
            }),
            row("σ1 / σ2 [m]", cases, |c| {
                format!(
                    "{} / {}",
                    f(c.frf.sigma1.value, 3),
                    f(c.frf.sigma2.value, 3)
                )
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
                    "{}, {:.2e}",
                    f(c.frf.result.f_statistic, 1),
                    c.frf.result.f_test_p
                )
            }),
        ],
    );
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
            for r in mm.iter() {
                t.push_str(&format!(
                    "  [{}]\n",
                    r.iter()
                        .map(|v| format!("{v:>12.4e}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                ));
            }
        }
        s2g.pre(t.trim_end());
        for w in &c.frf.warnings {
            s2h.p(format!("Warning ({}): {w}.", c.frf.case));
        }
    }
    let per: Vec<String> = cases
        .iter()
        .map(|c| {
            let r = &c.frf.result;
            let verdict = if c.frf.relaxation_improves && r.remainder {
                "relaxation makes the model more accurate, and a structured remainder is left"
            } else if c.frf.relaxation_improves {
                "relaxation makes the model more accurate"
            } else if r.not_relaxation {
                "the fit improves, but the lag in these data is not tyre relaxation, so its k and σ are not the tyres'"
            } else if !r.relaxation_supported {
                "the data do not support a tyre lag"
            } else {
                "relaxation does not lower the weighted residual"
            };
            format!(
                "{}: {verdict} — the weighted residual goes from {} to {} ({:+.0}%), the a_y phase error from {}° to {}°, F-test p = {:.1e}",
                c.frf.case,
                f(r.yaw_metrics.weighted_ssr, 0),
                f(r.relax_metrics.weighted_ssr, 0),
                c.frf.relaxation_ssr_change_percent,
                f(r.yaw_metrics.phase_err_deg_ay, 1),
                f(r.relax_metrics.phase_err_deg_ay, 1),
                r.f_test_p
            )
        })
        .collect();
    let n_better = cases.iter().filter(|c| c.frf.relaxation_improves).count();
    let n_fit_only = cases
        .iter()
        .filter(|c| !c.frf.relaxation_improves && c.frf.result.not_relaxation)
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
    s2h.p(format!(
        "Has the model become more accurate? {lead} {}.",
        per.join("; ")
    ));
    doc.sections.extend([s2f, s2g, s2h]);

    // 2i
    let e = &s.eigen;
    let mut s2i = Section::new("2i", "Eigenvalues against speed");
    let mut rows = Vec::new();
    for r in &e.rows {
        for (j, m) in r.modes.iter().enumerate() {
            rows.push(vec![
                if j == 0 {
                    r.case.clone()
                } else {
                    String::new()
                },
                if j > 0 {
                    String::new()
                } else if r.relaxation {
                    "relaxation".into()
                } else {
                    "no relaxation".into()
                },
                if j == 0 {
                    f(r.speed_kmh, 0)
                } else {
                    String::new()
                },
                if m.oscillatory {
                    format!("{} ± {}i", f(m.re, 3), f(m.im, 3))
                } else {
                    f(m.re, 3)
                },
                f(m.natural_frequency_hz, 3),
                f(m.damping_ratio, 3),
            ]);
        }
    }
    s2i.table(
        "Table 2i.1: eigenvalues, natural frequencies and damping ratios",
        &[
            "case",
            "model",
            "speed [km/h]",
            "eigenvalue [1/s]",
            "f_n [Hz]",
            "ζ [-]",
        ],
        rows,
    );
    fig(&mut s2i, plot::frf::eigen_figure(e))?;
    let (lo, hi) = (
        e.speeds_kmh.iter().cloned().fold(f64::INFINITY, f64::min),
        e.speeds_kmh.iter().cloned().fold(0.0, f64::max),
    );
    let mut trends = Vec::new();
    for c in cases {
        for relax in [false, true] {
            let at = |v: f64| {
                e.rows
                    .iter()
                    .find(|r| r.case == c.frf.case && r.relaxation == relax && r.speed_kmh == v)
                    .and_then(row_yaw_mode)
            };
            if let (Some(a), Some(b)) = (at(lo), at(hi)) {
                trends.push(format!(
                    "{}, {}: f_n {} → {} Hz and ζ {} → {}",
                    c.frf.case,
                    if relax { "relaxation" } else { "no relaxation" },
                    f(a.natural_frequency_hz, 3),
                    f(b.natural_frequency_hz, 3),
                    f(a.damping_ratio, 3),
                    f(b.damping_ratio, 3)
                ));
            }
        }
    }
    let (s0, s1, _) = e.sweep_kmh;
    let crit: Vec<String> = e
        .curves
        .iter()
        .filter_map(|c| {
            c.critical_kmh.map(|v| {
                format!(
                    "{} ({}) from about {} km/h",
                    c.case,
                    if c.relaxation {
                        "relaxation"
                    } else {
                        "no relaxation"
                    },
                    f(v, 0)
                )
            })
        })
        .collect();
    let crit_text = if crit.is_empty() {
        format!("No mode becomes unstable between {s0:.0} and {s1:.0} km/h: no critical speed in the swept range.")
    } else {
        format!("Unstable within {s0:.0}-{s1:.0} km/h: {}.", and_list(&crit))
    };
    s2i.p(format!(
        "The yaw/side-slip mode (the slowest mode) from {} to {} km/h: {}. {crit_text} The tyre-lag modes of the relaxation model are the fast ones in the table.",
        f(lo, 0),
        f(hi, 0),
        trends.join("; ")
    ));
    doc.sections.push(s2i);
    Ok(())
}

fn fit_pair(m: &crate::study::manoeuvres::ModelMetrics) -> String {
    format!("{} / {}", f(m.ay.fit_percent, 1), f(m.r.fit_percent, 1))
}

/// Rounds to `p` decimals, so that a comparison agrees with the numbers it prints.
fn round(x: f64, p: i32) -> f64 {
    let k = 10f64.powi(p);
    (x * k).round() / k
}

fn relax_sentence(m: &ManoeuvreStudy) -> String {
    let e = &m.relaxation_effect;
    let change = |name: &str, from: f64, to: f64| {
        let (a, b) = (round(from, 1), round(to, 1));
        let d = b - a;
        let text = if d > 0.0 {
            format!(
                "raises the {name} fit from {}% to {}%",
                f(from, 1),
                f(to, 1)
            )
        } else if d < 0.0 {
            format!(
                "lowers the {name} fit from {}% to {}%",
                f(from, 1),
                f(to, 1)
            )
        } else {
            format!("leaves the {name} fit at {}%", f(from, 1))
        };
        (text, d)
    };
    let (ta, da) = change("a_y", m.rigid.ay.fit_percent, m.relaxed.ay.fit_percent);
    let (tr, dr) = change("r", m.rigid.r.fit_percent, m.relaxed.r.fit_percent);
    let mut parts = vec![ta, tr];
    for (name, err) in [
        ("a_y", e.ay_response_time_error_s),
        ("r", e.r_response_time_error_s),
    ] {
        if let Some([a, b]) = err {
            let (x, y) = (round(a, 3), round(b, 3));
            parts.push(if y < x {
                format!(
                    "moves the {name} response time closer to the measured one (error {} s → {} s)",
                    f(a, 3),
                    f(b, 3)
                )
            } else if y > x {
                format!(
                    "moves the {name} response time away from the measured one (error {} s → {} s)",
                    f(a, 3),
                    f(b, 3)
                )
            } else {
                format!("leaves the {name} response-time error at {} s", f(a, 3))
            });
        }
    }
    let verdict = if da > 0.0 && dr > 0.0 {
        "improves the prediction"
    } else if da <= 0.0 && dr <= 0.0 {
        if da == 0.0 && dr == 0.0 {
            "changes the prediction by less than 0.1 points"
        } else {
            "does not improve the prediction"
        }
    } else {
        "improves one output and not the other"
    };
    format!(
        "{}: relaxation {verdict} — it {}.",
        m.case,
        and_list(&parts)
    )
}

fn part2_manoeuvres(s: &Part2, doc: &mut Document) -> Result<()> {
    let cases = s.cases;
    let mut s2j = Section::new("2j", "J-turn");
    let mut s2k = Section::new("2k", "Double lane change");
    let mt = |m: &ManoeuvreStudy| {
        let mut rows = vec![
            vec![
                "no relaxation".to_string(),
                f(m.rigid.ay.rms_error, 4),
                f(m.rigid.ay.fit_percent, 1),
                f(m.rigid.r.rms_error, 4),
                f(m.rigid.r.fit_percent, 1),
            ],
            vec![
                "relaxation".to_string(),
                f(m.relaxed.ay.rms_error, 4),
                f(m.relaxed.ay.fit_percent, 1),
                f(m.relaxed.r.rms_error, 4),
                f(m.relaxed.r.fit_percent, 1),
            ],
        ];
        rows.iter_mut().for_each(|r| r.insert(0, m.case.clone()));
        rows
    };
    let head = [
        "case",
        "model",
        "RMS error a_y [m/s²]",
        "fit a_y [%]",
        "RMS error r [rad/s]",
        "fit r [%]",
    ];
    s2j.table(
        "Table 2j.1: J-turn, models against measurement",
        &head,
        cases.iter().flat_map(|c| mt(&c.jturn)).collect(),
    );
    let mut rt_rows = Vec::new();
    for c in cases {
        for r in &c.jturn.response_times {
            let t = |x: Option<f64>| x.map_or("-".to_string(), |v| f(v, 3));
            rt_rows.push(vec![
                c.jturn.case.clone(),
                r.source.clone(),
                t(r.ay.response_time),
                t(r.ay.peak_response_time),
                t(r.r.response_time),
                t(r.r.peak_response_time),
            ]);
        }
    }
    s2j.table(
        "Table 2j.2: ISO 7401 response times [s]",
        &[
            "case",
            "record",
            "a_y response",
            "a_y peak",
            "r response",
            "r peak",
        ],
        rt_rows,
    );
    for c in cases {
        fig(&mut s2j, plot::sim::manoeuvre(&c.jturn))?;
    }
    s2j.p(format!(
        "The measured steering drives both models at {}; each record is first zeroed on its straight lead-in, since the models start at rest and a sensor zero would otherwise count as model error: {}. {}",
        cases
            .first()
            .map(|c| c.jturn.speed.clone())
            .unwrap_or_default(),
        cases
            .iter()
            .map(|c| format!(
                "{} {}",
                c.jturn.case,
                crate::study::zeroing::describe(c.jturn.zeros.as_ref())
            ))
            .collect::<Vec<_>>()
            .join("; "),
        cases
            .iter()
            .map(|c| relax_sentence(&c.jturn))
            .collect::<Vec<_>>()
            .join(" ")
    ));
    doc.sections.push(s2j);

    s2k.table(
        "Table 2k.1: lane change, models against measurement",
        &head,
        cases.iter().flat_map(|c| mt(&c.lane_change)).collect(),
    );
    for c in cases {
        fig(&mut s2k, plot::sim::manoeuvre(&c.lane_change))?;
    }
    s2k.p(cases
        .iter()
        .map(|c| {
            format!(
                "{} (at the {}, which ranges {}-{} km/h; the record {})",
                relax_sentence(&c.lane_change).trim_end_matches('.'),
                c.lane_change.speed,
                f(c.lane_change.speed_min * 3.6, 1),
                f(c.lane_change.speed_max * 3.6, 1),
                crate::study::zeroing::describe(c.lane_change.zeros.as_ref())
            )
        })
        .collect::<Vec<_>>()
        .join(". ")
        + ".");
    s2k.table(
        "Table 2k.2: J-turn against lane change, fit % a_y / r, and the numbers that can explain a difference",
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
        cases
            .iter()
            .map(|c| {
                let k = &c.comparison;
                vec![
                    c.cornering.case.clone(),
                    fit_pair(&c.jturn.rigid),
                    fit_pair(&c.jturn.relaxed),
                    fit_pair(&c.lane_change.rigid),
                    fit_pair(&c.lane_change.relaxed),
                    format!("{} / {}", f(k.peak_ay[0], 2), f(k.peak_ay[1], 2)),
                    format!(
                        "{} / {}",
                        f(k.speed_variation_percent[0], 1),
                        f(k.speed_variation_percent[1], 1)
                    ),
                    format!("{} / {}", f(k.steer_f90_hz[0], 2), f(k.steer_f90_hz[1], 2)),
                ]
            })
            .collect(),
    );
    for c in cases {
        let k = &c.comparison;
        let verdict = match k.lane_worse_count {
            4 => "the lane change is predicted less accurately than the J-turn for both models and both outputs".to_string(),
            0 => "the lane change is predicted at least as accurately as the J-turn for both models and both outputs".to_string(),
            n => format!("the lane change is predicted less accurately than the J-turn in {n} of the 4 model/output pairs"),
        };
        let mut reasons = Vec::new();
        if k.peak_ay[1] > k.linear_range {
            reasons.push(format!(
                "its peak |a_y| of {} m/s² lies beyond the {} m/s² linear range where C1 and C2 were fitted (the J-turn peaks at {} m/s²), so the tyres work where their force no longer grows linearly",
                f(k.peak_ay[1], 2),
                k.linear_range,
                f(k.peak_ay[0], 2)
            ));
        } else {
            reasons.push(format!(
                "its peak |a_y| of {} m/s² stays inside the {} m/s² linear range, so non-linearity explains little",
                f(k.peak_ay[1], 2),
                k.linear_range
            ));
        }
        reasons.push(format!(
            "its speed varies by {}% (the J-turn's by {}%) while the model runs at one speed",
            f(k.speed_variation_percent[1], 1),
            f(k.speed_variation_percent[0], 1)
        ));
        reasons.push(format!(
            "90% of its steering power lies below {} Hz against {} Hz for the J-turn{}",
            f(k.steer_f90_hz[1], 2),
            f(k.steer_f90_hz[0], 2),
            if k.steer_f90_hz[1] > k.steer_f90_hz[0] {
                ", so its input reaches the frequencies where the single-track model's phase errors matter"
            } else {
                ""
            }
        ));
        // With no deficit to explain, the same numbers are what could have made it harder.
        let lead = if k.lane_worse_count == 0 {
            "The numbers that could have made it harder: "
        } else {
            ""
        };
        s2k.p(format!("{}: {verdict}. {lead}{}.", c.cornering.case, {
            let mut r = and_list(&reasons);
            if lead.is_empty() {
                if let Some(first) = r.get(..1) {
                    r = first.to_uppercase() + &r[1..];
                }
            }
            r
        }));
    }
    doc.sections.push(s2k);
    Ok(())
}

fn part2_nonlinear(s: &Part2, doc: &mut Document, head: &[&str]) -> Result<()> {
    let cases = s.cases;
    let mut sec = Section::new(
        "2l",
        "Beyond the exercise: axle characteristics and a nonlinear single-track model",
    );
    sec.p("Each steady-state run gives the axle forces Fy1 = m a_y b/l, Fy2 = m a_y a/l and the axle slip angles α1 = δ − β − a r/u, α2 = −β + b r/u at its own a_y, up to the last run (sensor offsets of 2c removed). Each axle's Fy(α) is fitted with a Magic-Formula curve (B, C, D, E), with the brush model of part 3 as an axle of two tyres (c_p, μ) and with a straight line, each with a free force offset, by argmin; Akaike's criterion AIC = n ln(SSR/n) + 2k chooses. The tangent at α = 0 is the small-signal cornering stiffness. Items 2f-2k use the linear-range (secant) C1, C2 of 2c, as the exercise asks; the small-signal values are what a linear model valid at small inputs would use.");
    sec.eq(
        "Fy = D sin(C atan(Bα − E(Bα − atan Bα))),   C_α = B·C·D",
        r"F_y = D \sin\left(C \arctan\left(B\alpha - E\,(B\alpha - \arctan B\alpha)\right)\right), \quad C_\alpha = B C D",
    );
    let axle_row = |label: &str, i: usize| {
        row(label, cases, move |c| {
            let a = &c.axle.axles[i];
            format!(
                "{} (AIC {} vs {}), R² {}",
                match a.chosen {
                    crate::ident::axle::CurveKind::MagicFormula => "Magic Formula",
                    crate::ident::axle::CurveKind::Brush => "brush axle",
                    crate::ident::axle::CurveKind::Linear => "straight line",
                },
                f(a.best().aic, 1),
                f(
                    a.aic(if a.chosen == crate::ident::axle::CurveKind::MagicFormula {
                        crate::ident::axle::CurveKind::Brush
                    } else {
                        crate::ident::axle::CurveKind::MagicFormula
                    }),
                    1
                ),
                f(a.best().r2, 5)
            )
        })
    };
    sec.table(
        "Table 2l.1: axle characteristics and small-signal stiffness",
        head,
        vec![
            axle_row("front axle: chosen (AIC chosen vs other), R²", 0),
            axle_row("rear axle: chosen (AIC chosen vs other), R²", 1),
            row("small-signal C1, 95% [N/rad]", cases, |c| {
                iv(&c.axle.small_signal[0], 0)
            }),
            row("small-signal C2, 95% [N/rad]", cases, |c| {
                iv(&c.axle.small_signal[1], 0)
            }),
            row("secant C1 / C2 of 2c [N/rad]", cases, |c| {
                format!(
                    "{} / {}",
                    f(c.axle.secant[0].value, 0),
                    f(c.axle.secant[1].value, 0)
                )
            }),
            row("tangent against secant C1 / C2 [%]", cases, |c| {
                format!(
                    "{:+.1} / {:+.1}",
                    c.axle.tangent_vs_secant_percent[0], c.axle.tangent_vs_secant_percent[1]
                )
            }),
            row("saturation visible front / rear", cases, |c| {
                let y = |b: bool| if b { "yes" } else { "no" };
                format!(
                    "{} / {}",
                    y(c.axle.axles[0].saturation_visible),
                    y(c.axle.axles[1].saturation_visible)
                )
            }),
        ],
    );
    for c in cases {
        fig(&mut sec, plot::cornering::handling_diagram(&c.axle))?;
        fig(&mut sec, plot::cornering::axle_curves(&c.axle))?;
        for w in &c.axle.warnings {
            sec.p(format!("Warning ({}): {w}.", c.axle.case));
        }
    }
    sec.table(
        "Table 2l.2: fit % a_y / r of the linear relaxation model and of the nonlinear model (with relaxation) at constant and at measured speed",
        &["case", "manoeuvre", "linear", "nonlinear, constant speed", "nonlinear, measured speed"],
        cases
            .iter()
            .flat_map(|c| {
                [("J-turn", &c.jturn_nonlinear), ("lane change", &c.lane_nonlinear)].map(|(n, r)| {
                    vec![
                        c.cornering.case.clone(),
                        n.to_string(),
                        format!("{} / {}", f(r.ay_fit[0], 1), f(r.r_fit[0], 1)),
                        format!("{} / {}", f(r.ay_fit[1], 1), f(r.r_fit[1], 1)),
                        format!("{} / {}", f(r.ay_fit[2], 1), f(r.r_fit[2], 1)),
                    ]
                })
            })
            .collect(),
    );
    let parts: Vec<String> = cases
        .iter()
        .map(|c| {
            let g = &c.lane_gap;
            let (gap, nonlin, speed, left) = (
                g.linear_gap,
                g.from_nonlinearity,
                g.from_speed_variation,
                g.remaining_gap,
            );
            format!(
                "{}: the linear model's a_y fit is {} points {} in the lane change than in the J-turn; the non-linear characteristics change the lane change's fit by {:+.1} points and following the measured speed by {:+.1} more, {}",
                c.cornering.case,
                f(gap.abs(), 1),
                if gap >= 0.0 { "lower" } else { "higher" },
                nonlin,
                speed,
                if left >= 0.0 {
                    format!("leaving the nonlinear model's lane change {} points below its J-turn", f(left, 1))
                } else {
                    format!("after which the nonlinear model fits the lane change {} points better than its J-turn", f(-left, 1))
                }
            )
        })
        .collect();
    sec.p(format!("{}.", parts.join("; ")));
    doc.sections.push(sec);
    Ok(())
}

fn part2_timedomain(s: &Part2, doc: &mut Document) {
    let mut sec = Section::new(
        "2m",
        "Beyond the exercise: time-domain grey-box fits and cross-validation",
    );
    sec.p(format!("Izz and k of the relaxation model fitted by output error to the measured a_y and r of each test (argmin; both outputs normalised by their standard deviation; at most {} samples), with C1, C2 of 2c. The sensors are zeroed on the straight lead-in where a record has one, else constant output offsets are fitted with Izz and k; input and outputs are prefiltered alike at {} Hz (the same causal Butterworth on both sides), which removes the steering-sensor noise that would otherwise bias an output-error fit. The residuals of a time history are correlated from sample to sample, so the 95% intervals are the Newey–West sandwich with the bandwidth of the residuals' decorrelation, plus what the uncertainty of C1, C2 adds.", crate::study::timedomain::MAX_SAMPLES, crate::study::timedomain::PREFILTER_HZ));
    let mut rows = Vec::new();
    let iv = |u: &crate::ident::Uncertain, sci: bool| {
        let d = &u.default;
        if sci {
            format!("{:.3e} [{:.3e}, {:.3e}]", d.value, d.ci95[0], d.ci95[1])
        } else {
            format!(
                "{} [{}, {}]",
                f(d.value, 0),
                f(d.ci95[0], 0),
                f(d.ci95[1], 0)
            )
        }
    };
    for c in s.cases {
        for fit in &c.timedomain.fits {
            rows.push(vec![
                c.cornering.case.clone(),
                fit.test.clone(),
                iv(&fit.izz.uncertain, false),
                iv(&fit.k.uncertain, true),
                match fit.zeroed_on_lead_in {
                    Some(t) => format!("zeroed on {} s lead-in", f(t, 2)),
                    None => "fitted".into(),
                },
                format!("{}", fit.sandwich_lag),
            ]);
        }
    }
    sec.table(
        "Table 2m.1: Izz and k from each test's time histories, with 95% intervals",
        &[
            "case",
            "test",
            "Izz [kg m²]",
            "k [N/m]",
            "sensor offsets",
            "sandwich bandwidth [samples]",
        ],
        rows,
    );
    // Which test determines which parameter: the narrowest relative interval of each.
    for c in s.cases {
        let mut parts = Vec::new();
        type Pick = fn(&crate::study::timedomain::TimeDomainFit) -> f64;
        let picks: [(Pick, &str); 2] = [
            (|fit| fit.izz.half_width_percent, "Izz"),
            (|fit| fit.k.half_width_percent, "k"),
        ];
        for (pick, name) in picks {
            let by: Vec<(&str, f64)> = c
                .timedomain
                .fits
                .iter()
                .map(|fit| (fit.test.as_str(), pick(fit)))
                .filter(|(_, r)| r.is_finite())
                .collect();
            let best = by.iter().min_by(|a, b| a.1.total_cmp(&b.1));
            let worst = by.iter().max_by(|a, b| a.1.total_cmp(&b.1));
            if let (Some(b), Some(w)) = (best, worst) {
                parts.push(format!(
                    "{name} is determined best by the {} (±{}%) and worst by the {} (±{}%)",
                    b.0,
                    f(b.1, 1),
                    w.0,
                    f(w.1, 1)
                ));
            }
        }
        if !parts.is_empty() {
            sec.p(format!("{}: {}.", c.cornering.case, parts.join("; ")));
        }
    }
    let mut rows = Vec::new();
    for c in s.cases {
        for p in &c.timedomain.cross_validation {
            rows.push(vec![
                c.cornering.case.clone(),
                p.parameters_from.clone(),
                p.test.clone(),
                format!("{} / {}", f(p.fit_percent[0], 1), f(p.fit_percent[1], 1)),
            ]);
        }
    }
    sec.table(
        "Table 2m.2: cross-validation, fit % a_y / r of every parameter set on every test",
        &["case", "parameters from", "test predicted", "fit % a_y / r"],
        rows,
    );
    // Which test's parameters predict the other tests best, from the numbers.
    for c in s.cases {
        let cv = &c.timedomain.cross_validation;
        let sources: Vec<&String> = {
            let mut v: Vec<&String> = cv.iter().map(|p| &p.parameters_from).collect();
            v.dedup();
            v
        };
        let score = |src: &String| {
            let others: Vec<f64> = cv
                .iter()
                .filter(|p| &p.parameters_from == src && !src.starts_with(&p.test))
                .map(|p| 0.5 * (p.fit_percent[0] + p.fit_percent[1]))
                .collect();
            others.iter().sum::<f64>() / others.len().max(1) as f64
        };
        let best = sources.iter().max_by(|a, b| score(a).total_cmp(&score(b)));
        let worst = sources.iter().min_by(|a, b| score(a).total_cmp(&score(b)));
        if let (Some(best), Some(worst)) = (best, worst) {
            sec.p(format!(
                "{}: on the tests they were not fitted to, the parameters from {} predict best and those from {} worst.",
                c.cornering.case, best, worst
            ));
        }
    }
    doc.sections.push(sec);
}

fn truth_section(s: &Part2, doc: &mut Document) {
    let mut t = Section::new(
        "2+",
        "Beyond the exercise: identified values against the truth of the synthetic data",
    );
    let mut rows = Vec::new();
    for c in s.cases {
        let Some(tr) = s.provenance.truth.get(&c.cornering.case) else {
            continue;
        };
        let ch = c.cornering.chosen();
        let dev = |x: f64, t: f64| format!("{:+.1}%", 100.0 * (x / t - 1.0));
        let inside = |v: &Interval, t: f64| {
            if v.ci95[0] <= t && t <= v.ci95[1] {
                "yes"
            } else {
                "no"
            }
        };
        for (name, v, truth) in [
            ("C1 [N/rad]", ch.c1, tr.c1),
            ("C2 [N/rad]", ch.c2, tr.c2),
            (
                "Izz (relaxation model) [kg m²]",
                c.frf.izz_relaxed(),
                tr.izz,
            ),
            ("k [N/m]", c.frf.k(), tr.k),
        ] {
            rows.push(vec![
                c.cornering.case.clone(),
                name.to_string(),
                format!("{:.4e}", v.value),
                format!("[{:.4e}, {:.4e}]", v.ci95[0], v.ci95[1]),
                format!("{truth:.4e}"),
                dev(v.value, truth),
                inside(&v, truth).into(),
            ]);
        }
        // The sensor offsets: 2c's free intercepts (with intervals) and the zeros of the
        // J-turn's straight lead-in (2j), against the offsets the proving ground added.
        let off = |k: &str| tr.sensor_offsets.get(k).copied();
        let mut offset_rows: Vec<(&str, f64, Option<Interval>, Option<f64>)> = Vec::new();
        if let Some(o) = ch.steer_offset {
            offset_rows.push((
                "δ_s offset, 2c intercept [rad]",
                o.value,
                Some(o),
                off("delta_s"),
            ));
        }
        if let Some(o) = ch.beta_offset {
            offset_rows.push((
                "β offset, 2c intercept [rad]",
                o.value,
                Some(o),
                off("beta"),
            ));
        }
        if let Some(z) = c.jturn.zeros {
            offset_rows.push((
                "δ_s zero, J-turn lead-in [rad]",
                z.delta_s,
                None,
                off("delta_s"),
            ));
            offset_rows.push(("a_y zero, J-turn lead-in [m/s²]", z.ay, None, off("ay")));
            offset_rows.push(("r zero, J-turn lead-in [rad/s]", z.r, None, off("r")));
        }
        for (name, value, iv95, truth) in offset_rows {
            let Some(truth) = truth else { continue };
            rows.push(vec![
                c.cornering.case.clone(),
                name.to_string(),
                format!("{value:.4e}"),
                iv95.map_or("–".into(), |v| {
                    format!("[{:.4e}, {:.4e}]", v.ci95[0], v.ci95[1])
                }),
                format!("{truth:.4e}"),
                if truth != 0.0 {
                    dev(value, truth)
                } else {
                    "–".into()
                },
                iv95.map_or("–".into(), |v| inside(&v, truth).to_string()),
            ]);
        }
    }
    t.p(format!(
        "The synthetic data record the reference vehicle's effective linear parameters (C1, C2 at the static axle loads, Izz, k) and the constant offsets added to its sensors. The intervals are the default ones. {} The offsets are estimated twice: as the intercepts of 2c, which also carry the accelerometer's offset Δ (every run slides along the fitted lines, moving the δ_s intercept by −i_s·η·Δ and the β intercept by +m·a/(l·C2)·Δ), and as the channels' means on the J-turn's straight lead-in (2j), which see each sensor alone.",
        if s.provenance.coverage.is_some() {
            "Where the truth of C1, C2, Izz or k lies outside an interval, the coverage study below tells noise from bias."
        } else {
            "Where the truth of C1, C2, Izz or k lies outside an interval, the deviation column gives its size; whether it is noise or a bias of the linear model on the nonlinear reference vehicle cannot be told from one data set (the bundled proving ground has a coverage study, data/coverage.toml; this folder has none)."
        }
    ));
    t.table(
        "Table 2+.1: identified against true values",
        &[
            "case",
            "parameter",
            "identified",
            "95% interval",
            "truth",
            "deviation",
            "truth inside",
        ],
        rows,
    );
    if let Some(cov) = &s.provenance.coverage {
        let n_seeds = cov.seeds;
        let narrow: Vec<String> = cov
            .rows
            .iter()
            .filter(|r| crate::ident::stats::binomial_cdf(r.covers_target, n_seeds, 0.95) < 0.025)
            .map(|r| {
                format!(
                    "{} {} ({}/{})",
                    r.case, r.parameter, r.covers_target, n_seeds
                )
            })
            .collect();
        let verdict = if narrow.is_empty() {
            "Every interval contains the noise-free target as often as a 95% interval should (no count lies in the binomial distribution's lower 2.5% tail): they measure the noise honestly, and the shortfall against the truth is the bias of the last column, of the linear model, not noise.".to_string()
        } else {
            format!("These intervals contain the noise-free target less often than a 95% interval may (a count in the binomial distribution's lower 2.5% tail), so they are too narrow: {}. The others measure the noise honestly, and their shortfall against the truth is the bias of the last column, of the linear model, not noise.", narrow.join(", "))
        };
        t.p(format!("Coverage of the default intervals over {} seeds of this proving ground (data/coverage.toml, written by `cargo run --release --example coverage`): how often they contain the truth, and how often they contain the target that the same pipeline reaches on noise-free data of the same vehicle. The last column is that target's bias against the truth. {verdict}", cov.seeds));
        let n = cov.seeds as f64;
        t.table(
            "Table 2+.2: coverage of the default 95% intervals",
            &[
                "case",
                "parameter",
                "mean half-width",
                "covers the truth",
                "covers the noise-free target",
                "bias: target vs truth",
            ],
            cov.rows
                .iter()
                .map(|r| {
                    vec![
                        r.case.clone(),
                        r.parameter.clone(),
                        format!("±{:.2}%", r.mean_half_width_percent),
                        format!(
                            "{}/{} ({:.0}%)",
                            r.covers_truth,
                            cov.seeds,
                            100.0 * r.covers_truth as f64 / n
                        ),
                        format!(
                            "{}/{} ({:.0}%)",
                            r.covers_target,
                            cov.seeds,
                            100.0 * r.covers_target as f64 / n
                        ),
                        format!("{:+.2}%", r.bias_percent),
                    ]
                })
                .collect(),
        );
    }
    doc.sections.push(t);
}

fn part3(s: &Study, doc: &mut Document) -> Result<()> {
    let t = &s.tyre;
    let bp = &t.params;
    let fz = t.options.fz;
    let figs = crate::plot::tyre::all(bp);
    let mut it = figs.into_iter();
    let mut s3a = Section::new("3a", "Contact length");
    s3a.eq(
        "ρ = Fz/c_z,   a = 0.35·r_f·(ρ/r_f + 2.25·√(ρ/r_f))   (VD sheets p. 181)",
        r"\rho = \frac{F_z}{c_z}, \quad a = 0.35\, r_f \left(\frac{\rho}{r_f} + 2.25 \sqrt{\frac{\rho}{r_f}}\right)",
    );
    s3a.p(format!(
        "With r_f = {} m and c_z = {} N/m, at {} N: ρ = {} mm, a = {} mm. The half-length grows steeply at small loads (the √ term) and almost linearly beyond.",
        bp.r_f,
        bp.c_z,
        fz,
        f(1e3 * t.rho_m, 1),
        f(1e3 * t.a_m, 2)
    ));
    if let Some(x) = it.next() {
        fig(&mut s3a, x)?;
    }
    let mut s3b = Section::new("3b", "The brush model function");
    s3b.eq(
        "σx = κ/(1+κ),   σy = tan α/(1+κ),   σ = √(σx² + σy²),   θ = 2·c_p·a²/(3·μ·Fz)",
        r"\sigma_x = \frac{\kappa}{1+\kappa}, \quad \sigma_y = \frac{\tan\alpha}{1+\kappa}, \quad \sigma = \sqrt{\sigma_x^2 + \sigma_y^2}, \quad \theta = \frac{2 c_p a^2}{3 \mu F_z}",
    );
    s3b.eq(
        "θσ < 1: F = μFz·(1 − λ³), λ = 1 − θσ;   θσ ≥ 1: F = μFz;   Fx = F·σx/σ, Fy = F·σy/σ,   Mz = −a·λ³(1−λ)/(1−λ³)·Fy",
        r"F = \mu F_z (1 - \lambda^3),\ \lambda = 1 - \theta\sigma\ (\theta\sigma < 1); \quad F = \mu F_z\ (\theta\sigma \geq 1); \quad F_x = F \frac{\sigma_x}{\sigma}, \quad F_y = F \frac{\sigma_y}{\sigma}, \quad M_z = -a \frac{\lambda^3 (1-\lambda)}{1-\lambda^3} F_y",
    );
    s3b.p(
        "Listing of the function (src/model/brush.rs, taken from the source when vdyn is built):",
    );
    s3b.pre(brush_listing());
    s3b.p(format!("Complete wheel lock (κ = −1 exactly): 1 + κ = 0 makes the theoretical slips infinite, so the function takes the limit: full sliding, the force along the sliding velocity, whose direction is (κ·cos α, sin α) = (−cos α, sin α), and Mz = 0 (no adhesion region, no trail). At α = {}° and {} N that is Fx = {} N, Fy = {} N, Mz = {} N m; the values for κ → −1 tend to these (tested).",
        t.options.lock_alpha_deg, fz, f(t.lock.fx, 0), f(t.lock.fy, 0), f(t.lock.mz, 1)));
    let mut s3c = Section::new("3c", "Pure slip characteristics");
    s3c.p(format!("With c_p = {:.3e} N/m² and μ = {}, at {} N: slip stiffness 2·c_p·a² = {} kN (per rad and per unit slip alike), θ = {}, full sliding from α = {}° (tan α = 1/θ) and from κ = {} in braking; the initial pneumatic trail is a/3 = {} mm and Mz vanishes at full sliding. The curves at the other loads show the peak force scaling with μ·Fz and the slip stiffness with a².",
        bp.c_p, bp.mu, fz, f(t.slip_stiffness / 1e3, 1), f(t.theta, 3), f(t.alpha_full_sliding_deg, 2), f(t.kappa_full_sliding_braking, 3), f(1e3 * t.initial_trail_m, 1)));
    for _ in 0..3 {
        if let Some(x) = it.next() {
            fig(&mut s3c, x)?;
        }
    }
    let mut s3d = Section::new("3d", "Combined slip characteristics");
    for x in it {
        fig(&mut s3d, x)?;
    }
    let a90 = &t.at_90_deg;
    s3d.p(format!("Fy falls as |κ| grows (the force circle |F| ≤ μFz is shared), and Fx falls as α grows. At α = 90° the model gives, for κ = {}, Fx = {} N, Fy = {} N (μFz = {} N) and Mz = {} N m: everything slides sideways whatever κ. Is that realistic? No: at 90° the forward velocity V cos α is zero, so κ has lost its meaning; a real wheel that spins or is braked while sliding sideways has a circumferential sliding speed that does produce a longitudinal force, the friction coefficient drops at such sliding speeds, and the tread and carcass deformations are far from the brush's straight bristles. The 90° curves only show the limit 'everything slides sideways'.",
        t.options.kappa_at_90, f(a90.fx, 0), f(a90.fy, 0), f(t.mu_fz, 0), f(a90.mz, 1)));
    doc.sections.extend([s3a, s3b, s3c, s3d]);
    Ok(())
}
