//! ISO 7401 step-steer response times: from the instant t50 the steering reaches 50% of its
//! final value to 90% of the steady-state response (response time) and to the response peak
//! (peak response time), with the overshoot
//!
//!   overshoot [%] = 100 · (|y_peak − y0| − |y_ss − y0|) / |y_ss − y0|
//!
//! Steady states y_ss are the means of the last second of each record; y0 is the first
//! sample. A response without overshoot has no peak, only a plateau, and so no peak
//! response time: its highest point lies anywhere on the plateau. The peak counts as an
//! overshoot when it exceeds the steady state by more than [`OVERSHOOT_MIN_PERCENT`] of the
//! steady-state response and by more than three standard deviations of the last second
//! (the steady state's own scatter); otherwise the response is [`Peak::NoOvershoot`].

use serde::Serialize;

/// Smallest overshoot that counts as one [% of the steady-state response]: below it the
/// peak is not told from a plateau.
pub const OVERSHOOT_MIN_PERCENT: f64 = 1.0;

/// The response's peak after the steering step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Peak {
    /// The response rises to its steady state without overshoot: no peak response time.
    NoOvershoot,
    /// A peak above the steady state.
    At {
        /// Time from 50% steering to the peak (peak response time) [s].
        time_s: f64,
        /// Overshoot over the steady-state response [%].
        overshoot_percent: f64,
    },
}

/// ISO 7401 step-steer response times.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ResponseTimes {
    /// Time from 50% steering to 90% of the steady-state response [s] (None: not reached).
    pub response_time: Option<f64>,
    /// The peak and its overshoot (None: no steering step in the record).
    pub peak: Option<Peak>,
}

const NONE: ResponseTimes = ResponseTimes {
    response_time: None,
    peak: None,
};

/// Response times of `y` to the step-like steering `delta_s` (steady state = mean of the last
/// second of each).
pub fn response_times(t: &[f64], delta_s: &[f64], y: &[f64]) -> ResponseTimes {
    let n = t.len().min(delta_s.len()).min(y.len());
    if n < 3 {
        return NONE;
    }
    let dt = t[1] - t[0];
    let last = ((1.0 / dt).round() as usize).clamp(1, n);
    let ss = |x: &[f64]| x[n - last..n].iter().sum::<f64>() / last as f64;
    let (ds, ys) = (ss(delta_s), ss(y));
    let d0 = delta_s[0];
    let Some(k50) = (0..n).find(|&k| (delta_s[k] - d0).abs() >= 0.5 * (ds - d0).abs()) else {
        return NONE;
    };
    let y0 = y[0];
    let rise = (ys - y0).abs();
    let k90 = (k50..n).find(|&k| (y[k] - y0).abs() >= 0.9 * rise);
    let kp = (k50..n).max_by(|a, b| (y[*a] - y0).abs().total_cmp(&(y[*b] - y0).abs()));
    let scatter =
        (y[n - last..n].iter().map(|v| (v - ys).powi(2)).sum::<f64>() / last as f64).sqrt();
    let peak = kp.map(|k| {
        let above = (y[k] - y0).abs() - rise;
        if rise > 0.0 && above > (OVERSHOOT_MIN_PERCENT / 100.0 * rise).max(3.0 * scatter) {
            Peak::At {
                time_s: t[k] - t[k50],
                overshoot_percent: 100.0 * above / rise,
            }
        } else {
            Peak::NoOvershoot
        }
    });
    ResponseTimes {
        response_time: k90.map(|k| t[k] - t[k50]),
        peak,
    }
}
