//! Comparison of a simulated output with a measurement (exercise 2j-2k): RMS error,
//! fit % = 100·(1 − ‖y − ŷ‖/‖y − mean y‖) (MATLAB's `compare`), peak error (largest |ŷ|
//! minus largest |y|) and steady-state error (mean over the last second); and the frequency
//! below which a share of a signal's power lies.

use serde::Serialize;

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
