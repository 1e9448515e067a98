//! The series of the steady-state figures (2b, 2c, 2e) of one case: the runs and the
//! identified linear model on the figures' axes, in the figures' units (degrees, km/h).
//!
//! Model lines (front-wheel steer angle δ = δ_s/i_s, κ = ±1/R of the average radius, turn
//! direction ±1, ISO 8855 signs):
//!   δ_s = i_s·(l·κ + c_δ + η·a_y),   β = b·κ + c_β − m·a/(l·C2)·a_y,
//! with the offsets c_δ (front wheel) and c_β of the formulation (0 when fixed). Right
//! turns are mirrored onto left ones: x = |a_y|, y = value × turn direction.

use crate::ident::cornering::{CorneringResult, Formulation};
use crate::measurement::HandlingData;

/// Points of one series.
#[derive(Clone, Debug, Default)]
pub struct Xy {
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// Figure 2b: the three radius estimates per run [m] (magnitudes) and the average.
#[derive(Clone, Debug, Default)]
pub struct RadiusSeries {
    /// Run numbers.
    pub runs: Vec<f64>,
    /// |V/r| per run [m].
    pub v_r: Vec<f64>,
    /// |V²/a_y| per run [m].
    pub v2_ay: Vec<f64>,
    /// |a_y/r²| per run [m].
    pub ay_r2: Vec<f64>,
    /// The average radius [m].
    pub average: f64,
    /// The run axis from half a run before the first to half after the last.
    pub span: [f64; 2],
}

/// Run means of one turn direction, mirrored, with their standard deviations [deg].
#[derive(Clone, Debug, Default)]
pub struct RunMeans {
    /// |a_y| [m/s²].
    pub ay: Vec<f64>,
    /// Mean × direction [deg].
    pub value_deg: Vec<f64>,
    /// Standard deviation within the run [deg].
    pub sd_deg: Vec<f64>,
}

/// Figure 2c.1 (δ_s) or 2c.2 (β) against |a_y|.
#[derive(Clone, Debug, Default)]
pub struct SteadyStateSeries {
    /// Every [`SteadyStateSeries::stride`]-th sample inside a run: |a_y| [m/s²], value × sign
    /// of r [deg].
    pub samples: Xy,
    /// One sample in this many is drawn: 10, or more where a long record would put more than
    /// [`MAX_SAMPLE_POINTS`] points into the figure.
    pub stride: usize,
    /// Left-turn run means.
    pub left: RunMeans,
    /// Right-turn run means.
    pub right: RunMeans,
    /// The model of the free-intercept formulation, 0 to 1.05·max |a_y|, 41 points [deg].
    pub free: Xy,
    /// The model of the fixed-intercept formulation [deg].
    pub fixed: Xy,
}

/// Figure 2c.3: run-mean residuals against the free-intercept model [deg].
#[derive(Clone, Debug, Default)]
pub struct ResidualSeries {
    /// a_y of the runs [m/s²] (signed).
    pub ay: Vec<f64>,
    /// δ_s residual, measured − model [deg].
    pub steer_deg: Vec<f64>,
    /// β residual [deg].
    pub beta_deg: Vec<f64>,
    /// 1.05·max |a_y|: the extent of the zero line [m/s²].
    pub extent: f64,
}

/// Figure 2e: yaw-velocity gain r/δ_s against speed.
#[derive(Clone, Debug, Default)]
pub struct YawGainSeries {
    /// The model at 1-100 km/h: speed [km/h], gain [1/s].
    pub model: Xy,
    /// The measured runs: V [km/h], r/δ_s [1/s].
    pub runs: Xy,
}

/// Every series of the steady-state figures of one case.
#[derive(Clone, Debug, Default)]
pub struct CorneringSeries {
    /// Figure 2b.1.
    pub radius: RadiusSeries,
    /// Figure 2c.1.
    pub steer: SteadyStateSeries,
    /// Figure 2c.2.
    pub beta: SteadyStateSeries,
    /// Figure 2c.3.
    pub residuals: ResidualSeries,
    /// Figures 2e.
    pub yaw_gain: YawGainSeries,
}

/// The series of one case's figures from its identification, its measurement and the
/// steering ratio `is`.
pub fn of(res: &CorneringResult, d: &HandlingData, is: f64) -> CorneringSeries {
    CorneringSeries {
        radius: radius(res),
        steer: steady_state(res, d, is, false),
        beta: steady_state(res, d, is, true),
        residuals: residuals(res, is),
        yaw_gain: yaw_gain(res, is),
    }
}

/// Figure 2b's series.
pub fn radius(res: &CorneringResult) -> RadiusSeries {
    let runs: Vec<f64> = res.runs.iter().map(|r| r.run as f64).collect();
    let span = match (runs.first(), runs.last()) {
        (Some(a), Some(b)) => [a - 0.5, b + 0.5],
        _ => [0.0, 0.0],
    };
    RadiusSeries {
        v_r: res.runs.iter().map(|r| r.radius_v_r.abs()).collect(),
        v2_ay: res.runs.iter().map(|r| r.radius_v2_ay.abs()).collect(),
        ay_r2: res.runs.iter().map(|r| r.radius_ay_r2.abs()).collect(),
        average: res.radius.average,
        span,
        runs,
    }
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// The model line of one formulation (see the module doc), mirrored by `dir`.
fn model_line(res: &CorneringResult, f: &Formulation, is: f64, beta: bool, dir: f64) -> Xy {
    let top = res.runs.iter().map(|r| r.ay.abs()).fold(0.0, f64::max) * 1.05;
    let kappa = dir / res.radius.average;
    let l = res.a + res.b;
    let (cd, cb) = (
        f.steer_offset.map_or(0.0, |o| o.value / is),
        f.beta_offset.map_or(0.0, |o| o.value),
    );
    let x: Vec<f64> = (0..=40).map(|i| top * i as f64 / 40.0).collect();
    let y = x
        .iter()
        .map(|&x| {
            let ay = dir * x;
            dir * if beta {
                deg(res.b * kappa + cb - res.mass * res.a / (l * f.c2.value) * ay)
            } else {
                deg(is * (l * kappa + cd + f.understeer_gradient.value * ay))
            }
        })
        .collect();
    Xy { x, y }
}

/// At most this many raw samples are drawn in a steady-state figure: a 5-million-sample
/// record thinned to every 10th would put 467 000 points, 44 MB of SVG, into each figure.
pub const MAX_SAMPLE_POINTS: usize = 5000;

/// Figure 2c.1's (`beta` false) or 2c.2's series.
pub fn steady_state(
    res: &CorneringResult,
    d: &HandlingData,
    is: f64,
    beta: bool,
) -> SteadyStateSeries {
    let run = d.run.as_deref().unwrap_or(&[]);
    let raw: &[f64] = if beta {
        d.beta.as_deref().unwrap_or(&[])
    } else {
        &d.delta_s
    };
    let in_run = |i: &usize| run.get(*i).is_some_and(|r| *r > 0.5);
    let m = (0..d.len()).filter(in_run).count();
    let stride = m.div_ceil(MAX_SAMPLE_POINTS).max(10);
    let idx: Vec<usize> = (0..d.len()).filter(in_run).step_by(stride).collect();
    let sgn = |i: usize| if d.r[i] >= 0.0 { 1.0 } else { -1.0 };
    let means = |dir: f64| {
        let rs: Vec<_> = res.runs.iter().filter(|r| r.direction() == dir).collect();
        RunMeans {
            ay: rs.iter().map(|r| r.ay.abs()).collect(),
            value_deg: rs
                .iter()
                .map(|r| dir * deg(if beta { r.beta } else { r.delta_s }))
                .collect(),
            sd_deg: rs
                .iter()
                .map(|r| deg(if beta { r.sd_beta } else { r.sd_delta_s }))
                .collect(),
        }
    };
    SteadyStateSeries {
        samples: Xy {
            x: idx.iter().map(|&i| d.ay[i].abs()).collect(),
            y: idx.iter().map(|&i| deg(raw[i]) * sgn(i)).collect(),
        },
        stride,
        left: means(1.0),
        right: means(-1.0),
        free: model_line(res, &res.free, is, beta, 1.0),
        fixed: model_line(res, &res.fixed, is, beta, 1.0),
    }
}

/// Figure 2c.3's series: residuals of the run means against the free-intercept model.
pub fn residuals(res: &CorneringResult, is: f64) -> ResidualSeries {
    let f = &res.free;
    let l = res.a + res.b;
    let cd = f.steer_offset.map_or(0.0, |o| o.value / is);
    let cb = f.beta_offset.map_or(0.0, |o| o.value);
    let ay: Vec<f64> = res.runs.iter().map(|r| r.ay).collect();
    let steer_deg = res
        .runs
        .iter()
        .map(|r| {
            let k = r.direction() / res.radius.average;
            deg(r.delta_s - is * (l * k + cd + f.understeer_gradient.value * r.ay))
        })
        .collect();
    let beta_deg = res
        .runs
        .iter()
        .map(|r| {
            let k = r.direction() / res.radius.average;
            deg(r.beta - (res.b * k + cb - res.mass * res.a / (l * f.c2.value) * r.ay))
        })
        .collect();
    ResidualSeries {
        extent: ay.iter().fold(0.0f64, |m, v| m.max(v.abs())) * 1.05,
        ay,
        steer_deg,
        beta_deg,
    }
}

/// Figure 2e's series: the model's r/δ_s at 1-100 km/h and the runs' measured ratio.
pub fn yaw_gain(res: &CorneringResult, is: f64) -> YawGainSeries {
    let par = res.params(is, 1.0);
    let v: Vec<f64> = (1..=100).map(|k| k as f64).collect();
    YawGainSeries {
        model: Xy {
            y: v.iter()
                .map(|kmh| par.yaw_gain(crate::units::kmh_to_ms(*kmh)))
                .collect(),
            x: v,
        },
        runs: Xy {
            x: res
                .runs
                .iter()
                .map(|r| crate::units::ms_to_kmh(r.vx))
                .collect(),
            y: res.runs.iter().map(|r| r.r / r.delta_s).collect(),
        },
    }
}
