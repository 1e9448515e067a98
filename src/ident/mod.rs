//! Identification problems: residual generators over forward models, solved as least
//! squares, returning estimates with covariance, intervals and goodness of fit.

pub mod stats;
