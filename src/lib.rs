//! vdyn: vehicle-dynamics parameter identification and simulation.
//!
//! Data flows one way: [`io`] → [`study`] (over [`signal`], [`ident`], [`model`], [`lti`]) →
//! typed results → [`cli`] output, fit files, [`plot`], [`report`]. Forward models are pure
//! functions of (parameters, inputs) without I/O; command-line handling lives in [`cli`] and
//! contains no physics.
//!
//! A module uses only modules below it (checked by tests/architecture.rs): [`cli`] →
//! [`report`] → [`plot`] → [`study`] → [`synth`] → [`io`] → [`ident`] → [`model`] |
//! [`signal`] | [`measurement`] → [`stats`] | [`units`] | [`plausible`] → [`lti`]; [`error`] and
//! [`parallel`] are leaves.

pub mod cli;
pub mod error;
pub mod ident;
pub mod io;
pub mod lti;
pub mod measurement;
pub mod model;
pub mod parallel;
pub mod plausible;
pub mod plot;
pub mod report;
pub mod signal;
pub mod stats;
pub mod study;
pub mod synth;
pub mod units;

pub use error::{Error, Result};
