//! Bode figures of the FRF identification and the eigenvalue-versus-speed figure
//! (exercise 2f, 2h, 2i).

use super::{Figure, Panel, Series, Style};
use crate::lti::Mode;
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

/// A label, speeds [km/h] and the modes at each speed.
pub type SpeedCurve = (String, Vec<f64>, Vec<Vec<Mode>>);

/// Figure 2i: natural frequency and damping ratio of every mode against speed.
pub fn eigen_vs_speed(curves: &[SpeedCurve], critical: &[(String, f64)]) -> Figure {
    let mut pf = Panel::new("forward speed [km/h]", "natural frequency [Hz]");
    let mut pz = Panel::new("forward speed [km/h]", "damping ratio ζ [-]");
    for (label, speeds, modes) in curves {
        // The lowest oscillatory mode (the yaw/side-slip mode) against speed.
        let pick = |ms: &Vec<Mode>| ms.iter().find(|m| m.oscillatory).or(ms.first()).cloned();
        let pts: Vec<(f64, Mode)> = speeds
            .iter()
            .zip(modes)
            .filter_map(|(s, ms)| pick(ms).map(|m| (*s, m)))
            .collect();
        pf.line(
            label,
            pts.iter().map(|p| p.0).collect(),
            pts.iter().map(|p| p.1.natural_frequency_hz).collect(),
        );
        pz.line(
            label,
            pts.iter().map(|p| p.0).collect(),
            pts.iter().map(|p| p.1.damping_ratio).collect(),
        );
    }
    for (label, v) in critical {
        pf.vlines.push((*v, format!("critical speed {label}")));
        pz.vlines.push((*v, String::new()));
    }
    Figure::new(
        "fig_2i_eigen_speed",
        "Figure 2i.1",
        "yaw/side-slip mode against speed",
        vec![pf, pz],
    )
}
