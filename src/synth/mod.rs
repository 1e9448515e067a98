//! The virtual proving ground: a nonlinear reference vehicle and road that generate the
//! sample data in `data/`.

pub mod rng;
