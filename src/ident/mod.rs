//! Identification problems: residual generators over forward models, solved as least
//! squares (argmin; clarabel where the problem is a bounded QP), returning estimates with
//! covariance, intervals and goodness of fit.

pub mod cornering;
pub mod damper;
pub mod frf;
pub mod lsq;
pub mod qp;
pub mod stats;
pub mod tyre;

/// A value with its 95% interval.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    /// Estimate.
    pub value: f64,
    /// 95% interval [low, high].
    pub ci95: [f64; 2],
}
