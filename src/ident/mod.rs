//! Identification problems: residual generators over forward models, solved as least
//! squares (argmin; clarabel where the problem is a bounded QP), returning estimates with
//! covariance, intervals and goodness of fit.

pub mod cornering;
pub mod frf;
pub mod lsq;
pub mod qp;
pub mod stats;
pub mod tyre;
