//! Intervals of derived numbers: a quantity computed from fitted parameters carries the
//! uncertainty of what it is made of.
//!
//! Two methods, always named with the result ([`Method`]):
//! - **end points** for a monotone map y = f(x) of one parameter: the 95% interval of y is
//!   f at the ends of x's interval. When x's interval contains a singular point of f (as
//!   η = 0 for the characteristic speed √(l/|η|)), y is unbounded on that side and the
//!   caller gets `None`, so that it can say which bound is known;
//! - **delta method** for other maps of several parameters: var y = gᵀ Σ g with the gradient
//!   g = ∂f/∂x by central differences (relative step 1e-5) and the parameters' covariance Σ,
//!   the interval y ± 1.96·√var. It is first order: it is exact for linear maps and assumes
//!   the map is close to linear over the parameters' interval.
//!
//! - **sampling** where a map is not smooth in the parameters (the modes of 2i, whose pair
//!   can split into two real roots; the ISO 7401 response times, which move in steps of the
//!   sampling period): the 2.5% and 97.5% percentiles over seeded draws
//!   ([`standard_normals`], [`percentiles95`]).
//!
//! Positive parameters (stiffnesses, inertias, relaxation lengths) get intervals on the log
//! scale, [`positive`]: a symmetric interval ±h around x becomes [x·e^(−h/x), x·e^(h/x)],
//! the same width to first order, but never reaching zero. A parameter whose log interval
//! spans a factor of ten or more is *not determined* by the test that fitted it.

use crate::stats::Interval;
use serde::Serialize;

/// Two-sided 95% normal quantile.
const Z_975: f64 = 1.959_963_984_540_054;

pub use crate::stats::{Determination, UNDETERMINED_RATIO};

/// How a derived interval was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// A monotone map evaluated at the ends of the parameter's interval.
    EndPoints,
    /// First-order propagation of the parameters' covariance.
    Delta,
    /// The 2.5% and 97.5% percentiles of the quantity over draws of the parameters from
    /// their distribution.
    Sampling,
}

/// A derived number with its 95% interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Derived {
    /// The value at the estimate.
    pub value: f64,
    /// 95% interval [low, high].
    pub ci95: [f64; 2],
    /// How the interval was obtained.
    pub method: Method,
}

impl Derived {
    /// As a plain interval.
    pub fn interval(&self) -> Interval {
        Interval {
            value: self.value,
            ci95: self.ci95,
        }
    }
}

/// y = f(x) for a map `f` monotone on x's interval, by end points. `singular`: a point where
/// f is unbounded; `None` is returned when it lies inside the closed interval (the interval
/// of y is then unbounded).
pub fn end_points(x: &Interval, f: impl Fn(f64) -> f64, singular: Option<f64>) -> Option<Derived> {
    let [lo, hi] = x.ci95;
    if singular.is_some_and(|s| s >= lo && s <= hi) {
        return None;
    }
    let (a, b) = (f(lo), f(hi));
    let value = f(x.value);
    (a.is_finite() && b.is_finite() && value.is_finite()).then(|| Derived {
        value,
        ci95: [a.min(b), a.max(b)],
        method: Method::EndPoints,
    })
}

/// y = f(p) for parameters `p` with covariance `cov`, by the delta method. `None` when the
/// map or its gradient is not finite there.
pub fn delta(p: &[f64], cov: &[Vec<f64>], f: impl Fn(&[f64]) -> f64) -> Option<Derived> {
    let value = f(p);
    let mut g = vec![0.0; p.len()];
    let mut q = p.to_vec();
    for i in 0..p.len() {
        let h = 1e-5 * p[i].abs().max(1e-12);
        q[i] = p[i] + h;
        let up = f(&q);
        q[i] = p[i] - h;
        let down = f(&q);
        q[i] = p[i];
        g[i] = (up - down) / (2.0 * h);
    }
    let var: f64 = (0..p.len())
        .map(|i| (0..p.len()).map(|j| g[i] * cov[i][j] * g[j]).sum::<f64>())
        .sum();
    let half = Z_975 * var.max(0.0).sqrt();
    (value.is_finite() && half.is_finite()).then_some(Derived {
        value,
        ci95: [value - half, value + half],
        method: Method::Delta,
    })
}

/// A positive parameter's interval on the log scale (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Positive {
    /// Estimate and its interval, both ends > 0.
    pub interval: Interval,
    /// Whether the data determine the parameter.
    pub determination: Determination,
}

