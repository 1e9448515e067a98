//! Items 2f-2i under one name: the FRF study ([`super::frf`]), the fitted models of a fit
//! file ([`super::case_models`]) and the eigenvalues ([`super::eigen`]), re-exported here
//! under the paths the commands and the report use.

pub use super::case_models::*;
pub use super::eigen::*;
pub use super::frf::*;
