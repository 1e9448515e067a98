//! vdyn: vehicle-dynamics parameter identification and simulation.
//!
//! Data flows one way: [`io`] → [`signal`] → [`ident`] → fit files → [`model`] / [`lti`] →
//! [`plot`] / report. Forward models are pure functions of (parameters, inputs) without I/O;
//! command-line handling lives in [`cli`] and contains no physics.

pub mod cli;
pub mod error;
pub mod ident;
pub mod io;
pub mod lti;
pub mod measurement;
pub mod model;
pub mod parallel;
pub mod plot;
pub mod report;
pub mod signal;
pub mod stats;
pub mod study;
pub mod synth;
pub mod units;

pub use error::{Error, Result};