/// The log-scale interval of a positive parameter from a symmetric interval `x` (estimate ±
/// half-width, [`crate::stats::log_scale_ci`]). `None` when the estimate is not positive and
/// finite: such a fit has not found a physical value.
pub fn positive(x: &Interval) -> Option<Positive> {
    let v = x.value;
    if !(v > 0.0 && v.is_finite()) {
        return None;
    }
    let interval = x.log_scale();
    Some(Positive {
        interval,
        determination: Determination::of(&interval),
    })
}

/// The decimal place at which a value with a 95% interval of this half-width is rounded: two
/// significant digits of the half-width (2 for a half-width of 0.85, 0 for 8.5, −1 for 85:
/// tens). A zero or non-finite half-width gives `fallback`.
pub fn decimals(half_width: f64, fallback: i32) -> i32 {
    if !(half_width > 0.0 && half_width.is_finite()) {
        return fallback;
    }
    1 - half_width.log10().floor() as i32
}

/// `x` rounded at decimal place `d` (negative: to tens, hundreds, …), as text without an
/// exponent.
pub fn rounded(x: f64, d: i32) -> String {
    if d >= 0 {
        format!("{x:.*}", d as usize)
    } else {
        let step = 10f64.powi(-d);
        format!("{:.0}", (x / step).round() * step)
    }
}

/// `n` draws of `D` independent standard normal deviates from a generator seeded with
/// `seed` (the same draws every run: sampled intervals regenerate bit for bit).
pub fn standard_normals<const D: usize>(n: usize, seed: u64) -> Vec<[f64; D]> {
    let mut rng = crate::synth::rng::Rng::new(seed);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.normal()))
        .collect()
}

/// The 2.5% and 97.5% sample quantiles of `v` (sorted in place; linear between order
/// statistics); NaN for no values.
pub fn percentiles95(v: &mut [f64]) -> [f64; 2] {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return [f64::NAN; 2];
    }
    let q = |p: f64| {
        let h = p * (v.len() - 1) as f64;
        let (i, f) = (h.floor() as usize, h - h.floor());
        let j = (i + 1).min(v.len() - 1);
        v[i] + f * (v[j] - v[i])
    };
    [q(0.025), q(0.975)]
}

/// The decimal places of `value`, `low` and `high` of a 95% interval. A symmetric interval
/// rounds all three at [`decimals`] of its half-width. An asymmetric one (a log-scale interval
/// of a positive parameter, a percentile interval) rounds all three at the finer of two
/// significant digits of each end's distance from the value, so that an estimate and its
/// bounds have the same decimals: "0.680 [0.610, 0.790]", not "0.680 [0.610, 0.79]". Only
/// an interval whose positive lower end needs more decimals than that (one spanning decades,
/// a parameter the test barely determines) rounds each end at its own distance and keeps two
/// significant digits of the lower end, so that "0.37 [0.0000052, 31000]" never prints as
/// "0 [0, 31000]" nor with seven decimals on 31000. `fallback` where a distance is zero or
/// not finite.
pub fn interval_places(value: f64, ci: [f64; 2], fallback: i32) -> [i32; 3] {
    let low = decimals((value - ci[0]).abs(), fallback);
    let high = decimals((ci[1] - value).abs(), fallback);
    let own = |x: f64| {
        if x > 0.0 && x.is_finite() {
            1 - x.log10().floor() as i32
        } else {
            i32::MIN
        }
    };
    let symmetric = decimals(0.5 * (ci[1] - ci[0]).abs(), fallback);
    if low == high {
        return [symmetric, symmetric.max(own(ci[0])), symmetric];
    }
    let common = low.max(high);
    if own(ci[0]) > common {
        return [common, low.max(own(ci[0])), high];
    }
    [common; 3]
}

/// "value [low, high]", rounded by [`interval_places`] (at most `max_decimals` each); a
/// non-finite interval gives the value at `max_decimals` alone.
pub fn with_interval(value: f64, ci: [f64; 2], max_decimals: i32) -> String {
    if !(ci[0].is_finite() && ci[1].is_finite()) {
        return rounded(value, max_decimals);
    }
    let [dv, dl, dh] = interval_places(value, ci, max_decimals).map(|d| d.min(max_decimals));
    format!(
        "{} [{}, {}]",
        rounded(value, dv),
        rounded(ci[0], dl),
        rounded(ci[1], dh)
    )
}
