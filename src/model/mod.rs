//! Forward models: pure functions of (parameters, inputs) → outputs, no I/O.

pub mod axle;
pub mod brush;
pub mod halfcar;
pub mod single_track;
pub mod single_track_roll;
