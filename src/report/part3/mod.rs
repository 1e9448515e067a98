//! Part 3 of the exercise, the brush tyre model.

pub mod tyre;

pub use tyre::{brush_listing, part3};
