//! ISO 7401 step-steer response times: from the instant the steering reaches 50% of its
//! final value to 90% of the steady-state response (response time) and to the response peak
//! (peak response time). Steady states are the means of the last second of each record.

use serde::Serialize;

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
