//! Figures of the half-car ride model and the road (exercise 1d-1h).

use super::{Figure, Panel, Series, Style};
use crate::ident::damper::{DamperOptimum, DamperPoint};
use crate::model::halfcar::drive::Trace;
use crate::model::halfcar::modes::HalfCarMode;
use crate::model::halfcar::out;
use crate::signal::iso8608;
use crate::signal::road::{TrackAnalysis, BAND};

/// One channel of a time-history panel: the output index, its label, an offset subtracted
/// from it and a scale applied after (to the panel's unit).
type Channel<'a> = (usize, &'a str, f64, f64);

/// A figure of time-history panels of one trace, each given as its y label and channels.
fn trace_figure(
    stem: &str,
    number: &str,
    title: &str,
    tr: &Trace,
    panels: &[(&str, &[Channel])],
) -> Figure {
    Figure::new(
        stem,
        number,
        title,
        panels
            .iter()
            .map(|(y, chans)| panel(tr, y, chans))
            .collect(),
    )
}

fn panel(tr: &Trace, ylabel: &str, chans: &[Channel]) -> Panel {
    let mut p = Panel::new("time t [s]", ylabel);
    for (o, label, offset, scale) in chans {
        p.line(
            label,
            tr.t.clone(),
            tr.ch(*o).iter().map(|v| (v - offset) * scale).collect(),
        );
    }
    p
}

/// Figure 1d: flat-road test.
pub fn flat(tr: &Trace, preload: bool) -> Figure {
    let what = if preload {
        "with preload"
    } else {
        "without preload"
    };
    trace_figure(
        &format!(
            "fig_1d_flat_{}",
            if preload { "preload" } else { "no_preload" }
        ),
        if preload {
            "Figure 1d.2"
        } else {
            "Figure 1d.1"
        },
        &format!("flat road, {what}"),
        tr,
        &[
            (
                "acceleration [m/s²]",
                &[
                    (out::ACC_CG, "body CG", 0.0, 1.0),
                    (out::ACC_S1, "body above front axle", 0.0, 1.0),
                    (out::ACC_S2, "body above rear axle", 0.0, 1.0),
                ],
            ),
            (
                "acceleration [m/s²]",
                &[
                    (out::ACC_U1, "front unsprung mass", 0.0, 1.0),
                    (out::ACC_U2, "rear unsprung mass", 0.0, 1.0),
                ],
            ),
            (
                "deflection, compression + [mm]",
                &[
                    (out::DEF_S1, "front suspension", 0.0, 1e3),
                    (out::DEF_S2, "rear suspension", 0.0, 1e3),
                    (out::DEF_T1, "front tyre", 0.0, 1e3),
                    (out::DEF_T2, "rear tyre", 0.0, 1e3),
                ],
            ),
            (
                "tyre force [kN]",
                &[
                    (out::FT1, "front tyre", 0.0, 1e-3),
                    (out::FT2, "rear tyre", 0.0, 1e-3),
                ],
            ),
        ],
    )
}

/// Figure 1e: the road step.
pub fn step(tr: &Trace, lin: Option<&Trace>, arrivals: [f64; 2], height: f64) -> Figure {
    let mut pf = panel(
        tr,
        "tyre force [kN]",
        &[
            (out::FT1, "front tyre", 0.0, 1e-3),
            (out::FT2, "rear tyre", 0.0, 1e-3),
        ],
    );
    if let Some(l) = lin {
        pf.add(Series::new(
            "front tyre, linear (no lift-off)",
            l.t.clone(),
            l.ch(out::FT1).iter().map(|v| v * 1e-3).collect(),
            Style::Dotted,
            5,
        ));
    }
    let ps = panel(
        tr,
        "suspension deflection [mm]",
        &[
            (out::DEF_S1, "front", 0.0, 1e3),
            (out::DEF_S2, "rear", 0.0, 1e3),
        ],
    );
    let pz = panel(
        tr,
        "body CG position [mm]",
        &[(out::Z_CG, "z_s (up)", 0.0, 1e3)],
    );
    let pt = panel(
        tr,
        "pitch angle [deg]",
        &[(
            out::PITCH,
            "θ (nose down +)",
            0.0,
            crate::units::DEG_PER_RAD,
        )],
    );
    let mut panels = vec![pf, ps, pz, pt];
    for p in &mut panels {
        p.vlines.push((arrivals[0], "front at step".into()));
        p.vlines.push((arrivals[1], "rear at step".into()));
        p.xrange = Some((arrivals[0] - 0.3, arrivals[1] + 1.7));
    }
    Figure::new(
        "fig_1e_step",
        "Figure 1e.1",
        &format!("{:.2} m road step", height),
        panels,
    )
}

