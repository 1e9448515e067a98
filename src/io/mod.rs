//! Input and output: MAT files, TOML configurations and fit files, atomic writes.

pub mod atomic;
pub mod config;
pub mod fitcheck;
pub mod fitfile;
pub mod handling;
pub mod input;
pub mod mat;
pub mod names;
pub mod road;
pub mod tyre_curve;
