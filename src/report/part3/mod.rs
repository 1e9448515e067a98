//! Part 3 of the exercise, the brush tyre model.

mod tyre;

pub use tyre::{brush_listing, part3};
