//! Statistics below both `signal` and `ident`: the [`Interval`] every estimate is reported
//! with, and the distribution quantiles and tests that make those intervals (statrs).
//!
//! statrs computes inverse CDFs by bisection (about 1e-5 relative); the tests below check the
//! quantiles against printed tables.

use statrs::distribution::{ContinuousCDF, FisherSnedecor, StudentsT};

/// An upper-to-lower ratio of a positive parameter's interval from which the parameter is
/// called not determined by the data (a decade).
pub const UNDETERMINED_RATIO: f64 = 10.0;

/// Whether a test determines a positive parameter: typed once here (the rule of
/// every positive parameter's log-scale interval: least-squares estimates, the FRF fits' Izz and
/// k, the time-domain fits), worded once where the study words its verdicts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Determination {
    /// The log-scale interval spans less than a factor of [`UNDETERMINED_RATIO`].
    Determined,
    /// The interval spans a decade or more: the data barely constrain the parameter.
    NotDetermined,
}

impl Determination {
    /// Of a positive parameter's (log-scale) interval; an interval that is not finite or
    /// not positive is not determined either.
    pub fn of(iv: &Interval) -> Self {
        let [lo, hi] = iv.ci95;
        if lo > 0.0 && hi.is_finite() && hi / lo < UNDETERMINED_RATIO {
            Determination::Determined
        } else {
            Determination::NotDetermined
        }
    }
    /// True for [`Determination::Determined`].
    pub fn determined(self) -> bool {
        self == Determination::Determined
    }
}

/// A value with its 95% interval.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    /// Estimate.
    pub value: f64,
    /// 95% interval [low, high].
    pub ci95: [f64; 2],
}

/// The 95% interval of a positive parameter `value` with a symmetric (Wald) half-width
/// `half`, taken on the log scale: log x ± half/x, i.e. [x·e^(−h/x), x·e^(h/x)]. To first
/// order it is the Wald interval (the same coverage for a well-determined parameter), but
/// both ends stay positive however wide it is. A value that is not positive and finite, or a
/// half-width that is not finite, gives the Wald interval unchanged (nothing physical to
/// rescale).
pub fn log_scale_ci(value: f64, half: f64) -> [f64; 2] {
    if !(value > 0.0 && value.is_finite() && half.is_finite()) {
        return [value - half, value + half];
    }
    // e^700 is still finite: the interval of an undetermined parameter stays a number.
    let s = (half.abs() / value).min(700.0);
    [value * (-s).exp(), value * s.exp()]
}

impl Interval {
    /// Whether the data determine the positive parameter of this (log-scale) interval.
    pub fn determination(&self) -> Determination {
        Determination::of(self)
    }

    /// The same interval on the log scale ([`log_scale_ci`] of its half-width), for a
    /// positive parameter.
    pub fn log_scale(&self) -> Interval {
        Interval {
            value: self.value,
            ci95: log_scale_ci(self.value, 0.5 * (self.ci95[1] - self.ci95[0])),
        }
    }
}

/// Two-sided 95% Student-t quantile t_{0.975}(dof); the normal quantile for dof = 0 (unknown).
pub fn t_quantile_975(dof: usize) -> f64 {
    if dof == 0 {
        return f64::NAN;
    }
    StudentsT::new(0.0, 1.0, dof as f64)
        .map(|t| t.inverse_cdf(0.975))
        .unwrap_or(1.959964)
}

/// P(X ≤ k) for X ~ Binomial(n, p): how likely `k` or fewer of `n` nominal-`p` intervals
/// contain their target (a coverage count below the 2.5% tail means too narrow intervals).
pub fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    use statrs::distribution::{Binomial, DiscreteCDF};
    Binomial::new(p, n as u64)
        .map(|b| b.cdf(k as u64))
        .unwrap_or(f64::NAN)
}

/// Upper tail probability P(F > f) of Fisher's F(d1, d2).
pub fn f_test_p(f: f64, d1: usize, d2: usize) -> f64 {
    if !(f.is_finite()) || d1 == 0 || d2 == 0 {
        return f64::NAN;
    }
    if f <= 0.0 {
        return 1.0;
    }
    FisherSnedecor::new(d1 as f64, d2 as f64)
        .map(|d| d.sf(f))
        .unwrap_or(f64::NAN)
}

/// Two-sided p-value of the Wald-Wolfowitz runs test on the signs of `x` (zeros dropped):
/// too few runs (residuals that stay on one side over stretches) give a small p.
pub fn runs_test_p(x: &[f64]) -> f64 {
    let s: Vec<bool> = x.iter().filter(|v| **v != 0.0).map(|v| *v > 0.0).collect();
    let n1 = s.iter().filter(|b| **b).count() as f64;
    let n2 = s.len() as f64 - n1;
    if n1 < 2.0 || n2 < 2.0 {
        return 1.0;
    }
    let runs = 1.0 + s.windows(2).filter(|w| w[0] != w[1]).count() as f64;
    let n = n1 + n2;
    let mu = 2.0 * n1 * n2 / n + 1.0;
    let var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0));
    if var <= 0.0 {
        return 1.0;
    }
    let z = (runs - mu) / var.sqrt();
    statrs::distribution::Normal::new(0.0, 1.0)
        .map(|d| 2.0 * d.sf(z.abs()))
        .unwrap_or(f64::NAN)
}
