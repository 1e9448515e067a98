//! Bode figures of the FRF identification and the eigenvalue-versus-speed figure
//! (exercise 2f, 2h, 2i).

use super::{Figure, Panel, Series, Style, LINE_STYLES, PALETTE};
use crate::study::dynamics::{EigenStudy, FrfStudy};
use crate::units::ms_to_kmh;
use num_complex::Complex64;

/// One curve of a Bode figure: label and FRFs of (a_y, r).
pub struct BodeCurve<'a> {
    /// Legend label.
    pub label: String,
    /// δ_s → a_y.
    pub ay: &'a [Complex64],
    /// δ_s → r.
    pub r: &'a [Complex64],
}

fn unwrap(ph: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(ph.len());
    let mut off = 0.0;
    for (i, p) in ph.iter().enumerate() {
        if i > 0 {
            let d = p + off - out[i - 1];
            if d > 180.0 {
                off -= 360.0;
            } else if d < -180.0 {
                off += 360.0;
            }
        }
        out.push(p + off);
    }
    out
}

/// Bode figure: magnitude per degree of steering-wheel angle and phase of both outputs,
/// measurement as markers (band only) and models as lines, plus the coherence.
#[allow(clippy::too_many_arguments)]
pub fn bode(
    stem: &str,
    num: &str,
    title: &str,
    f: &[f64],
    band: &[usize],
    meas: &BodeCurve,
    coh: (&[f64], &[f64]),
    models: &[BodeCurve],
) -> Figure {
    let per_deg = std::f64::consts::PI / 180.0;
    let fb: Vec<f64> = band.iter().map(|&i| f[i]).collect();
    let mut panels = Vec::new();
    for (which, unit) in [(0, "|a_y/δ_s| [(m/s²)/deg]"), (1, "|r/δ_s| [(deg/s)/deg]")] {
        let mut pm = Panel::new("frequency [Hz]", unit).logx();
        let mut pp = Panel::new(
            "frequency [Hz]",
            if which == 0 {
                "phase a_y/δ_s [deg]"
            } else {
                "phase r/δ_s [deg]"
            },
        )
        .logx();
        let scale = if which == 0 { per_deg } else { 1.0 };
        let pick = |c: &BodeCurve| {
            if which == 0 {
                c.ay.to_vec()
            } else {
                c.r.to_vec()
            }
        };
        let m = pick(meas);
        pm.add(Series::new(
            &meas.label,
            fb.clone(),
            band.iter().map(|&i| m[i].norm() * scale).collect(),
            Style::Points,
            0,
        ));
        pp.add(Series::new(
            &meas.label,
            fb.clone(),
            unwrap(
                &band
                    .iter()
                    .map(|&i| m[i].arg().to_degrees())
                    .collect::<Vec<_>>(),
            ),
            Style::Points,
            0,
        ));
        for c in models {
            let h = pick(c);
            let idx: Vec<usize> = (0..f.len())
                .filter(|&i| f[i] >= fb[0] * 0.8 && f[i] <= fb[fb.len() - 1] * 1.2)
                .collect();
            pm.line(
                &c.label,
                idx.iter().map(|&i| f[i]).collect(),
                idx.iter().map(|&i| h[i].norm() * scale).collect(),
            );
            pp.line(
                &c.label,
                idx.iter().map(|&i| f[i]).collect(),
                unwrap(
                    &idx.iter()
                        .map(|&i| h[i].arg().to_degrees())
                        .collect::<Vec<_>>(),
                ),
            );
        }
        pp.legend_left = false;
        panels.push(pm);
        panels.push(pp);
    }
    let mut pc = Panel::new("frequency [Hz]", "coherence γ² [-]").logx();
    let all: Vec<usize> = (1..f.len()).filter(|&i| f[i] <= 5.0).collect();
    pc.line(
        "δ_s → a_y",
        all.iter().map(|&i| f[i]).collect(),
        all.iter().map(|&i| coh.0[i]).collect(),
    );
    pc.line(
        "δ_s → r",
        all.iter().map(|&i| f[i]).collect(),
        all.iter().map(|&i| coh.1[i]).collect(),
    );
    pc.yrange = Some((0.0, 1.05));
    panels.push(pc);
    let mut fig = Figure::new(stem, num, title, panels);
    fig.size.1 = 1400;
    fig
}