/// Figure 1f: road PSD of both tracks with the ISO 8608 classes.
pub fn road_psd(tracks: &[TrackAnalysis]) -> Figure {
    let mut p = Panel::new("spatial frequency n [cycles/m]", "displacement PSD Gd [m³]").loglog();
    for t in tracks {
        let (n, g): (Vec<f64>, Vec<f64>) =
            t.n.iter()
                .zip(&t.psd)
                .filter(|(n, _)| **n > 0.0)
                .map(|(a, b)| (*a, *b))
                .unzip();
        p.line(&format!("{} track", t.track), n, g);
    }
    for t in tracks {
        let n: Vec<f64> = vec![BAND.0, BAND.1];
        let g: Vec<f64> = n
            .iter()
            .map(|x| 10f64.powf(t.slope.intercept + t.slope.slope * x.log10()))
            .collect();
        p.add(Series::new(
            &format!(
                "fit {}: slope {:.2} ± {:.2}",
                t.track, t.slope.slope, t.slope.slope_ci95
            ),
            n,
            g,
            Style::LongDash,
            6,
        ));
    }
    for i in 0..6 {
        let b = iso8608::upper_bound(i);
        let n = vec![0.01, 10.0];
        let g: Vec<f64> = n.iter().map(|x| b * (x / iso8608::N0).powi(-2)).collect();
        let label = if i == 0 {
            "ISO 8608 class limits A|B ... F|G"
        } else {
            ""
        };
        p.add(Series::new(label, n, g, Style::Dotted, 7));
    }
    p.xrange = Some((0.01, 10.0));
    p.yrange = Some((1e-9, 1e0));
    Figure::new(
        "fig_1f_road_psd",
        "Figure 1f.1",
        "road displacement PSD with the ISO 8608 classes",
        vec![p],
    )
}

/// Figure 1g: the ride over the measured road, time histories.
pub fn ride(tr: &Trace, st_front: f64, st_rear: f64) -> Figure {
    trace_figure(
        "fig_1g_ride",
        "Figure 1g.1",
        "ride over the measured left track",
        tr,
        &[
            (
                "acceleration [m/s²]",
                &[
                    (out::ACC_CG, "body CG", 0.0, 1.0),
                    (out::ACC_U1, "front unsprung", 0.0, 1.0),
                    (out::ACC_U2, "rear unsprung", 0.0, 1.0),
                ],
            ),
            (
                "pitch acceleration [rad/s²]",
                &[(out::ACC_PITCH, "θ̈", 0.0, 1.0)],
            ),
            (
                "suspension deflection [mm]",
                &[
                    (out::DEF_S1, "front", 0.0, 1e3),
                    (out::DEF_S2, "rear", 0.0, 1e3),
                ],
            ),
            (
                "dynamic tyre force [kN]",
                &[
                    (out::FT1, "front", st_front, 1e-3),
                    (out::FT2, "rear", st_rear, 1e-3),
                ],
            ),
        ],
    )
}

/// Figure 1h: PSDs of the accelerations with the modes and wheelbase filtering marked.
pub fn spectra(
    f: &[f64],
    ps: &[Vec<f64>],
    modes: &[HalfCarMode],
    heave: &[f64],
    pitch: &[f64],
    f_max: f64,
) -> Figure {
    let names = [
        ("body CG vertical acceleration", "PSD [(m/s²)²/Hz]"),
        ("body pitch acceleration", "PSD [(rad/s²)²/Hz]"),
        ("front unsprung acceleration", "PSD [(m/s²)²/Hz]"),
        ("rear unsprung acceleration", "PSD [(m/s²)²/Hz]"),
    ];
    let mut panels = Vec::new();
    for (i, (name, unit)) in names.iter().enumerate() {
        let mut p = Panel::new("frequency [Hz]", unit);
        p.ylog = true;
        let (x, y): (Vec<f64>, Vec<f64>) = f
            .iter()
            .zip(&ps[i])
            .filter(|(a, _)| **a > 0.0 && **a <= f_max)
            .map(|(a, b)| (*a, *b))
            .unzip();
        p.line(name, x, y);
        for m in modes {
            p.vlines.push((m.damped_hz, m.name.clone()));
        }
        let (lh, lp) = if i == 1 {
            (String::new(), "pitch notch".to_string())
        } else {
            ("heave notch".to_string(), String::new())
        };
        for h in heave {
            p.vlines.push((*h, lh.clone()));
        }
        for q in pitch {
            p.vlines.push((*q, lp.clone()));
        }
        p.xrange = Some((0.0, f_max));
        panels.push(p);
    }
    let mut fig = Figure::new(
        "fig_1h_spectra",
        "Figure 1h.1",
        "acceleration spectra over the measured road",
        panels,
    );
    fig.size.1 = 1100;
    fig
}

/// The comfort / road-holding trade-off of the damper optimisation.
pub fn tradeoff(o: &DamperOptimum) -> Figure {
    let mut p = Panel::new(
        "dynamic tyre-load RMS / static load, worse axle [%]",
        "Wk-weighted body acceleration a_w [m/s²]",
    );
    let worst = |d: &DamperPoint| 100.0 * d.tyre_load_front.max(d.tyre_load_rear);
    p.add(Series::new(
        "baseline dampers × 0.25 … 4",
        o.tradeoff.iter().map(worst).collect(),
        o.tradeoff.iter().map(|d| d.comfort_aw).collect(),
        Style::Solid,
        1,
    ));
    p.add(Series::new(
        "halfcar.toml dampers",
        vec![worst(&o.baseline)],
        vec![o.baseline.comfort_aw],
        Style::Crosses,
        2,
    ));
    p.add(Series::new(
        &format!(
            "optimum ({:.0} / {:.0} N s/m)",
            o.best.damper_front, o.best.damper_rear
        ),
        vec![worst(&o.best)],
        vec![o.best.comfort_aw],
        Style::Points,
        3,
    ));
    p.vlines
        .push((100.0 * o.limit, format!("limit {:.0}%", 100.0 * o.limit)));
    Figure::new(
        "fig_1_opt_tradeoff",
        "Figure 1.opt",
        "comfort against road holding, front/rear damping",
        vec![p],
    )
}
