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

#[cfg(test)]
mod tests {
    use super::*;

    /// Unit steering step at 1 s, sampled at 1 kHz for 20 s.
    fn step() -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..20_000).map(|i| i as f64 * 1e-3).collect();
        let d = t
            .iter()
            .map(|&t| if t >= 1.0 { 1.0 } else { 0.0 })
            .collect();
        (t, d)
    }

    #[test]
    fn second_order_step_has_the_closed_form_overshoot_and_peak_time() {
        // y = 1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t): peak at π/ω_d, overshoot
        // exp(−ζπ/√(1−ζ²)) = 16.30% for ζ = 0.5 (sampling at 1 ms puts the peak within 1 ms).
        let (t, d) = step();
        let (z, w) = (0.5_f64, 2.0 * std::f64::consts::PI);
        let wd = w * (1.0 - z * z).sqrt();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                let s = (t - 1.0).max(0.0);
                1.0 - (-z * w * s).exp()
                    * ((wd * s).cos() + z / (1.0 - z * z).sqrt() * (wd * s).sin())
            })
            .collect();
        let r = response_times(&t, &d, &y);
        let Some(Peak::At {
            time_s,
            overshoot_percent,
        }) = r.peak
        else {
            panic!("{r:?}")
        };
        let os = 100.0 * (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
        assert!(
            (overshoot_percent - os).abs() < 0.01,
            "{overshoot_percent} vs {os}"
        );
        assert!(
            (time_s - std::f64::consts::PI / wd).abs() < 1.5e-3,
            "{time_s}"
        );
    }

    #[test]
    fn first_order_step_has_no_overshoot_and_its_response_time() {
        // y = 1 − e^{−t/τ}: 90% at τ ln 10, no peak.
        let (t, d) = step();
        let tau = 0.2;
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 1.0 - (-(t - 1.0).max(0.0) / tau).exp())
            .collect();
        let r = response_times(&t, &d, &y);
        assert_eq!(r.peak, Some(Peak::NoOvershoot));
        assert!((r.response_time.unwrap() - tau * 10f64.ln()).abs() < 1.5e-3);
    }

    #[test]
    fn an_overshoot_below_the_threshold_is_a_plateau() {
        // A 0.5% bump on the plateau (the rigid model's a_y of the bundled J-turn rises
        // 0.56% above its last second's mean) is no peak.
        let (t, d) = step();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    0.0
                } else if (3.0..3.5).contains(&t) {
                    1.005
                } else {
                    1.0
                }
            })
            .collect();
        assert_eq!(response_times(&t, &d, &y).peak, Some(Peak::NoOvershoot));
        let y: Vec<f64> = y
            .iter()
            .map(|v| if *v > 1.001 { 1.05 } else { *v })
            .collect();
        let p = response_times(&t, &d, &y).peak;
        assert!(
            matches!(p, Some(Peak::At { overshoot_percent, .. }) if (overshoot_percent - 5.0).abs() < 1e-9),
            "{p:?}"
        );
    }
}