/// Figure 2f.1 (and with `relaxation` figure 2h.1) of an FRF study.
pub fn frf_figures(s: &FrfStudy, relaxation: bool) -> Vec<Figure> {
    let case = &s.case;
    let data = &s.data;
    let r = &s.result;
    let c = &s.curves;
    let meas = BodeCurve {
        label: "measured (H1, band)".into(),
        ay: &data.h_ay,
        r: &data.h_r,
    };
    let coh = (&data.coh_ay[..], &data.coh_r[..]);
    let izz = s.izz().value;
    let mut figs = vec![bode(
        &format!("fig_2f_bode_{case}"),
        &format!("Figure 2f.1 ({case})"),
        &format!(
            "FRFs from random steering, model without relaxation, {:.1} km/h",
            ms_to_kmh(s.speed_ms)
        ),
        &data.f,
        &c.band_idx,
        &meas,
        coh,
        &[
            BodeCurve {
                label: format!("Izz = m a b = {:.0} kg m²", r.izz_rule_of_thumb),
                ay: &c.rule.0,
                r: &c.rule.1,
            },
            BodeCurve {
                label: format!("fitted Izz = {izz:.0} kg m²"),
                ay: &c.fitted.0,
                r: &c.fitted.1,
            },
        ],
    )];
    if relaxation {
        let split = |h: &[[Complex64; 3]]| -> (Vec<Complex64>, Vec<Complex64>) {
            h.iter().map(|x| (x[0], x[1])).unzip()
        };
        let (roll_ay, roll_r) = split(&c.roll);
        let (rr_ay, rr_r) = split(&c.roll_relaxed);
        let cmp = &s.comparison;
        let roll_label = |m: crate::ident::frf_roll::FrfModel| {
            let fit = s.roll_fit(m).map(|x| &x.model);
            format!(
                "{}, Izz {:.0}, K_φ {:.0} kN m/rad, misfit {:.2}%",
                m.label(),
                fit.map_or(f64::NAN, |x| x.p.izz),
                fit.map_or(f64::NAN, |x| x.roll.k_phi / 1e3),
                100.0 * cmp.row(m).misfit_rms
            )
        };
        figs.push(bode(
            &format!("fig_2h_bode_{case}"),
            &format!("Figure 2h.1 ({case})"),
            "FRFs of the four models: without and with tyre relaxation, with roll",
            &data.f,
            &c.band_idx,
            &meas,
            coh,
            &[
                BodeCurve {
                    label: format!("no relaxation, Izz {izz:.0}"),
                    ay: &c.fitted.0,
                    r: &c.fitted.1,
                },
                BodeCurve {
                    label: format!(
                        "relaxation σ1 {:.2} m, σ2 {:.2} m, Izz {:.0}",
                        s.sigma1.value,
                        s.sigma2.value,
                        s.izz_relaxed().value
                    ),
                    ay: &c.relaxed.0,
                    r: &c.relaxed.1,
                },
                BodeCurve {
                    label: roll_label(crate::ident::frf_roll::FrfModel::Roll),
                    ay: &roll_ay,
                    r: &roll_r,
                },
                BodeCurve {
                    label: roll_label(crate::ident::frf_roll::FrfModel::RollRelaxation),
                    ay: &rr_ay,
                    r: &rr_r,
                },
            ],
        ));
    }
    figs
}

/// Contiguous runs of `ok` indices of `0..n`.
fn runs(n: usize, ok: impl Fn(usize) -> bool) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut open = false;
    for i in 0..n {
        if ok(i) {
            if !open {
                out.push(Vec::new());
            }
            if let Some(last) = out.last_mut() {
                last.push(i);
            }
        }
        open = ok(i);
    }
    out
}

/// Figure 2i: natural frequency and damping ratio of the yaw/side-slip mode (and the roll
/// mode of a selected roll model) against speed, each on its branch tracked by continuity
/// ([`crate::lti::track`]). Real stretches of a branch are crosses in the frequency panel
/// (f_n = |σ|/2π) and absent from the damping panel: a real eigenvalue has no ζ.
pub fn eigen_figure(e: &EigenStudy) -> Figure {
    let mut pf = Panel::new("forward speed [km/h]", "natural frequency [Hz]");
    let mut pz = Panel::new("forward speed [km/h]", "damping ratio ζ [-]");
    let mut real_labelled = false;
    let mut k = 0;
    for c in &e.curves {
        let mut branches = vec![("yaw/side-slip", &c.yaw_mode)];
        if let Some(r) = &c.roll_mode {
            branches.push(("roll", r));
        }
        for (mode, b) in branches {
            let label = format!("{}, {}, {mode}", c.case, c.model.label());
            let style = LINE_STYLES[k % LINE_STYLES.len()];
            let color = (k + 1) % PALETTE.len();
            k += 1;
            let pick = |idx: &[usize], f: &dyn Fn(&crate::lti::Mode) -> f64| {
                (
                    idx.iter().map(|&i| c.speeds_kmh[i]).collect::<Vec<_>>(),
                    idx.iter().map(|&i| f(&b[i])).collect::<Vec<_>>(),
                )
            };
            for (j, idx) in runs(b.len(), |i| b[i].oscillatory).iter().enumerate() {
                let l = if j == 0 { label.as_str() } else { "" };
                let (x, y) = pick(idx, &|m| m.natural_frequency_hz);
                pf.add(Series::new(l, x, y, style, color));
                let (x, y) = pick(idx, &|m| m.damping_ratio);
                pz.add(Series::new(l, x, y, style, color));
            }
            for idx in runs(b.len(), |i| !b[i].oscillatory) {
                let l = if real_labelled {
                    String::new()
                } else {
                    real_labelled = true;
                    "real eigenvalue (no ζ)".to_string()
                };
                let (x, y) = pick(&idx, &|m| m.natural_frequency_hz);
                pf.add(Series::new(&l, x, y, Style::Crosses, color));
            }
        }
        if let Some(v) = c.critical_kmh {
            let label = format!("{}, {}", c.case, c.model.label());
            pf.vlines.push((v, format!("critical speed {label}")));
            pz.vlines.push((v, String::new()));
        }
    }
    Figure::new(
        "fig_2i_eigen_speed",
        "Figure 2i.1",
        "yaw/side-slip mode against speed, tracked by continuity",
        vec![pf, pz],
    )
}
