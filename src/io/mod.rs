//! Input and output: MAT files, TOML configurations and fit files (schema, migration,
//! staleness), atomic writes and locks.

pub mod atomic;
pub mod config;
pub mod fitcheck;
pub mod fitfile;
pub mod fitfile_migrate;
pub mod fitfile_stale;
pub mod geometry;
pub mod handling;
pub mod input;
pub mod lock;
pub mod mat;
pub mod names;
pub mod road;
pub mod sensors;
pub mod tyre_curve;
