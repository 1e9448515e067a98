//! Manoeuvre simulation with the fitted single-track models (exercise 2j-2k) and the metrics
//! that compare them with the measurement.
//!
//! The measured steering-wheel angle drives the model by exact discretisation with a
//! first-order hold (the input is read as piecewise linear between samples), at constant speed
//! or scheduled on the measured speed sample by sample (the system is re-discretised at each
//! sample's speed). The model starts at rest in straight running.
//!
//! Metrics per output: RMS error, fit % = 100·(1 − ‖y − ŷ‖/‖y − mean y‖), peak error (largest
//! |ŷ| minus largest |y|), steady-state
//! error (mean over the last second), and the ISO 7401 response times: from the instant the
//! steering reaches 50% of its final value to 90% of the steady-state response, and to the
//! response peak.

use crate::lti::Hold;
use crate::model::single_track::{Params, AY, R};
use nalgebra::DVector;
use serde::Serialize;

/// Which model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Model {
    /// 2-state, no relaxation.
    Rigid(Params),
    /// 4-state with tyre lateral stiffness k.
    Relaxed(Params, f64),
}

impl Model {
    fn system(&self, u: f64) -> crate::lti::StateSpace {
        match self {
            Model::Rigid(p) => p.state_space(u),
            Model::Relaxed(p, k) => p.state_space_relaxed(u, *k),
        }
    }
}

/// Speed of the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Speed {
    /// Constant [m/s].
    Constant(f64),
    /// The measured speed per sample [m/s].
    Varying(Vec<f64>),
}

/// Simulated (a_y, r) for a steering-wheel record `delta_s` sampled every `dt`.
pub fn simulate(model: &Model, delta_s: &[f64], dt: f64, speed: &Speed) -> (Vec<f64>, Vec<f64>) {
    let n = delta_s.len();
    let nx = model.system(10.0).n_states();
    match speed {
        Speed::Constant(u) => {
            let d = model.system(*u).discretise(dt, Hold::First);
            let inp: Vec<Vec<f64>> = delta_s.iter().map(|v| vec![*v]).collect();
            let r = d.simulate(&DVector::zeros(nx), &inp);
            (r.output(AY), r.output(R))
        }
        Speed::Varying(us) => {
            let mut x = DVector::zeros(nx);
            let (mut ay, mut r) = (Vec::with_capacity(n), Vec::with_capacity(n));
            for k in 0..n {
                let d = model.system(us[k].max(0.5)).discretise(dt, Hold::First);
                let y = &d.c * &x + &d.d * delta_s[k];
                ay.push(y[AY]);
                r.push(y[R]);
                if k + 1 < n {
                    x = &d.phi * &x
                        + &d.gamma1 * delta_s[k]
                        + &d.gamma2 * (delta_s[k + 1] - delta_s[k]);
                }
            }
            (ay, r)
        }
    }
}

/// Comparison metrics of one output.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Metrics {
    /// RMS of ŷ − y.
    pub rms_error: f64,
    /// Fit % = 100 (1 − ‖y − ŷ‖/‖y − ȳ‖).
    pub fit_percent: f64,
    /// Largest |ŷ| minus largest |y|.
    pub peak_error: f64,
    /// Mean of ŷ − y over the last second.
    pub steady_state_error: f64,
}

/// Metrics of a model output `yh` against a measurement `y` sampled every `dt`.
pub fn metrics(y: &[f64], yh: &[f64], dt: f64) -> Metrics {
    let n = y.len().min(yh.len());
    let m = y[..n].iter().sum::<f64>() / n as f64;
    let e2: f64 = (0..n).map(|i| (y[i] - yh[i]).powi(2)).sum();
    let d2: f64 = y[..n].iter().map(|v| (v - m).powi(2)).sum();
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let last = ((1.0 / dt).round() as usize).clamp(1, n);
    let sse = (n - last..n).map(|i| yh[i] - y[i]).sum::<f64>() / last as f64;
    Metrics {
        rms_error: (e2 / n as f64).sqrt(),
        fit_percent: 100.0 * (1.0 - (e2 / d2).sqrt()),
        peak_error: peak(&yh[..n]) - peak(&y[..n]),
        steady_state_error: sse,
    }
}

/// ISO 7401 step-steer response times.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ResponseTimes {
    /// Time from 50% steering to 90% of the steady-state response [s].
    pub response_time: Option<f64>,
    /// Time from 50% steering to the response peak [s].
    pub peak_response_time: Option<f64>,
}

/// Response times of `y` to the step-like steering `delta_s` (steady state = mean of the last
/// second of each).
pub fn response_times(t: &[f64], delta_s: &[f64], y: &[f64]) -> ResponseTimes {
    let n = t.len().min(delta_s.len()).min(y.len());
    if n < 3 {
        return ResponseTimes {
            response_time: None,
            peak_response_time: None,
        };
    }
    let dt = t[1] - t[0];
    let last = ((1.0 / dt).round() as usize).clamp(1, n);
    let ss = |x: &[f64]| x[n - last..n].iter().sum::<f64>() / last as f64;
    let (ds, ys) = (ss(delta_s), ss(y));
    let d0 = delta_s[0];
    let Some(k50) = (0..n).find(|&k| (delta_s[k] - d0).abs() >= 0.5 * (ds - d0).abs()) else {
        return ResponseTimes {
            response_time: None,
            peak_response_time: None,
        };
    };
    let y0 = y[0];
    let k90 = (k50..n).find(|&k| (y[k] - y0).abs() >= 0.9 * (ys - y0).abs());
    let kp = (k50..n).max_by(|a, b| (y[*a] - y0).abs().total_cmp(&(y[*b] - y0).abs()));
    ResponseTimes {
        response_time: k90.map(|k| t[k] - t[k50]),
        peak_response_time: kp.map(|k| t[k] - t[k50]),
    }
}

/// Frequency below which `share` of the steering signal's power (mean removed) lies [Hz].
pub fn power_frequency(x: &[f64], fs: f64, share: f64) -> f64 {
    let n = x.len();
    let nper = n.next_power_of_two().min(1 << 14).min(n.max(8)) / 2 * 2;
    let w = crate::signal::Welch::new(fs, nper.max(8).min(n));
    match w.psd(x, "steering") {
        Ok((f, p)) => {
            let tot: f64 = p.iter().sum();
            let mut acc = 0.0;
            for (fi, pi) in f.iter().zip(&p) {
                acc += pi;
                if acc >= share * tot {
                    return *fi;
                }
            }
            *f.last().unwrap_or(&0.0)
        }
        Err(_) => f64::NAN,
    }
}
