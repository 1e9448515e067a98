//! Identification problems: residual generators over forward models, solved as least
//! squares (argmin; clarabel where the problem is a bounded QP), returning estimates with
//! covariance, intervals and goodness of fit.

pub mod axle;
pub mod cornering;
pub mod damper;
pub mod frf;
pub mod frf_delay;
pub mod frf_roll;
pub mod frf_uncertainty;
pub mod lsq;
pub mod qp;
pub mod small_signal;
pub mod tyre;
pub mod warning;

/// [`Interval`] lives below `ident` (and `signal`), in [`crate::stats`]; re-exported here
/// because every result of `ident` carries intervals.
pub use crate::stats::Interval;

/// One estimate with every interval vdyn computes for it, and which is the default.
///
/// - `noise`: from the Jacobian covariance at the optimum, s²(JᵀJ)⁻¹ (so scaled by the
///   reduced χ²), widened for correlated residuals where the problem has them;
/// - `resampled`: a jackknife over the data's independent pieces (Welch segments of an FRF,
///   runs of a steady-state test), which also sees what the noise model misses;
/// - `propagated_std`: the standard deviation that the uncertainty of fixed inputs adds
///   (C1, C2 in the FRF fits), by refits at perturbed inputs;
/// - `default`: √(max(noise², jackknife²) + propagated²) with the Student-t quantile of the
///   smaller number of degrees of freedom.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Uncertain {
    /// Parameter name.
    pub name: String,
    /// Estimate.
    pub value: f64,
    /// Noise-only interval.
    pub noise: Interval,
    /// Jackknife interval, when computed.
    pub resampled: Option<Interval>,
    /// Standard deviation added by uncertain fixed inputs.
    pub propagated_std: f64,
    /// The default interval.
    pub default: Interval,
    /// What the default interval is made of.
    pub default_kind: String,
    /// Of a positive parameter ([`Uncertain::positive`]): whether the data determine it, by
    /// its default interval ([`crate::stats::Determination`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub determination: Option<crate::stats::Determination>,
}

/// Jackknife standard deviation of leave-one-out estimates `v`: √((n−1)/n Σ (v_i − v̄)²).
pub fn jackknife_std(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    if n < 2.0 {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / n;
    ((n - 1.0) / n * v.iter().map(|x| (x - m).powi(2)).sum::<f64>()).sqrt()
}

impl Uncertain {
    /// Combines the intervals: `noise_std` with `noise_dof`, the jackknife's leave-one-out
    /// estimates (none: not resampled) and a propagated standard deviation.
    pub fn new(
        name: &str,
        value: f64,
        noise_std: f64,
        noise_dof: usize,
        jack: &[f64],
        propagated_std: f64,
    ) -> Self {
        let tn = crate::stats::t_quantile_975(noise_dof.max(1));
        let iv = |s: f64, t: f64| Interval {
            value,
            ci95: [value - t * s, value + t * s],
        };
        let (resampled, js, jdof) = if jack.len() >= 2 {
            let s = jackknife_std(jack);
            let t = crate::stats::t_quantile_975(jack.len() - 1);
            (Some(iv(s, t)), s, jack.len() - 1)
        } else {
            (None, 0.0, usize::MAX)
        };
        let base = noise_std.max(js);
        let total = (base * base + propagated_std * propagated_std).sqrt();
        let dof = if js > noise_std { jdof } else { noise_dof };
        let mut kind = if js > noise_std {
            "jackknife".to_string()
        } else {
            "noise".to_string()
        };
        if propagated_std > 0.0 {
            kind.push_str(" + propagated");
        }
        Uncertain {
            name: name.into(),
            value,
            noise: iv(noise_std, tn),
            resampled,
            propagated_std,
            default: iv(total, crate::stats::t_quantile_975(dof.max(1))),
            default_kind: kind,
            determination: None,
        }
    }

    /// The intervals of a positive parameter (a stiffness, an inertia, a damping, a length)
    /// on the log scale ([`crate::stats::log_scale_ci`]): the same width to first order, but
    /// never reaching zero.
    pub fn positive(mut self) -> Self {
        self.noise = self.noise.log_scale();
        self.resampled = self.resampled.map(|r| r.log_scale());
        self.default = self.default.log_scale();
        self.determination = Some(self.default.determination());
        self
    }
}
